"""Benchmark of issue 14: a 10⁴-point exact sweep (100 stage-1 pressure angles × 100 ring
eccentricities) run

- by the CLI (`epicyclic sweep --threads 1`, `--threads 2`; needs EPICYCLIC_CLI or
  target/release/epicyclic),
- by `epicyclic.sweep` in one call (threads 1 and 2) and by a Python loop of `epicyclic.run`
  (the "local loop", on 1 000 of the points, scaled),
- by `epicyclic.distributed.sweep` with `client=None` and on a LocalCluster of 1 and 2 worker
  processes (1 thread each) on 127.0.0.1, chunks of 500 points (20 tasks).

Prints wall times (best of `REPEAT`), the per-task overhead of the cluster runs
((workers × wall − serial one-call time) / tasks) and their efficiency (serial / (workers × wall)).

    python crates/epicyclic-py/bench/distributed_sweep.py
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import epicyclic
from epicyclic import distributed

REPEAT = int(os.environ.get("REPEAT", "2"))
GRID = {"stage1.drive_pressure_angle_deg": "20:34:100", "errors.ring.eccentricity_um": "0:40:100"}
POINTS = 10_000
CHUNK = 500
ROOT = Path(__file__).resolve().parents[3]


def best(fn):
    times = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def fresh_dir():
    return tempfile.mkdtemp(prefix="epicyclic-bench-")


def cli(threads):
    exe = os.environ.get("EPICYCLIC_CLI", str(ROOT / "target" / "release" / "epicyclic"))
    out = fresh_dir()
    args = [exe, "sweep", "--threads", str(threads), "--progress", "never", "--out", out]
    for path, values in GRID.items():
        args += ["--param", f"{path}={values}"]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    shutil.rmtree(out)


def local_loop():
    import numpy as np

    model = epicyclic.Model.preset("paper")
    for angle in np.linspace(20, 34, 10):
        for ecc in np.linspace(0, 40, 100):
            epicyclic.run(model.copy().set("stage1.drive_pressure_angle_deg", float(angle)).set("errors.ring.eccentricity_um", float(ecc)))


def study(client, threads=1):
    out = fresh_dir()
    distributed.sweep("paper", GRID, client=client, out=out, chunk=CHUNK, threads=threads)
    shutil.rmtree(out)


def main():
    from dask.distributed import Client, LocalCluster

    rows = {}

    class Rows(dict):
        def __setitem__(self, name, t):
            super().__setitem__(name, t)
            print(f"{t:8.3f} s  {name}", flush=True)

    rows = Rows()
    rows["CLI sweep --threads 1"] = best(lambda: cli(1))
    rows["CLI sweep --threads 2"] = best(lambda: cli(2))
    rows["epicyclic.sweep threads=1"] = best(lambda: epicyclic.sweep("paper", GRID, threads=1))
    rows["epicyclic.sweep threads=2"] = best(lambda: epicyclic.sweep("paper", GRID, threads=2))
    rows["Python loop of run (scaled from 1000 points)"] = best(local_loop) * POINTS / 1000
    rows["distributed.sweep client=None threads=1"] = best(lambda: study(None, threads=1))
    serial = rows["epicyclic.sweep threads=1"]
    tasks = POINTS // CHUNK
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None, scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}) as c:
            with Client(c) as client:
                study(client)  # warm-up: imports on the workers
                wall = best(lambda: study(client))
        rows[f"distributed.sweep LocalCluster {workers} worker(s)"] = wall
        overhead = (workers * wall - serial) / tasks
        print(f"# {workers} worker(s): per-task overhead {overhead * 1e3:.1f} ms, efficiency {serial / (workers * wall):.2f}", flush=True)


if __name__ == "__main__":
    sys.exit(main())
