"""Studies on a Dask cluster, resumable, with files identical to a local run.

``pip install "epicyclic[dask]"`` (dask.distributed, pandas, pyarrow).

A study is cut into deterministic chunks of grid points (chunk ``C`` holds grid indices
``C·chunk ≤ index < (C+1)·chunk``). Each chunk is one task, a pure function of (model, grid,
method, chunk): it runs the library's parallel sweep over its points (:func:`epicyclic.sweep`
with ``indices``) and writes one Parquet file ``out/point=all/chunk=C.parquet`` atomically (a
temporary file in the same directory, then a rename), returning its path. A sweep's points are
cheap (under a millisecond each) against a task's ~5 ms of scheduling, so a task is a chunk of
points, never one. A Monte Carlo grid (:func:`monte_carlo_grid`) has one directory
``point=P`` per grid point, its chunks of samples inside (``out/point=P/chunk=C.parquet``), every
task a pure function of (model at the point, tolerances, seed, chunk). Existing chunk files are skipped, so submitting the same
study again after any failure (a killed worker, a lost cluster, Ctrl-C) computes only the missing
chunks. Rows are bitwise independent of threads, workers and order, and the Parquet writer is
deterministic, so the files are byte-identical with ``client=None`` (the same tasks run locally)
and on any cluster.

``out/study.json`` records the definition; a directory holding a different study is refused.
:func:`aggregate` writes the per-point summaries as one table, ``out/summary.parquet``.
"""

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Tuple, Union

from ._errors import ModelError
from ._model import Model, as_model

__all__ = ["sweep", "monte_carlo_grid", "aggregate", "chunk_paths", "load", "point_records"]

DEFINITION = "study.json"
PARTITION = "point=all"


def _grid(grid: Mapping[str, Any]) -> Dict[str, Any]:
    """The grid with its values as plain JSON data (lists of numbers/strings or CLI strings)."""
    out = {}
    for path, values in grid.items():
        out[str(path)] = values if isinstance(values, str) else [_plain(v) for v in values]
    return out


def _plain(value: Any) -> Any:
    if hasattr(value, "item") and not hasattr(value, "__len__"):
        return value.item()  # numpy scalars
    if isinstance(value, (list, tuple)) or (hasattr(value, "tolist") and hasattr(value, "__len__")):
        return [_plain(v) for v in value]
    return value


def _definition(model: Model, grid: Dict[str, Any], method: Optional[str], chunk: int, points: int, columns: List[str]) -> Dict[str, Any]:
    return {
        "kind": "sweep",
        "model": model.to_toml(),
        "grid": grid,
        "method": method,
        "chunk": chunk,
        "points": points,
        "layout": f"{PARTITION}/chunk=C.parquet",
        # the chunk files' columns: a study written with other columns (before the `warnings`
        # column, say) is refused naming them, never resumed into a mixed table
        "columns": columns,
    }


def _write_atomic(path: Path, write) -> None:
    """Writes ``path`` through a temporary file in its directory and a rename (atomic on POSIX):
    a reader sees the whole file or none, and a killed writer leaves only a ``.tmp`` file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _chunk_name(c: int) -> str:
    return f"chunk={c:05d}.parquet"


def sweep_chunk(model_toml: str, grid: Dict[str, Any], method: Optional[str], start: int, stop: int, path: str, threads: Optional[int] = None) -> str:
    """One task: grid points ``start ≤ index < stop`` of the study into the Parquet file ``path``
    (skipped when it exists). Pure: the file depends only on the arguments."""
    target = Path(path)
    if target.exists():
        return path
    import pyarrow as pa
    import pyarrow.parquet as pq

    from ._api import sweep as run_sweep

    model = Model(model_toml)
    table = run_sweep(model, grid, method=method, threads=threads, indices=(start, stop), as_frame=False)
    # text columns typed string in every chunk, also one whose cells are all empty (no `error`,
    # no `warnings`): otherwise pyarrow writes such a column as type null and the chunks of one
    # study disagree on their schema (dask.dataframe reads them as one dataset)
    arrow = pa.table({name: (pa.array(list(v), type=pa.string()) if getattr(v, "dtype", None) == object else v) for name, v in table.items()})
    _write_atomic(target, lambda tmp: pq.write_table(arrow, tmp, compression="zstd"))
    return path


def sweep(
    model: Union[Model, str, None],
    grid: Mapping[str, Any],
    client: Any = None,
    out: Union[str, "os.PathLike[str]"] = "study",
    chunk: int = 500,
    method: Optional[str] = None,
    threads: Optional[int] = None,
) -> List[str]:
    """A parameter study (the grid of :func:`epicyclic.sweep`) as one Parquet file per chunk of
    ``chunk`` grid points under ``out``; returns the chunk paths in chunk order.

    ``client``: a ``dask.distributed.Client`` (the tasks run on its workers), or ``None`` (the same
    tasks run here, one after the other, each on all cores). ``threads``: threads per task
    (default: all cores of the machine that runs it). Chunks whose file exists are not computed
    again: call again with the same arguments to resume. Raises :class:`ModelError` for a bad
    grid or when ``out`` holds a different study.
    """
    if chunk < 1:
        raise ModelError(f"chunk = {chunk}: expected at least 1 grid point per chunk", "chunk")
    m = as_model(model)
    plain = _grid(grid)
    points, columns = _points(m, plain, method)
    root = Path(out)
    _claim(root, _definition(m, plain, method, chunk, points, columns))
    tasks = [
        (m.to_toml(), plain, method, c * chunk, min((c + 1) * chunk, points), str(root / PARTITION / _chunk_name(c)), threads)
        for c in range(-(-points // chunk))
    ]
    if client is None:
        return [sweep_chunk(*t) for t in tasks]
    key = _study_key(root)
    futures = [client.submit(sweep_chunk, *t, key=f"epicyclic-sweep-{key}-{c}", pure=False) for c, t in enumerate(tasks)]
    return client.gather(futures)


def _points(model: Model, grid: Dict[str, Any], method: Optional[str]) -> Tuple[int, List[str]]:
    """Number of grid points and the table's column names; checks the grid (every value applied
    alone) before any work."""
    from . import _native

    # an empty index range solves nothing but builds and checks the whole study
    d = _native.sweep(model.to_toml(), grid, method=method, threads=1, indices=(0, 0))
    return int(d["points"]), [name for name, _, _ in d["columns"]]


def _study_key(root: Path) -> str:
    """A short stable name of the study (its directory and definition) for the task keys."""
    text = str(root.resolve()) + (root / DEFINITION).read_text(encoding="utf-8")
    return hashlib.sha1(text.encode()).hexdigest()[:12]


def _claim(root: Path, definition: Dict[str, Any]) -> None:
    path = root / DEFINITION
    text = json.dumps(definition, indent=2, sort_keys=True) + "\n"
    if path.exists():
        recorded = path.read_text(encoding="utf-8")
        if recorded != text:
            raise ModelError(f"{root} holds {_difference(json.loads(recorded), definition)} (see {path}); use another directory", "out")
        return
    _write_atomic(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


def _difference(recorded: Dict[str, Any], definition: Dict[str, Any]) -> str:
    """What a recorded study is, against ``definition``: a different study, or this sweep as an
    earlier version wrote it, with other columns."""
    def others(d: Dict[str, Any]) -> Dict[str, Any]:
        return {k: v for k, v in d.items() if k != "columns"}

    if recorded.get("kind") != "sweep" or others(recorded) != others(definition):
        return "a different study"
    if "columns" not in recorded:
        lacking = "no `warnings` column (it predates the column list in study.json)"
    else:
        missing = [c for c in definition["columns"] if c not in recorded["columns"]]
        lacking = f"other columns (without {', '.join(f'`{c}`' for c in missing)})" if missing else "other columns"
    return f"this sweep as an earlier version of epicyclic wrote it, with {lacking}; its chunk files cannot be resumed into this version's table"


def chunk_paths(out: Union[str, "os.PathLike[str]"], point: Union[int, str] = "all") -> List[Path]:
    """The finished chunk files of the study in ``out`` (of grid point ``point`` for a Monte
    Carlo grid; ``"all"`` for a sweep), in chunk order."""
    return sorted((Path(out) / f"point={point}").glob("chunk=*.parquet"))


def load(out: Union[str, "os.PathLike[str]"], use_dask: bool = False):
    """The study's table (rows sorted by grid index): a pandas DataFrame, or with ``use_dask`` a
    lazy ``dask.dataframe`` read with ``read_parquet`` (for tables larger than memory)."""
    files = [str(p) for p in chunk_paths(out)]
    if use_dask:
        import dask.dataframe as dd

        return dd.read_parquet(files)
    import pandas as pd

    return pd.concat([pd.read_parquet(f) for f in files], ignore_index=True).sort_values("index", ignore_index=True)


# -- Monte Carlo grids (MONTECARLO.md §6) ------------------------------------------------------


def mc_chunk(
    model_toml: str,
    tolerances_json: str,
    samples: int,
    seed: int,
    start: int,
    stop: int,
    path: str,
    threads: Optional[int] = None,
    design_point: Optional[int] = None,
) -> str:
    """One task: the records of samples ``start ≤ index < stop`` of one grid point's Monte Carlo
    study into the Parquet file ``path`` (skipped when it exists). Pure: the file depends only on
    the arguments (a sample is a function of the study, the seed, its index and, with independent
    streams, the design point's index)."""
    target = Path(path)
    if target.exists():
        return path
    import pyarrow as pa
    import pyarrow.parquet as pq

    from ._monte_carlo import monte_carlo

    result = monte_carlo(
        Model(model_toml),
        json.loads(tolerances_json),
        samples=samples,
        seed=seed,
        indices=(start, stop),
        threads=threads,
        as_frame=False,
        design_point=design_point,
    )
    arrow = pa.table(result.records)
    _write_atomic(target, lambda tmp: pq.write_table(arrow, tmp, compression="zstd"))
    return path


TOLERANCE_AXES = ("tolerances.", "monte_carlo.")


def _set_path(tree: Dict[str, Any], path: str, value: Any) -> None:
    """Sets the dotted ``path`` of a nested dict (tables created as needed)."""
    *tables, key = path.split(".")
    for name in tables:
        tree = tree.setdefault(name, {})
        if not isinstance(tree, dict):
            raise ModelError(f"{path}: {name} is not a table of the tolerance file", path)
    tree[key] = value


def _mc_points(model_toml: str, tolerances: str, grid: Dict[str, Any]) -> List[Tuple[Dict[str, Any], str, str]]:
    """The points of a Monte Carlo grid in grid-index order (first key slowest):
    ``(overrides {path: value}, model text, tolerance JSON)``. Paths under ``tolerances.`` or
    ``monte_carlo.`` set the tolerance file (values: a sequence); every other path is a model
    field (values as for :func:`epicyclic.sweep`)."""
    import itertools

    from . import _native
    from ._monte_carlo import canonical_tolerances

    axes = []
    for path, values in grid.items():
        if path.startswith(TOLERANCE_AXES):
            if isinstance(values, str):
                raise ModelError(f"{path} = {values!r}: a tolerance axis takes a list of values", path)
            axes.append((path, True, list(values)))
        else:  # the model axis's values as the CLI's grid writes them (checked against the model)
            texts = [dict(o)[path] for o, _ in _native.grid_points(model_toml, {path: values})]
            axes.append((path, False, texts))
    points = []
    for combination in itertools.product(*[values for _, _, values in axes]):
        m, tol = Model(model_toml), json.loads(tolerances)
        for (path, is_tolerance, _), value in zip(axes, combination):
            if is_tolerance:
                _set_path(tol, path, value)
            else:
                m.set(path, value)
        points.append((dict(zip([a[0] for a in axes], combination)), m.to_toml(), canonical_tolerances(tol)))
    return points


def _mc_definition(
    model: Model, tolerances: str, grid: Dict[str, Any], samples: int, seed: int, chunk: int, points, independent: bool
) -> Dict[str, Any]:
    definition = {
        "kind": "monte_carlo_grid",
        "model": model.to_toml(),
        "tolerances": json.loads(tolerances),
        "grid": grid,
        "samples": samples,
        "seed": seed,
        "chunk": chunk,
        "points": [overrides for overrides, _, _ in points],
        "layout": "point=P/chunk=C.parquet",
    }
    if independent:  # written only when set, so a common-stream study's definition is unchanged
        definition["independent_streams"] = True
    return definition


def monte_carlo_grid(
    model: Union[Model, str, None],
    tolerances: Any,
    grid: Mapping[str, Any],
    samples: int,
    seed: int,
    client: Any = None,
    out: Union[str, "os.PathLike[str]"] = "study",
    chunk: int = 32_768,
    threads: Optional[int] = None,
    independent_streams: bool = False,
) -> List[str]:
    """A grid of tolerance Monte Carlo studies (MONTECARLO.md §6): at every point of ``grid``
    (``{path: values}``, first key slowest: model fields as for :func:`epicyclic.sweep`, or
    tolerance-file fields under ``tolerances.`` / ``monte_carlo.`` with a list of values, e.g.
    ``{"tolerances.gears.sun": [4, 5, 6]}``) the study of
    :func:`epicyclic.monte_carlo` with ``tolerances`` (path, TOML text or dict), ``samples``
    samples and ``seed``. Returns the chunk paths, point by point in chunk order.

    Each task is one (point ``P``, chunk ``C``): samples ``C·chunk ≤ index < (C+1)·chunk`` of
    point ``P``, written to ``out/point=P/chunk=C.parquet`` (one row per sample, the columns of
    :attr:`MonteCarloResult.records`) through a temporary file and a rename. Every point uses the
    same seed (common random numbers: neighbouring designs see the same random gearboxes). The
    records are bitwise those of ``epicyclic.monte_carlo`` at the point, whatever the chunking,
    the workers and the threads, so the files are byte-identical with ``client=None`` and on any
    cluster. Existing files are skipped: call again with the same arguments to resume.
    ``independent_streams=True`` gives every point its own random stream instead (MONTECARLO.md
    §6: the point index in the high bits of the counter's stream word), for points that must be
    statistically independent; point P's records are then those of
    ``epicyclic.monte_carlo(..., design_point=P)``.
    :func:`aggregate` turns the files into one table of per-point summaries."""
    if chunk < 1:
        raise ModelError(f"chunk = {chunk}: expected at least 1 sample per chunk", "chunk")
    if samples < 1:
        raise ModelError(f"samples = {samples}: expected at least 1", "samples")
    from . import _native
    from ._monte_carlo import canonical_tolerances

    m = as_model(model)
    tol = canonical_tolerances(tolerances)
    plain = _grid(grid)
    points = _mc_points(m.to_toml(), tol, plain)
    # every point's study is built (and checked) before any work is shipped: ~1 ms each
    for _, text, point_tol in points:
        _native.monte_carlo(text, point_tol, tolerances_json=True, samples=samples, seed=seed, indices=(0, 0))
    root = Path(out)
    _claim(root, _mc_definition(m, tol, plain, samples, seed, chunk, points, independent_streams))
    tasks = [
        (
            text,
            point_tol,
            samples,
            seed,
            c * chunk,
            min((c + 1) * chunk, samples),
            str(root / f"point={p}" / _chunk_name(c)),
            threads,
            p if independent_streams else None,
        )
        for p, (_, text, point_tol) in enumerate(points)
        for c in range(-(-samples // chunk))
    ]
    if client is None:
        return [mc_chunk(*t) for t in tasks]
    key = _study_key(root)
    futures = [client.submit(mc_chunk, *t, key=f"epicyclic-mc-{key}-{i}", pure=False) for i, t in enumerate(tasks)]
    return client.gather(futures)


def point_records(out: Union[str, "os.PathLike[str]"], point: int, use_dask: bool = False):
    """The records of grid point ``point`` of a Monte Carlo grid in ``out`` (rows in sample
    order), read with pandas or, with ``use_dask``, with ``dask.dataframe.read_parquet``."""
    files = [str(p) for p in chunk_paths(out, point)]
    if use_dask:
        import dask.dataframe as dd

        frame = dd.read_parquet(files).compute()
    else:
        import pandas as pd

        frame = pd.concat([pd.read_parquet(f) for f in files], ignore_index=True)
    return frame.sort_values("sample", ignore_index=True)


def _typed(text: Any) -> Any:
    """An axis value text as a number when it is one (``"26.0"`` → 26.0), else the text (a
    tolerance axis value is kept as given)."""
    if not isinstance(text, str):
        return text
    try:
        value = json.loads(text)
    except ValueError:
        return text
    return value if isinstance(value, (int, float)) and not isinstance(value, bool) else text


def _summary_row(study: Dict[str, Any], point: int, model_toml: str, tolerances: str, out: str, use_dask: bool) -> Dict[str, Any]:
    """One point's row: its axis values and the summary of all its records (the library's
    `summarise`, the same call as a one-machine :func:`epicyclic.monte_carlo`)."""
    from . import _native
    from ._monte_carlo import records_array

    frame = point_records(out, point, use_dask)
    names = list(frame.columns)
    names = [n for n in names if n != "point"]  # dask adds the hive partition as a column
    text = _native.mc_summary(
        model_toml,
        tolerances,
        records_array(frame, names),
        tolerances_json=True,
        samples=study["samples"],
        seed=study["seed"],
    )
    summary = json.loads(text)
    row: Dict[str, Any] = {"point": point}
    row.update({path: _typed(value) for path, value in study["points"][point].items()})
    row["samples"] = summary["samples"]
    for stage in summary["stages"]:
        k = f"stage{stage['stage']}"
        for key in ("mean", "sem", "std", "std_se", "min", "max", "p50", "p90", "p95", "p99"):
            row[f"{k}_{key}"] = stage[key]
        for q in stage["quantiles"]:
            row[f"{k}_q{q['p']:g}"] = q["value"]
        row[f"{k}_exceedance"] = stage["exceedance"]["probability"]
        for kg in stage["k_gamma_eq"]:
            row[f"{k}_k_gamma_eq{kg['p']:g}"] = kg["value"]
            row[f"{k}_k_gamma_eq{kg['p']:g}_upper"] = kg["upper_bound"]
        row[f"{k}_worst_case"] = stage["worst_case"]["numerator_form"]
    row["contact_loss_fraction"] = summary["contact_loss_fraction"]
    row["band_fallbacks"] = summary["band_fallbacks"]
    row["summary"] = text
    return row


SUMMARY = "summary.parquet"


def aggregate(out: Union[str, "os.PathLike[str]"], client: Any = None, use_dask: bool = False):
    """The study in ``out`` as ONE table of per-point summaries, written to
    ``out/summary.parquet`` and returned as a pandas DataFrame.

    A sweep: its rows (each point's summary), sorted by grid index. A Monte Carlo grid: one row
    per point with its axis values, ``samples``, per stage ``stageK_mean``, ``_sem``, ``_std``,
    ``_std_se``, ``_min``, ``_max``, ``_p50``, ``_p90``, ``_p95``, ``_p99``, ``_qP`` (each requested
    quantile), ``_exceedance``, ``_k_gamma_eqP`` (and ``_upper``), ``_worst_case``, then
    ``contact_loss_fraction``, ``band_fallbacks`` and ``summary`` (the point's whole summary as
    JSON, as :attr:`MonteCarloResult.summary`). The quantiles are exact order statistics of all
    the point's samples (MONTECARLO.md §5.2): the summary equals a one-machine
    :func:`epicyclic.monte_carlo` of the point bit for bit. Records are read with pandas, or with
    ``dask.dataframe.read_parquet`` (``use_dask``); with a ``client`` the per-point summaries
    are tasks on the cluster. Raises :class:`ModelError` when chunks are missing (run the study
    again to complete it)."""
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq

    root = Path(out)
    study = json.loads((root / DEFINITION).read_text(encoding="utf-8"))
    if study["kind"] == "sweep":
        expected = {"all": -(-study["points"] // study["chunk"])}
    else:
        expected = {p: -(-study["samples"] // study["chunk"]) for p in range(len(study["points"]))}
    missing = sum(n - len(chunk_paths(root, p)) for p, n in expected.items())
    if missing:
        raise ModelError(f"{root}: {missing} chunk file(s) missing; run the study again to complete it", "out")
    if study["kind"] == "sweep":
        table = load(root, use_dask=use_dask)
        if use_dask:
            table = table.compute().drop(columns=["point"]).sort_values("index", ignore_index=True)
            # dask reads text as pyarrow strings; pandas' own reader gives its default text dtype
            text = pd.Series(["text"]).dtype
            table = table.astype({c: text for c, t in table.dtypes.items() if isinstance(t, pd.StringDtype) and t != text})
    else:
        from . import _native

        points = _mc_points(study["model"], json.dumps(study["tolerances"]), study["grid"])
        args = [(study, p, text, tol, str(root), use_dask) for p, (_, text, tol) in enumerate(points)]
        if client is None:
            rows = [_summary_row(*a) for a in args]
        else:
            rows = client.gather([client.submit(_summary_row, *a, pure=False) for a in args])
        table = pd.DataFrame(rows)
    arrow = pa.Table.from_pandas(table, preserve_index=False)
    _write_atomic(root / SUMMARY, lambda tmp: pq.write_table(arrow, tmp, compression="zstd"))
    return table
