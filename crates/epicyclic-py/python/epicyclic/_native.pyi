# Type stubs of the compiled core (crates/epicyclic-py/src). Models cross as TOML text.
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy

__version__: str

def presets() -> List[Tuple[str, str]]: ...
def preset_toml(name: str) -> str: ...
def form(text: str) -> str: ...
def parse_toml(text: str) -> str: ...
def parse_json(text: str) -> str: ...
def to_json(text: str) -> str: ...
def set_field(text: str, path: str, value: Any) -> str: ...
def resolved(text: str) -> str: ...
def check(text: str) -> List[str]: ...
def run(model: str, label: str, samples_per_fastest_period: int = 200) -> Dict[str, Any]: ...
def simulate(
    model: str,
    label: str,
    method: Optional[str] = None,
    t_end_s: Optional[float] = None,
    dt_s: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    fixed_step_s: Optional[float] = None,
    window_s: Optional[Tuple[float, float]] = None,
    output_dt_s: Optional[float] = None,
    initial: Optional[str] = None,
) -> Dict[str, Any]: ...
def modes(model: str) -> Dict[str, Any]: ...
def campbell(model: str, min_rpm: float, max_rpm: float, count: int) -> Dict[str, Any]: ...
def sweep(
    model: str,
    grid: Dict[str, Any],
    method: Optional[str] = None,
    threads: Optional[int] = None,
    indices: Optional[Tuple[int, int]] = None,
    progress: Optional[Callable[[int, int], Any]] = None,
) -> Dict[str, Any]: ...
def monte_carlo(
    model: str,
    tolerances: str,
    tolerances_json: bool = False,
    origin: Optional[str] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    chunk_size: Optional[int] = None,
    threads: Optional[int] = None,
    indices: Optional[Tuple[int, int]] = None,
    records: bool = True,
    progress: Optional[Callable[[int, int], Any]] = None,
    design_point: Optional[int] = None,
) -> Dict[str, Any]: ...
def mc_summary(
    model: str,
    tolerances: str,
    values: "numpy.ndarray",
    tolerances_json: bool = False,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    chunk_size: Optional[int] = None,
) -> str: ...
def tolerances_canonical(tolerances: str, tolerances_json: bool = False, origin: Optional[str] = None) -> str: ...
def grid_points(model: str, grid: Dict[str, Any]) -> List[Tuple[List[Tuple[str, str]], str]]: ...
