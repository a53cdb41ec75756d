"""`monte_carlo`: the library's tolerance Monte Carlo, equal to `epicyclic mc` bit for bit.

Both front ends make the same library calls on the same inputs (model, tolerance spec, seed,
sample indices), so the properties checked are exact equalities: the summary against the CLI's
JSON, every record against the CLI's record file (the CSV holds Rust's shortest round-trip text
of each float, which reads back to the same bits), and records/summary independent of the thread
count and of how the sample range is cut (MONTECARLO.md §5.2: a sample is a pure function of the
study, the seed and its index)."""

import csv
import json
import math

import numpy as np
import pytest

import epicyclic
from epicyclic import ModelError
from epicyclic._monte_carlo import records_array

from conftest import ROOT

TOLERANCES = ROOT / "examples" / "tolerances-fixed-6um.toml"
# 5000 samples: two of the library's chunks of 4096 (the second one short), about 0.1 s
N = 5000


@pytest.fixture(scope="module")
def study():
    return epicyclic.monte_carlo("paper", TOLERANCES, samples=N, seed=2026, threads=2, as_frame=False)


def test_summary_equals_cli_json(study, cli_json):
    cli = cli_json("mc", "--tolerances", str(TOLERANCES), "--samples", str(N), "--seed", "2026")
    assert set(study.summary) == set(cli) - {"model", "tolerances", "sobol_stage1"}
    for key, value in study.summary.items():
        assert value == cli[key], key  # parsed JSON numbers: equal floats are equal bits
    stage = study.stages[0]
    # MONTECARLO.md MC4 (all amplitudes fixed at 6 µm, random phases): mean 1.2745, P95 1.3872 at
    # 10⁵ samples; at 5000 samples the standard error of the mean is ~0.001, of P95 ~0.003
    assert abs(stage["mean"] - 1.2745) < 0.005 and abs(stage["p95"] - 1.3872) < 0.015
    assert study.samples == N and study.seed == 2026 and study.chunk_size == 4096


def _cli_records(run_cli, tmp_path):
    done = run_cli(
        "mc", "--tolerances", str(TOLERANCES), "--samples", str(N), "--seed", "2026",
        "--out", str(tmp_path), "--records", "csv", "--format", "json",
    )
    assert done.returncode == 0, done.stderr
    rows = []
    for path in sorted((tmp_path / "chunks").glob("chunk-*.csv")):
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader)
            rows += list(reader)
    return header, rows


def test_records_equal_cli_record_files(study, run_cli, tmp_path):
    header, rows = _cli_records(run_cli, tmp_path)
    records = study.records
    assert list(records) == header and len(rows) == N
    for c, name in enumerate(header):
        column = records[name]
        cli = np.array([float(r[c]) for r in rows])
        if column.dtype == np.float64:
            assert column.tobytes() == cli.tobytes(), name
        else:  # sample index, star numbers and 0/1 flags
            assert (column.astype(np.int64) == cli.astype(np.int64)).all(), name
    assert records["sample"].tolist() == list(range(N))


def test_threads_and_sample_ranges_give_the_same_bits(study):
    one = epicyclic.monte_carlo("paper", TOLERANCES, samples=N, seed=2026, threads=1, as_frame=False)
    assert one.summary == study.summary
    names = list(study.records)
    whole = records_array(study.records, names)
    assert records_array(one.records, names).tobytes() == whole.tobytes()
    # a range that cuts through a library chunk (4096) evaluates the same samples
    part = epicyclic.monte_carlo("paper", TOLERANCES, samples=N, seed=2026, indices=(4000, 4500), as_frame=False)
    assert part.summary is None
    assert records_array(part.records, names).tobytes() == whole[4000:4500].tobytes()
    # the summary of records gathered elsewhere is the one-call summary
    model = epicyclic.Model.preset("paper")
    text = TOLERANCES.read_text()
    summary = json.loads(epicyclic._native.mc_summary(model.to_toml(), text, whole, samples=N, seed=2026))
    assert summary == study.summary
    # another seed draws other gearboxes
    other = epicyclic.monte_carlo("paper", TOLERANCES, samples=200, seed=7, as_frame=False)
    assert other.records["lsc_stage1"].tobytes() != study.records["lsc_stage1"][:200].tobytes()


def test_tolerances_as_text_dict_and_path_agree(study):
    text = TOLERANCES.read_text()
    fixed = {"eccentricity_um": 6.0, "runout_um": 6.0, "installation_um": 6.0, "base_pitch_um": 6.0, "profile_um": 6.0}
    as_dict = {
        "monte_carlo": {"samples": N, "seed": 2026},
        "tolerances": {
            "distributions": {"vector": "fixed", "scalar": "fixed"},
            "explicit": {kind: dict(fixed) for kind in ("ring", "sun", "small_star", "large_star")},
        },
    }
    for tol in (text, as_dict, str(TOLERANCES)):
        got = epicyclic.monte_carlo("paper", tol, samples=N, seed=2026, records=False)
        assert got.summary == study.summary and got.records is None


def _cli_error(run_cli, tmp_path, text):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    done = run_cli("mc", "--tolerances", str(path), "--samples", "10")
    assert done.returncode == 2
    assert done.stderr.startswith("error: ")
    return path, done.stderr[len("error: "):].rstrip("\n")


def test_bad_tolerance_raises_model_error_with_cli_message(run_cli, tmp_path):
    bad = TOLERANCES.read_text().replace("eccentricity_um = 6.0", "eccentricity_um = -6.0", 1)
    path, message = _cli_error(run_cli, tmp_path, bad)
    with pytest.raises(ModelError) as info:
        epicyclic.monte_carlo("paper", path, samples=10)
    assert str(info.value) == message and "-6 um" in message
    assert info.value.field == "tolerances.explicit.ring.eccentricity_um"
    # an unknown key: the file's parse error, the field the path of the table that refused it
    path, message = _cli_error(run_cli, tmp_path, "[tolerances.explicit.ring]\neccentricity_umm = 3\n")
    with pytest.raises(ModelError) as info:
        epicyclic.monte_carlo("paper", path, samples=10)
    assert str(info.value) == message and "eccentricity_umm" in message
    assert info.value.field.startswith("tolerances.explicit.ring")
    # a dict names the field in its message
    with pytest.raises(ModelError) as info:
        epicyclic.monte_carlo("paper", {"monte_carlo": {"quantiles": [1.5]}}, samples=10)
    assert str(info.value) == "monte_carlo.quantiles[0]: 1.5 is not a probability in (0, 1)"
    assert info.value.field == "monte_carlo.quantiles[0]"
    with pytest.raises(ModelError) as info:
        epicyclic.monte_carlo("paper", TOLERANCES, samples=10, indices=(5, 20))
    assert info.value.field == "indices"
    with pytest.raises(ModelError) as info:
        epicyclic.monte_carlo("paper", TOLERANCES, samples=10, threads=0)
    assert info.value.field == "threads"


def test_progress_and_frame(study):
    pd = pytest.importorskip("pandas")
    seen = []
    got = epicyclic.monte_carlo("paper", TOLERANCES, samples=N, seed=2026, progress=lambda d, t: seen.append((d, t)))
    assert seen[-1] == (N, N)
    assert isinstance(got.records, pd.DataFrame) and got.records.shape == (N, len(study.records))
    assert got.records["contact_loss"].dtype == bool and not math.isnan(got.records["lsc_stage1"].mean())
    assert list(got.stage_table()["p95"]) == [s["p95"] for s in study.stages]


def test_nonlinear_model_is_refused_naming_the_field(run_cli):
    done = run_cli("mc", "--tolerances", str(TOLERANCES), "--samples", "10", "--set", 'stage1.law={kind="ContactLoss"}')
    assert done.returncode == 2
    model = epicyclic.Model.preset("paper").set("stage1.law", {"kind": "ContactLoss"})
    with pytest.raises(ModelError) as info:
        epicyclic.monte_carlo(model, TOLERANCES, samples=10)
    assert info.value.field == "stage1.law"
    assert done.stderr == f"error: {info.value}\n"
