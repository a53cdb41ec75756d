"""`monte_carlo` on a planetary (topology) model: the same library calls as `epicyclic mc
--preset demo-30-30-90`, so the summary equals the CLI's JSON and the records the CLI's record
file bit for bit; the record layout names mesh groups `stage{k}` and planets `star{i}`."""

import csv

import numpy as np
import pytest

import epicyclic
from epicyclic import ModelError

from conftest import ROOT

TOLERANCES = ROOT / "examples" / "tolerances-demo-30-30-90.toml"
N = 5000


@pytest.fixture(scope="module")
def study():
    return epicyclic.monte_carlo("demo-30-30-90", TOLERANCES, samples=N, seed=2026, threads=2, as_frame=False)


def test_planetary_summary_equals_cli_json(study, cli_json):
    cli = cli_json("mc", "--preset", "demo-30-30-90", "--tolerances", str(TOLERANCES), "--samples", str(N), "--seed", "2026")
    assert set(study.summary) == set(cli) - {"model", "tolerances", "sobol_stage1"}
    for key, value in study.summary.items():
        assert value == cli[key], key  # parsed JSON numbers: equal floats are equal bits
    assert study.summary["stars"] == 3 and len(study.stages) == 2


def test_planetary_records_equal_cli_record_files(study, run_cli, tmp_path):
    done = run_cli(
        "mc", "--preset", "demo-30-30-90", "--tolerances", str(TOLERANCES), "--samples", str(N),
        "--seed", "2026", "--out", str(tmp_path), "--records", "csv", "--format", "json",
    )
    assert done.returncode == 0, done.stderr
    rows = []
    for path in sorted((tmp_path / "chunks").glob("chunk-*.csv")):
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader)
            rows += list(reader)
    records = study.records
    assert list(records) == header and len(rows) == N
    assert "lsc_max_stage2_star3" in header
    for c, name in enumerate(header):
        cli = np.array([float(r[c]) for r in rows])
        if records[name].dtype == np.float64:
            assert records[name].tobytes() == cli.tobytes(), name
        else:
            assert (records[name].astype(np.int64) == cli.astype(np.int64)).all(), name


def test_planetary_model_object_and_set(study):
    model = epicyclic.Model.preset("demo-30-30-90").set("planet_set[0].count", 4)
    got = epicyclic.monte_carlo(model, TOLERANCES, samples=200, seed=1, as_frame=False)
    assert "lsc_max_stage1_star4" in got.records and got.summary["stars"] == 4


def test_planetary_bad_tolerance_names_the_field(run_cli):
    star_tol = ROOT / "examples" / "tolerances-class5.toml"
    done = run_cli("mc", "--preset", "demo-30-30-90", "--tolerances", str(star_tol), "--samples", "10")
    assert done.returncode == 2
    with pytest.raises(ModelError) as info:
        epicyclic.monte_carlo("demo-30-30-90", star_tol, samples=10)
    assert info.value.field == "tolerances.gears.small_star"
    assert done.stderr == f"error: {info.value}\n"
