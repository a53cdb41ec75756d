"""`epicyclic.distributed.sweep`: deterministic chunks, atomic per-chunk Parquet files, resume by
skipping existing files, byte-identical files with and without a cluster. The clusters run on
127.0.0.1 only, each test bounded by explicit timeouts."""

import concurrent.futures
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import epicyclic
from epicyclic import ModelError, distributed

pytest.importorskip("pyarrow")
pytest.importorskip("pandas")

# 4 × 5 = 20 points: chunks of 6 give 4 files (the last one short)
SMALL = {"stage1.drive_pressure_angle_deg": "20:32:4", "errors.ring.eccentricity_um": [0, 5, 10, 15, 20]}
# 60 × 40 = 2400 points in 48 chunks of 50 (~35 ms of work each): long enough to kill a worker mid-study
LARGE = {"stage1.drive_pressure_angle_deg": "20:34:60", "errors.ring.eccentricity_um": "0:40:40"}


def _files(out: Path):
    return {p.name: p.read_bytes() for p in distributed.chunk_paths(out)}


def test_local_study_equals_the_one_call_sweep_and_resumes(tmp_path):
    paths = distributed.sweep("paper", SMALL, out=tmp_path, chunk=6)
    assert [Path(p).name for p in paths] == [f"chunk={c:05d}.parquet" for c in range(4)]
    assert all(Path(p).parent.name == "point=all" for p in paths)
    table = distributed.load(tmp_path)
    whole = epicyclic.sweep("paper", SMALL)
    assert table.equals(whole)  # same rows, same bits, same column types
    # resume: a lost chunk is computed again, the others are not touched
    before = {p: os.stat(p).st_mtime_ns for p in paths}
    first = Path(paths[1]).read_bytes()
    os.unlink(paths[1])
    again = distributed.sweep("paper", SMALL, out=tmp_path, chunk=6)
    assert again == paths and Path(paths[1]).read_bytes() == first
    assert all(os.stat(p).st_mtime_ns == before[p] for p in paths if p != paths[1])
    assert not list(tmp_path.rglob("*.tmp"))
    with pytest.raises(ModelError) as info:
        distributed.sweep("paper", SMALL, out=tmp_path, chunk=5)  # a different study
    assert info.value.field == "out"
    # dask.dataframe reads the same files (adding the hive partition `point` as a column)
    lazy = distributed.load(tmp_path, use_dask=True).compute().sort_values("index", ignore_index=True)
    assert lazy["stage1_lsc"].to_numpy().tobytes() == whole["stage1_lsc"].to_numpy().tobytes()
    assert list(lazy["status"]) == list(whole["status"]) and set(lazy["point"].astype(str)) == {"all"}


def _bounded(fn, *args, timeout=180, **kwargs):
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        return pool.submit(fn, *args, **kwargs).result(timeout=timeout)


def test_local_cluster_gives_identical_files(tmp_path):
    dd = pytest.importorskip("distributed")
    local = tmp_path / "local"
    distributed.sweep("paper", SMALL, out=local, chunk=6)
    with dd.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as cluster:
        with dd.Client(cluster, timeout=60) as client:
            _bounded(distributed.sweep, "paper", SMALL, client=client, out=tmp_path / "cluster", chunk=6, threads=1)
    assert _files(tmp_path / "cluster") == _files(local)


def _start(args, log):
    return subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)


def test_real_cluster_survives_a_killed_worker(tmp_path):
    pytest.importorskip("distributed")
    from distributed import Client

    dask = str(Path(sys.executable).with_name("dask"))
    scheduler_file = tmp_path / "scheduler.json"
    log = open(tmp_path / "cluster.log", "w")
    common = ["--scheduler-file", str(scheduler_file), "--no-dashboard"]
    procs = [_start([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", *common], log)]
    try:
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        worker = [dask, "worker", "--host", "127.0.0.1", "--nthreads", "1", "--no-nanny", *common]
        workers = [_start(worker + ["--name", name], log) for name in ("w0", "w1")]
        procs += workers
        with Client(scheduler_file=str(scheduler_file), timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
            out = tmp_path / "cluster"
            with concurrent.futures.ThreadPoolExecutor(1) as pool:
                study = pool.submit(distributed.sweep, "paper", LARGE, client=client, out=out, chunk=50, threads=1)
                # kill worker w0 (SIGKILL: no goodbye to the scheduler) while it holds a task
                deadline = time.monotonic() + 60
                victim = None
                while victim is None and time.monotonic() < deadline:
                    done = len(distributed.chunk_paths(out))
                    busy = {client.scheduler_info()["workers"][a]["name"]: n for a, n in client.processing().items() if n}
                    if done >= 2 and busy.get("w0"):
                        victim = workers[0]
                    time.sleep(0.01)
                assert victim is not None, "w0 never held a task"
                finished_before_kill = len(distributed.chunk_paths(out))
                victim.send_signal(signal.SIGKILL)
                paths = study.result(timeout=180)
        assert finished_before_kill < 48, "the study ended before the kill"
        assert victim.wait(timeout=10) == -signal.SIGKILL
        assert len(paths) == 48
        local = tmp_path / "local"
        distributed.sweep("paper", LARGE, out=local, chunk=50)
        assert _files(out) == _files(local)  # file for file, byte for byte
        definition = json.loads((out / "study.json").read_text())
        assert definition["points"] == 2400 and definition["chunk"] == 50
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.kill()
            p.wait(timeout=10)
        log.close()
