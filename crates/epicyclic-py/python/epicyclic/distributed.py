"""Studies on a Dask cluster, resumable, with files identical to a local run.

``pip install "epicyclic[dask]"`` (dask.distributed, pandas, pyarrow).

A study is cut into deterministic chunks of grid points (chunk ``C`` holds grid indices
``C·chunk ≤ index < (C+1)·chunk``). Each chunk is one task, a pure function of (model, grid,
method, chunk): it runs the library's parallel sweep over its points (:func:`epicyclic.sweep`
with ``indices``) and writes one Parquet file ``out/point=all/chunk=C.parquet`` atomically (a
temporary file in the same directory, then a rename), returning its path. A sweep's points are
cheap (under a millisecond each) against a task's ~5 ms of scheduling, so a task is a chunk of
points, never one; a Monte Carlo study (one directory ``point=P`` per grid point, its sample
chunks inside) will use the same layout. Existing chunk files are skipped, so submitting the same
study again after any failure (a killed worker, a lost cluster, Ctrl-C) computes only the missing
chunks. Rows are bitwise independent of threads, workers and order, and the Parquet writer is
deterministic, so the files are byte-identical with ``client=None`` (the same tasks run locally)
and on any cluster.

``out/study.json`` records the definition; a directory holding a different study is refused.
"""

import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Union

from ._errors import ModelError
from ._model import Model, as_model

__all__ = ["sweep", "chunk_paths", "load"]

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


def _definition(model: Model, grid: Dict[str, Any], method: Optional[str], chunk: int, points: int) -> Dict[str, Any]:
    return {
        "kind": "sweep",
        "model": model.to_toml(),
        "grid": grid,
        "method": method,
        "chunk": chunk,
        "points": points,
        "layout": f"{PARTITION}/chunk=C.parquet",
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
    arrow = pa.table({name: (list(v) if getattr(v, "dtype", None) == object else v) for name, v in table.items()})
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
    points = _points(m, plain, method)
    root = Path(out)
    _claim(root, _definition(m, plain, method, chunk, points))
    tasks = [
        (m.to_toml(), plain, method, c * chunk, min((c + 1) * chunk, points), str(root / PARTITION / _chunk_name(c)), threads)
        for c in range(-(-points // chunk))
    ]
    if client is None:
        return [sweep_chunk(*t) for t in tasks]
    key = _study_key(root)
    futures = [client.submit(sweep_chunk, *t, key=f"epicyclic-sweep-{key}-{c}", pure=False) for c, t in enumerate(tasks)]
    return client.gather(futures)


def _points(model: Model, grid: Dict[str, Any], method: Optional[str]) -> int:
    """Number of grid points; checks the grid (every value applied alone) before any work."""
    from . import _native

    # an empty index range solves nothing but builds and checks the whole study
    d = _native.sweep(model.to_toml(), grid, method=method, threads=1, indices=(0, 0))
    return int(d["points"])


def _study_key(root: Path) -> str:
    """A short stable name of the study (its directory and definition) for the task keys."""
    text = str(root.resolve()) + (root / DEFINITION).read_text(encoding="utf-8")
    return hashlib.sha1(text.encode()).hexdigest()[:12]


def _claim(root: Path, definition: Dict[str, Any]) -> None:
    path = root / DEFINITION
    text = json.dumps(definition, indent=2, sort_keys=True) + "\n"
    if path.exists():
        if path.read_text(encoding="utf-8") != text:
            raise ModelError(f"{root} holds a different study (see {path}); use another directory", "out")
        return
    _write_atomic(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))


def chunk_paths(out: Union[str, "os.PathLike[str]"]) -> List[Path]:
    """The finished chunk files of the study in ``out``, in chunk order."""
    return sorted((Path(out) / PARTITION).glob("chunk=*.parquet"))


def load(out: Union[str, "os.PathLike[str]"], use_dask: bool = False):
    """The study's table (rows sorted by grid index): a pandas DataFrame, or with ``use_dask`` a
    lazy ``dask.dataframe`` read with ``read_parquet`` (for tables larger than memory)."""
    files = [str(p) for p in chunk_paths(out)]
    if use_dask:
        import dask.dataframe as dd

        return dd.read_parquet(files)
    import pandas as pd

    return pd.concat([pd.read_parquet(f) for f in files], ignore_index=True).sort_values("index", ignore_index=True)
