"""Benchmark of issue 14 (Monte Carlo half): a 20-point × 10⁵-sample tolerance Monte Carlo grid
(20 stage-1 pressure angles from 20° to 34°, examples/tolerances-class5.toml, seed 2026) run

- by the CLI, one `epicyclic mc --samples 100000 --set …` per point (`--threads 1` and `2`;
  needs EPICYCLIC_CLI or target/release/epicyclic),
- by a Python loop of `epicyclic.monte_carlo` over the points (threads 1 and 2, summary only),
- by `epicyclic.distributed.monte_carlo_grid` with `client=None` and on a LocalCluster of 1 and 2
  worker processes (1 thread each) on 127.0.0.1, chunks of 25 000 samples (80 tasks), followed by
  `aggregate` (timed apart).

Prints wall times (one run each, `REPEAT` to change), the per-task overhead of the cluster runs
((workers × wall − serial one-call loop) / tasks) and their efficiency (serial / (workers × wall)).
The machine may be shared: print `uptime` with the figures.

    python crates/epicyclic-py/bench/distributed_mc.py
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import epicyclic
from epicyclic import distributed

REPEAT = int(os.environ.get("REPEAT", "1"))
SAMPLES = int(os.environ.get("SAMPLES", "100000"))
POINTS = 20
CHUNK = 25_000
ROOT = Path(__file__).resolve().parents[3]
TOLERANCES = ROOT / "examples" / "tolerances-class5.toml"
PATH = "stage1.drive_pressure_angle_deg"
ANGLES = [float(a) for a in np.linspace(20, 34, POINTS)]
GRID = {PATH: ANGLES}


def best(fn):
    times = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def cli(threads):
    exe = os.environ.get("EPICYCLIC_CLI", str(ROOT / "target" / "release" / "epicyclic"))
    for angle in ANGLES:
        args = [exe, "mc", "--tolerances", str(TOLERANCES), "--samples", str(SAMPLES), "--seed", "2026"]
        args += ["--threads", str(threads), "--set", f"{PATH}={angle!r}", "--format", "json"]
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)


def loop(threads):
    model = epicyclic.Model.preset("paper")
    for angle in ANGLES:
        epicyclic.monte_carlo(model.copy().set(PATH, float(angle)), TOLERANCES, samples=SAMPLES, seed=2026, threads=threads, records=False)


def study(client, threads=1, aggregate_times=None):
    out = tempfile.mkdtemp(prefix="epicyclic-bench-mc-")
    distributed.monte_carlo_grid("paper", TOLERANCES, GRID, SAMPLES, 2026, client=client, out=out, chunk=CHUNK, threads=threads)
    if aggregate_times is not None:
        t0 = time.perf_counter()
        distributed.aggregate(out, client=client)
        aggregate_times.append(time.perf_counter() - t0)
    shutil.rmtree(out)


def main():
    from dask.distributed import Client, LocalCluster

    print(subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip(), flush=True)
    rows = {}

    def row(name, t):
        rows[name] = t
        print(f"{t:8.3f} s  {name}", flush=True)

    if os.environ.get("CLUSTER_ONLY"):  # only the cluster rows (serial loop time from the environment)
        serial = float(os.environ["SERIAL_S"])
    else:
        row("CLI mc per point --threads 1", best(lambda: cli(1)))
        row("CLI mc per point --threads 2", best(lambda: cli(2)))
        row("epicyclic.monte_carlo loop threads=1", best(lambda: loop(1)))
        row("epicyclic.monte_carlo loop threads=2", best(lambda: loop(2)))
        agg = []
        row("distributed.monte_carlo_grid client=None threads=1", best(lambda: study(None, 1, agg)))
        print(f"{agg[-1]:8.3f} s  (aggregate, pandas, 20 points)", flush=True)
        serial = rows["epicyclic.monte_carlo loop threads=1"]
    tasks = POINTS * -(-SAMPLES // CHUNK)
    for workers in (1, 2):
        with LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
            scheduler_kwargs={"dashboard_address": "127.0.0.1:0"},
        ) as c:
            with Client(c) as client:
                client.run(lambda: __import__("epicyclic"))  # warm-up: imports on the workers
                agg = []
                wall = best(lambda: study(client, 1, agg))
        row(f"distributed.monte_carlo_grid LocalCluster {workers} worker(s)", wall)
        print(f"{agg[-1]:8.3f} s  (aggregate on the cluster)", flush=True)
        overhead = (workers * wall - serial) / tasks
        print(f"# {workers} worker(s): {tasks} tasks, per-task overhead {overhead * 1e3:.1f} ms, efficiency {serial / (workers * wall):.2f}", flush=True)
    print(subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip(), flush=True)


if __name__ == "__main__":
    sys.exit(main())
