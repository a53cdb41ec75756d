"""The calls: `run`, `simulate`, `modes`, `campbell`, `sweep`."""

from typing import Any, Callable, Dict, Mapping, Optional, Tuple, Union

import numpy as np

from . import _native
from ._model import Model, as_model
from ._results import CampbellResult, ModesResult, RunResult, SimulationResult, TrainModesResult

__all__ = ["run", "simulate", "modes", "campbell", "sweep"]

ModelLike = Union[Model, str, None]


def run(model: ModelLike = None, *, samples_per_fastest_period: int = 200) -> RunResult:
    """The exact periodic steady state and its load sharing (``epicyclic run``).

    ``model`` is a :class:`Model`, a preset name, or ``None`` (``paper``). Linear time-invariant
    models only. A planetary (topology-form) model gives its load sharing per mesh group (one
    entry of ``.lsc`` per group) and ``.summary`` is the CLI's planetary summary. Releases the GIL. Raises :class:`ModelError` for an invalid model,
    :class:`SolveError` when the solve fails."""
    m = as_model(model)
    return RunResult._from(_native.run(m.to_toml(), m.label, samples_per_fastest_period))


def simulate(
    model: ModelLike = None,
    *,
    method: Optional[str] = None,
    t_end_s: Optional[float] = None,
    dt_s: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    fixed_step_s: Optional[float] = None,
    window_s: Optional[Tuple[float, float]] = None,
    output_dt_s: Optional[float] = None,
    initial: Optional[str] = None,
) -> SimulationResult:
    """Time integration (``epicyclic simulate``) with nonlinear mesh laws, ramps and
    time-varying stiffness. Every argument left ``None`` keeps the model's ``[simulation]``
    setting.

    ``method``: ``"hht"`` (HHT-α, fixed step ``dt_s`` [s]) or ``"dopri5"`` (Dormand–Prince 5(4),
    tolerances ``rtol``, ``atol``, or a fixed step ``fixed_step_s`` [s]); ``t_end_s`` end time [s]
    (the window is clipped to it); ``window_s`` load-sharing window (t₀, t₁) [s];
    ``output_dt_s`` output interval [s]; ``initial``: ``"static"`` or ``"zero"``.

    A planetary (topology-form) model is integrated in the carrier frame with its load sharing
    per mesh group; ``.summary`` is the CLI's planetary summary.

    Releases the GIL; Ctrl-C stops the integration and raises ``KeyboardInterrupt``.
    Raises :class:`ModelError` for bad input, :class:`SolveError` when the integration fails."""
    m = as_model(model)
    d = _native.simulate(
        m.to_toml(),
        m.label,
        method=method,
        t_end_s=t_end_s,
        dt_s=dt_s,
        rtol=rtol,
        atol=atol,
        fixed_step_s=fixed_step_s,
        window_s=window_s,
        output_dt_s=output_dt_s,
        initial=initial,
    )
    return SimulationResult._from(d)


def modes(model: ModelLike = None) -> Union[ModesResult, TrainModesResult]:
    """Natural frequencies, damping, classes and shapes of the modes (``epicyclic modes``): a
    :class:`ModesResult` for a star train, a :class:`TrainModesResult` (frequencies, classes,
    multiplicities, whirl) for a planetary (topology-form) model. Releases the GIL."""
    m = as_model(model)
    d = _native.modes(m.to_toml())
    return TrainModesResult._from(d) if m.form == "topology" else ModesResult._from(d)


def campbell(model: ModelLike, rpm_range: Tuple[float, float, int] = (0.0, 3000.0, 31)) -> CampbellResult:
    """The Campbell diagram of a planetary (topology-form) model: the train modes at ``COUNT``
    reference speeds from ``MIN`` to ``MAX`` r/min (both included), and the excitation lines
    (``epicyclic modes --campbell MIN:MAX:COUNT``, the same numbers as its ``campbell.csv``).
    Releases the GIL."""
    m = as_model(model)
    lo, hi, count = rpm_range
    return CampbellResult._from(_native.campbell(m.to_toml(), float(lo), float(hi), int(count)))


Grid = Mapping[str, Any]


def sweep(
    model: ModelLike,
    grid: Grid,
    *,
    method: Optional[str] = None,
    threads: Optional[int] = None,
    indices: Optional[Tuple[int, int]] = None,
    progress: Union[bool, Callable[[int, int], Any], None] = None,
    as_frame: Optional[bool] = None,
):
    """A parameter study (``epicyclic sweep``): every point of the grid solved by the library's
    parallel sweep in one call, with the GIL released.

    ``grid`` maps a field path (as in :meth:`Model.set`) to its values: a sequence
    (``[20, 24, 28]``, ``np.linspace(20, 34, 8)``, ``["SunAnchored", "PaperCompat"]``) or a ``str``
    in the CLI's ``--param`` syntax after ``PATH=`` (``"20:34:8"`` = 8 floats from 20 to 34, both
    included). The grid is the Cartesian product; the first key varies slowest.

    ``method``: ``"exact"``, ``"hht"`` or ``"dopri5"`` (default: exact for linear time-invariant
    models, hht otherwise); ``threads``: worker threads (default all cores; the rows are bitwise
    the same on any number); ``indices``: only grid points ``start ≤ index < stop``;
    ``progress``: ``True`` for a tqdm bar (when tqdm is installed) or a callable
    ``f(done, total)``, called at most every 0.1 s. Ctrl-C stops the study (``KeyboardInterrupt``).

    Returns the table of ``epicyclic sweep``'s ``sweep.csv`` (same columns, rows sorted by grid
    index): a pandas DataFrame when pandas is installed (or ``as_frame=True``), else a dict of
    numpy columns (``as_frame=False``). Columns: ``index``; one per axis, named by its path;
    ``method``; ``status`` (``ok``/``failed``); ``stage{k}_lsc``, ``stage{k}_peak_lsc`` [-];
    ``mean_output_torque_nm`` [N·m]; ``stage{k}_star{i}_max_lsc``, ``_min_lsc`` [-],
    ``_mean_force_n`` [N]; ``error``. A failed point has NaN results and its message in
    ``error``."""
    m = as_model(model)
    callback, close = _progress(progress)
    try:
        d = _native.sweep(m.to_toml(), dict(grid), method=method, threads=threads, indices=indices, progress=callback)
    finally:
        close()
    return _table(d["columns"], as_frame)


def _table(columns, as_frame: Optional[bool]):
    data: Dict[str, Any] = {}
    for name, kind, values in columns:
        data[name] = np.array(values, dtype=object) if kind == "text" else values
    if as_frame is False:
        return data
    try:
        import pandas as pd
    except ImportError:
        if as_frame:
            raise
        return data
    return pd.DataFrame({n: (list(v) if v.dtype == object else v) for n, v in data.items()})


def _progress(progress):
    if progress is None or progress is False:
        return None, lambda: None
    if callable(progress):
        return progress, lambda: None
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return None, lambda: None
    bar = tqdm(unit="point")

    def update(done: int, total: int) -> None:
        bar.total = total
        bar.n = done
        bar.refresh()

    return update, bar.close
