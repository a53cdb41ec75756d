"""`monte_carlo`: the tolerance Monte Carlo of the load sharing (``epicyclic mc``)."""

import json
import os
from pathlib import Path
from typing import Any, Callable, Dict, List, Mapping, Optional, Tuple, Union

import numpy as np

from . import _native
from ._api import _progress, _table
from ._errors import ModelError
from ._model import Model, as_model

__all__ = ["monte_carlo", "MonteCarloResult", "Tolerances"]

#: A tolerance file's content: its path, its TOML text, or a dict with its keys.
Tolerances = Union[str, "os.PathLike[str]", Mapping[str, Any]]


def _tolerance_source(tolerances: Tolerances) -> Tuple[str, bool, Optional[str]]:
    """``(text, is_json, origin)`` of a tolerance argument. A ``str`` is a path when it names an
    existing file or is one line ending in ``.toml``, else TOML text."""
    if isinstance(tolerances, Mapping):
        return json.dumps(tolerances, allow_nan=False), True, None
    if isinstance(tolerances, os.PathLike) or (
        isinstance(tolerances, str) and "\n" not in tolerances and (tolerances.endswith(".toml") or os.path.isfile(tolerances))
    ):
        path = os.fspath(tolerances)
        return Path(path).read_text(encoding="utf-8"), False, str(path)
    if isinstance(tolerances, str):
        return tolerances, False, None
    raise TypeError(f"tolerances: expected a path, TOML text or a dict, not {type(tolerances).__name__}")


def canonical_tolerances(tolerances: Tolerances) -> str:
    """The tolerance spec as canonical JSON text (every setting explicit); raises
    :class:`ModelError` naming a bad field."""
    return _native.tolerances_canonical(*_tolerance_source(tolerances))


class MonteCarloResult:
    """A tolerance Monte Carlo study (``epicyclic mc``).

    ``summary``: the study's summary as ``epicyclic mc --format json`` prints it (every key but
    the ``model``/``tolerances`` labels and ``sobol_stage1``): ``samples``, ``seed``,
    ``chunk_size``, ``stages`` (per stage ``mean``, ``sem``, ``std``, ``std_se``, ``min``, ``max``,
    ``p50``, ``p90``, ``p95``, ``p99``, ``quantiles`` with 95 % distribution-free intervals,
    ``exceedance``, ``k_gamma_eq``, ``lsc_min``, ``star_means``, ``star_shares``,
    ``worst_case``, ``histogram``), ``k_gamma_tables``, ``contact_loss_fraction``,
    ``band_fallbacks``, ``linear_shares_mesh_1_1``, ``sources``, ``absorbed_sources``,
    ``gear_tolerances``. LSC values are dimensionless, bounds in µm.

    ``records``: one row per sample, the columns of ``epicyclic mc``'s record files
    (``sample``; per stage k ``lsc_stageK``, ``lsc_min_stageK``, ``argmax_star_stageK`` (from 1),
    ``argmax_theta_stageK`` [rad], ``lsc_max_stageK_starI``, ``lsc_min_stageK_starI``; then
    ``min_force_ratio``, ``contact_loss``, ``band_fallback`` (bool)): a pandas DataFrame when
    pandas is installed, else a dict of numpy arrays (``None`` with ``records=False``).
    """

    __slots__ = ("summary", "records", "samples", "seed", "chunk_size")

    def __init__(self, summary: Optional[Dict[str, Any]], records: Any, samples: int, seed: int, chunk_size: int) -> None:
        self.summary = summary
        self.records = records
        self.samples = samples
        self.seed = seed
        self.chunk_size = chunk_size

    @property
    def stages(self) -> List[Dict[str, Any]]:
        """``summary["stages"]``: the per-stage summaries."""
        return [] if self.summary is None else self.summary["stages"]

    def stage_table(self):
        """The headline numbers per stage (stage, mean, std, min, max, p50, p90, p95, p99, worst
        case) as a DataFrame (pandas) or a dict of lists."""
        keys = ("stage", "mean", "std", "min", "max", "p50", "p90", "p95", "p99")
        data: Dict[str, List[Any]] = {k: [s[k] for s in self.stages] for k in keys}
        data["worst_case"] = [s["worst_case"]["numerator_form"] for s in self.stages]
        try:
            import pandas as pd
        except ImportError:
            return data
        return pd.DataFrame(data)

    def __repr__(self) -> str:
        head = ", ".join(f"stage {s['stage']}: mean {s['mean']:.6f}, P95 {s['p95']:.6f}" for s in self.stages)
        return f"MonteCarloResult({self.samples} samples, seed {self.seed}; {head})"


def monte_carlo(
    model: Union[Model, str, None],
    tolerances: Tolerances,
    *,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    chunk_size: Optional[int] = None,
    threads: Optional[int] = None,
    indices: Optional[Tuple[int, int]] = None,
    records: bool = True,
    progress: Union[bool, Callable[[int, int], Any], None] = None,
    as_frame: Optional[bool] = None,
    design_point: Optional[int] = None,
) -> MonteCarloResult:
    """The tolerance Monte Carlo of the load-sharing coefficient (``epicyclic mc``,
    MONTECARLO.md): each sample draws every error source from the tolerances, evaluates the
    linear model exactly by superposed influence functions and records the certified extrema of
    the load sharing.

    ``model``: a :class:`Model` or preset name (linear, time-invariant). ``tolerances``: a
    tolerance file's path (``examples/tolerances-class5.toml``), its TOML text, or a dict with
    its keys. ``samples``, ``seed``, ``chunk_size`` override its ``[monte_carlo]`` settings (as
    ``--samples``, ``--seed``, ``--chunk-size``). ``threads``: worker threads (default all
    cores); the records and the summary are bitwise the same on any number (a sample is a pure
    function of the study, the seed and its index: MONTECARLO.md §5.2). ``indices``: only the
    samples ``start ≤ index < stop`` (no summary then); ``records=False`` keeps only the
    summary. ``progress``: ``True`` for a tqdm bar or a callable ``f(done, total)``, called at most
    every 0.1 s. Releases the GIL; Ctrl-C stops the study (``KeyboardInterrupt``).
    ``design_point``: draw from the independent stream of this design-point index (MONTECARLO.md
    §6 ``independent_streams``, as :func:`epicyclic.distributed.monte_carlo_grid` does with
    ``independent_streams=True``); ``None`` (default) is the common stream every point shares.

    Raises :class:`ModelError` naming the field for a bad model or tolerance (the CLI's message),
    or when the model is not linear and time-invariant."""
    if design_point is not None and not (isinstance(design_point, int) and 0 <= design_point < 1 << 24):
        raise ModelError(
            f"design_point = {design_point!r}: expected a whole number from 0 to {(1 << 24) - 1} (24 bits of the stream word)",
            "design_point",
        )
    m = as_model(model)
    text, is_json, origin = _tolerance_source(tolerances)
    callback, close = _progress(progress)
    try:
        d = _native.monte_carlo(
            m.to_toml(),
            text,
            tolerances_json=is_json,
            origin=origin,
            samples=samples,
            seed=seed,
            chunk_size=chunk_size,
            threads=threads,
            indices=None if indices is None else (int(indices[0]), int(indices[1])),
            records=records,
            progress=callback,
            design_point=design_point,
        )
    finally:
        close()
    summary = None if d["summary"] is None else json.loads(d["summary"])
    table = None if d["columns"] is None else _table(d["columns"], as_frame)
    return MonteCarloResult(summary, table, int(d["samples"]), int(d["seed"]), int(d["chunk_size"]))


def records_array(records: Any, names: List[str]) -> np.ndarray:
    """Records (a DataFrame or dict of columns) as the (samples × columns) float64 array of the
    library's record layout ``names``."""
    return np.column_stack([np.asarray(records[n], dtype=np.float64) for n in names]) if len(names) else np.empty((0, 0))
