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
pd = pytest.importorskip("pandas")

# 4 × 5 = 20 points: chunks of 6 give 4 files (the last one short)
SMALL = {"stage1.drive_pressure_angle_deg": "20:32:4", "errors.ring.eccentricity_um": [0, 5, 10, 15, 20]}
# 60 × 40 = 2400 points in 48 chunks of 50 (~35 ms of work each): long enough to kill a worker mid-study
LARGE = {"stage1.drive_pressure_angle_deg": "20:34:60", "errors.ring.eccentricity_um": "0:40:40"}


TOLERANCES = Path(__file__).resolve().parents[3] / "examples" / "tolerances-fixed-6um.toml"
# Monte Carlo grids: 2 × 2 points of 3000 samples in chunks of 1000 (12 files, ~0.2 s of work) …
# (the model's own error fields do not enter a Monte Carlo study: the tolerances draw them)
MC_SMALL = {"coupling.stiffness_n_per_m": [5e9, 1e10], "stage1.drive_pressure_angle_deg": [20.0, 30.0]}
# … and 4 points × 12 288 samples in chunks of 2048 (24 tasks of ~30 ms): to kill a worker mid-study
MC_LARGE = {"stage1.drive_pressure_angle_deg": [20.0, 24.0, 28.0, 32.0]}


def _files(out: Path):
    """Every chunk file of a study, by its path below ``out``."""
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("chunk=*.parquet"))}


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


def test_monte_carlo_grid_equals_one_machine_runs_and_resumes(tmp_path):
    paths = distributed.monte_carlo_grid("paper", TOLERANCES, MC_SMALL, samples=3000, seed=2026, out=tmp_path, chunk=1000)
    assert len(paths) == 12 and paths[4].endswith("point=1/chunk=00001.parquet")
    table = distributed.aggregate(tmp_path)
    assert table.equals(pd.read_parquet(tmp_path / "summary.parquet"))  # ONE table file
    assert distributed.aggregate(tmp_path, use_dask=True).equals(table)  # read_parquet route
    base = epicyclic.Model.preset("paper")
    for p, (k, angle) in enumerate([(5e9, 20.0), (5e9, 30.0), (1e10, 20.0), (1e10, 30.0)]):
        model = base.copy().set("coupling.stiffness_n_per_m", k).set("stage1.drive_pressure_angle_deg", angle)
        one = epicyclic.monte_carlo(model, TOLERANCES, samples=3000, seed=2026)
        # exact order statistics and compensated sums over all chunks: the one-machine summary
        assert json.loads(table["summary"][p]) == one.summary, p
        assert table["stage1_p95"][p] == one.stages[0]["p95"] and table["stage2_q0.99"][p] == one.stages[1]["p99"]
        assert table["coupling.stiffness_n_per_m"][p] == k and table["stage1.drive_pressure_angle_deg"][p] == angle
        assert distributed.point_records(tmp_path, p).equals(one.records), p
    # resume: a lost chunk is computed again (same bytes), the others are not touched
    before = {p: os.stat(p).st_mtime_ns for p in paths}
    first = Path(paths[7]).read_bytes()
    os.unlink(paths[7])
    with pytest.raises(ModelError) as info:
        distributed.aggregate(tmp_path)
    assert info.value.field == "out" and "1 chunk file(s) missing" in str(info.value)
    again = distributed.monte_carlo_grid("paper", TOLERANCES, MC_SMALL, samples=3000, seed=2026, out=tmp_path, chunk=1000)
    assert again == paths and Path(paths[7]).read_bytes() == first
    assert all(os.stat(p).st_mtime_ns == before[p] for p in paths if p != paths[7])
    with pytest.raises(ModelError) as info:  # another seed is another study
        distributed.monte_carlo_grid("paper", TOLERANCES, MC_SMALL, samples=3000, seed=7, out=tmp_path, chunk=1000)
    assert info.value.field == "out"
    with pytest.raises(ModelError) as info:  # a bad tolerance is refused before any task runs
        distributed.monte_carlo_grid("paper", {"monte_carlo": {"quantiles": [2.0]}}, MC_SMALL, 10, 1, out=tmp_path / "x")
    assert info.value.field == "monte_carlo.quantiles[0]" and not (tmp_path / "x").exists()


def test_independent_streams_give_each_point_its_own_draws(tmp_path):
    # MONTECARLO §6: with independent_streams the point index sits in the high bits of the stream
    # word. Two points with the SAME model (an axis that does not enter a Monte Carlo study: the
    # tolerances draw the errors) then differ only by their draws; point 0 keeps the common
    # stream (index 0), and point P's records are those of monte_carlo(..., design_point=P).
    grid = {"errors.ring.eccentricity_um": [0.0, 5.0]}
    distributed.monte_carlo_grid(
        "paper", TOLERANCES, grid, samples=800, seed=3, out=tmp_path, chunk=500, independent_streams=True
    )
    common = epicyclic.monte_carlo("paper", TOLERANCES, samples=800, seed=3)
    own = epicyclic.monte_carlo("paper", TOLERANCES, samples=800, seed=3, design_point=1)
    assert distributed.point_records(tmp_path, 0).equals(common.records)
    assert distributed.point_records(tmp_path, 1).equals(own.records)
    assert not own.records["lsc_stage1"].equals(common.records["lsc_stage1"])
    table = distributed.aggregate(tmp_path)
    assert json.loads(table["summary"][1]) == own.summary
    assert json.loads((tmp_path / "study.json").read_text())["independent_streams"] is True
    with pytest.raises(ModelError) as info:  # the common-stream study is another study
        distributed.monte_carlo_grid("paper", TOLERANCES, grid, samples=800, seed=3, out=tmp_path, chunk=500)
    assert info.value.field == "out"
    with pytest.raises(ModelError) as info:  # 24 bits of the stream word
        epicyclic.monte_carlo("paper", TOLERANCES, samples=10, seed=3, design_point=1 << 24)
    assert info.value.field == "design_point"
    with pytest.raises(ModelError) as info:  # a negative index is refused the same way
        epicyclic.monte_carlo("paper", TOLERANCES, samples=10, seed=3, design_point=-1)
    assert info.value.field == "design_point" and "-1" in str(info.value)


def test_monte_carlo_grid_over_tolerance_fields(tmp_path):
    # tolerance classes × a model field: the tolerance axis sets the tolerance file's field
    class5 = TOLERANCES.with_name("tolerances-class5.toml")
    grid = {"tolerances.gears.sun": [4, 6], "stage1.drive_pressure_angle_deg": [20.0, 30.0]}
    distributed.monte_carlo_grid("paper", class5, grid, samples=1500, seed=1, out=tmp_path, chunk=1000)
    table = distributed.aggregate(tmp_path)
    assert table["tolerances.gears.sun"].tolist() == [4, 4, 6, 6]
    text = class5.read_text().replace("sun = 5", "sun = 6", 1)
    assert text != class5.read_text()
    model = epicyclic.Model.preset("paper").set("stage1.drive_pressure_angle_deg", 30.0)
    one = epicyclic.monte_carlo(model, text, samples=1500, seed=1)
    assert json.loads(table["summary"][3]) == one.summary
    assert table["stage1_p95"][2] != table["stage1_p95"][3]  # the model axis changes the result
    assert table["stage1_p95"][1] != table["stage1_p95"][3]  # and so does the tolerance class
    with pytest.raises(ModelError) as info:
        distributed.monte_carlo_grid("paper", class5, {"tolerances.gears.sun": [99]}, 10, 1, out=tmp_path / "bad")
    assert info.value.field == "tolerances.gears.sun"


def test_sweep_aggregate_is_the_sweep_table(tmp_path):
    distributed.sweep("paper", SMALL, out=tmp_path, chunk=6)
    table = distributed.aggregate(tmp_path)
    assert table.equals(epicyclic.sweep("paper", SMALL))
    assert pd.read_parquet(tmp_path / "summary.parquet").equals(table)
    assert distributed.aggregate(tmp_path, use_dask=True).equals(table)


def _listening(pids):
    """The addresses the processes ``pids`` listen on (TCP)."""
    psutil = pytest.importorskip("psutil")  # a dependency of distributed
    found = []
    for pid in pids:
        connections = psutil.Process(pid).net_connections(kind="inet")
        found += [c.laddr for c in connections if c.status == psutil.CONN_LISTEN]
    return found


def _loopback_only(pids):
    addresses = _listening(pids)
    assert addresses and all(a.ip == "127.0.0.1" for a in addresses), addresses


# The scheduler always serves HTTP (health, metrics) even without a dashboard: on port 8787 by
# default ("Port 8787 is already in use" when another cluster has it) and, for `dask scheduler
# --no-dashboard`, on 0.0.0.0. An explicit loopback address with port 0 keeps it on 127.0.0.1.
HTTP_LOOPBACK = "127.0.0.1:0"


def _bounded(fn, *args, timeout=180, **kwargs):
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        return pool.submit(fn, *args, **kwargs).result(timeout=timeout)


def test_local_cluster_gives_identical_files(tmp_path):
    dd = pytest.importorskip("distributed")
    local = tmp_path / "local"
    distributed.sweep("paper", SMALL, out=local, chunk=6)
    with dd.LocalCluster(
        n_workers=2,
        threads_per_worker=1,
        processes=True,
        host="127.0.0.1",
        dashboard_address=None,
        scheduler_kwargs={"dashboard_address": HTTP_LOOPBACK},
    ) as cluster:
        with dd.Client(cluster, timeout=60) as client:
            _loopback_only([os.getpid(), *client.run(os.getpid).values()])
            _bounded(distributed.sweep, "paper", SMALL, client=client, out=tmp_path / "cluster", chunk=6, threads=1)
            mc = {"samples": 3000, "seed": 2026, "chunk": 1000}
            _bounded(distributed.monte_carlo_grid, "paper", TOLERANCES, MC_SMALL, client=client, out=tmp_path / "mc-cluster", threads=1, **mc)
            cluster_table = _bounded(distributed.aggregate, tmp_path / "mc-cluster", client=client)
    assert _files(tmp_path / "cluster") == _files(local)
    distributed.monte_carlo_grid("paper", TOLERANCES, MC_SMALL, out=tmp_path / "mc-local", **mc)
    assert _files(tmp_path / "mc-cluster") == _files(tmp_path / "mc-local") and len(_files(tmp_path / "mc-local")) == 12
    assert cluster_table.equals(distributed.aggregate(tmp_path / "mc-local"))


def _start(args, log):
    return subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)


def _kill_mid_study(client, workers, name, study, out, tasks):
    """Runs ``study()`` (returning the chunk paths) in a thread and SIGKILLs worker ``name`` (no
    goodbye to the scheduler) while it holds a task, after at least 2 files are written; returns
    the paths and the number of files written before the kill."""
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        running = pool.submit(study)
        deadline = time.monotonic() + 60
        victim = None
        while victim is None and time.monotonic() < deadline:
            done = len(list(out.rglob("chunk=*.parquet")))
            busy = {client.scheduler_info()["workers"][a]["name"]: n for a, n in client.processing().items() if n}
            if done >= 2 and busy.get(name):
                victim = workers[name]
            time.sleep(0.01)
        assert victim is not None, f"{name} never held a task"
        finished_before_kill = len(list(out.rglob("chunk=*.parquet")))
        victim.send_signal(signal.SIGKILL)
        paths = running.result(timeout=180)
    assert finished_before_kill < tasks, "the study ended before the kill"
    assert victim.wait(timeout=10) == -signal.SIGKILL
    assert len(paths) == tasks
    return paths


def test_real_cluster_survives_a_killed_worker(tmp_path):
    pytest.importorskip("distributed")
    from distributed import Client

    dask = str(Path(sys.executable).with_name("dask"))
    scheduler_file = tmp_path / "scheduler.json"
    log = open(tmp_path / "cluster.log", "w")
    common = ["--scheduler-file", str(scheduler_file), "--no-dashboard"]
    scheduler = [dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--dashboard-address", HTTP_LOOPBACK]
    procs = [_start(scheduler + common, log)]
    try:
        deadline = time.monotonic() + 60
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.1)
        worker = [dask, "worker", "--host", "127.0.0.1", "--dashboard-address", HTTP_LOOPBACK, "--nthreads", "1", "--no-nanny", *common]
        workers = {name: _start(worker + ["--name", name], log) for name in ("w0", "w1")}
        procs += workers.values()
        with Client(scheduler_file=str(scheduler_file), timeout=60) as client:
            client.wait_for_workers(2, timeout=60)
            _loopback_only([p.pid for p in procs])
            out = tmp_path / "cluster"
            study = lambda: distributed.sweep("paper", LARGE, client=client, out=out, chunk=50, threads=1)  # noqa: E731
            _kill_mid_study(client, workers, "w0", study, out, 48)
            # a fresh worker joins; the Monte Carlo grid loses w1 mid-study
            workers["w2"] = _start(worker + ["--name", "w2"], log)
            procs.append(workers["w2"])
            client.wait_for_workers(2, timeout=60)
            mc_out = tmp_path / "mc-cluster"
            mc = {"samples": 12_288, "seed": 2026, "chunk": 2048}
            study = lambda: distributed.monte_carlo_grid(  # noqa: E731
                "paper", TOLERANCES, MC_LARGE, client=client, out=mc_out, threads=1, **mc
            )
            _kill_mid_study(client, workers, "w1", study, mc_out, 24)
        local = tmp_path / "local"
        distributed.sweep("paper", LARGE, out=local, chunk=50)
        assert _files(out) == _files(local)  # file for file, byte for byte
        definition = json.loads((out / "study.json").read_text())
        assert definition["points"] == 2400 and definition["chunk"] == 50
        distributed.monte_carlo_grid("paper", TOLERANCES, MC_LARGE, out=tmp_path / "mc-local", **mc)
        assert _files(mc_out) == _files(tmp_path / "mc-local") and len(_files(mc_out)) == 24
    finally:
        for p in reversed(procs):
            if p.poll() is None:
                p.kill()
            p.wait(timeout=10)
        log.close()


# the ring's eccentricity where the linear law goes into tension (from 60 µm on): chunks of 4
# points give a chunk without warnings, one where they start and one where every row has them
WARNED = {"errors.ring.eccentricity_um": "0:100:11"}


def test_sweep_warnings_survive_chunks_dask_and_aggregate(tmp_path):
    """The `warnings` column of a distributed sweep equals the one-call sweep's, read with
    pandas, with dask (every chunk file has the same schema, text typed string even where all
    cells are empty) and through `aggregate`."""
    distributed.sweep("paper", WARNED, out=tmp_path, chunk=4)
    whole = epicyclic.sweep("paper", WARNED)
    # every paper-preset row carries the ISO 6336 stiffness warning; the tension one starts at 60 µm
    assert ["carries tension" in w for w in whole["warnings"]] == [False] * 6 + [True] * 5
    assert distributed.load(tmp_path).equals(whole)
    lazy = distributed.load(tmp_path, use_dask=True).compute().sort_values("index", ignore_index=True)
    assert list(lazy["warnings"].fillna("")) == list(whole["warnings"].fillna(""))
    assert distributed.aggregate(tmp_path).equals(whole)
    assert distributed.aggregate(tmp_path, use_dask=True).equals(whole)


def test_sweep_study_of_an_earlier_version_is_refused_naming_the_missing_column(tmp_path):
    """A study.json without the column list (what versions before the `warnings` column wrote)
    is refused, the message naming the column, and its files are left as they were."""
    distributed.sweep("paper", SMALL, out=tmp_path, chunk=6)
    path = tmp_path / "study.json"
    definition = json.loads(path.read_text())
    del definition["columns"]
    path.write_text(json.dumps(definition, indent=2, sort_keys=True) + "\n")
    with pytest.raises(ModelError) as info:
        distributed.sweep("paper", SMALL, out=tmp_path, chunk=6)
    assert info.value.field == "out" and "`warnings` column" in str(info.value), str(info.value)
