"""`run`, `simulate`, `modes`: equal to the CLI bit for bit, shapes and units as documented."""

import json
import math
import pickle

import numpy as np
import pytest

import epicyclic
from epicyclic import Model, ModelError, SolveError


def test_default_stage_lsc_is_the_cli_json_bit_for_bit(run_cli):
    # the same library call behind both front ends: the JSON summary text must be identical
    # (serde_json prints the shortest round-trip floats, so equal text means equal bits)
    done = run_cli("run", "--format", "json")
    assert done.returncode == 0, done.stderr
    cli = json.loads(done.stdout)
    result = epicyclic.run()
    assert result.lsc[0] == cli["sharing"]["stages"][0]["lsc"]
    assert f"{result.lsc[0]:.6f}" == "1.264924"  # the paper model's stage-1 LSC (README, MODEL.md)
    assert result.summary == cli
    m = Model.preset("paper")
    assert epicyclic._native.run(m.to_toml(), "paper")["summary_json"] + "\n" == done.stdout


def test_set_matches_cli_set_bit_for_bit(cli_json):
    model = Model.preset("paper").set("stage1.drive_pressure_angle_deg", 26).set("anchor", "PaperCompat")
    cli = cli_json("run", "--set", "stage1.drive_pressure_angle_deg=26", "--set", "anchor=PaperCompat")
    assert epicyclic.run(model).summary == cli


def test_every_preset_runs():
    names = epicyclic.presets()
    assert {"paper", "symmetric20", "paper-compat", "adams-verification", "adams-paper"} <= set(names)
    for name in names:
        model = Model.preset(name)
        if model.form == "topology":
            continue  # planetary presets: tests/test_planetary.py (lin-parker-1999 has modes only)
        if model.to_dict()["stage1"]["law"]["kind"] == "Linear":
            result = epicyclic.run(model)
        else:
            # nonlinear contact laws need time integration; 20 ms of the 0.5 s ADAMS run
            result = epicyclic.simulate(model, t_end_s=0.02, window_s=(0.01, 0.02))
        assert np.isfinite(result.mesh_forces_n).all(), name
        assert result.summary["model"] == name


def test_run_arrays_have_the_documented_shapes_and_units():
    r = epicyclic.run()
    stages, stars = 2, 3
    samples = r.summary["samples"]
    assert r.times_s.shape == (samples,)
    assert r.mesh_forces_n.shape == (samples, stages * stars)
    assert r.mesh_names == [f"stage{k}_star{i}" for k in (1, 2) for i in (1, 2, 3)]
    for name in ("star_max", "star_min", "mean_force_n", "max_force_n", "star_max_time_s"):
        assert getattr(r.sharing, name).shape == (stages, stars), name
    assert r.lsc.shape == r.sharing.peak_lsc.shape == r.sharing.nominal_force_n.shape == (stages,)
    # one common period sampled uniformly without its end point [s]
    assert r.times_s[0] == 0.0
    np.testing.assert_allclose(np.diff(r.times_s), r.period_s / samples, rtol=1e-9)
    # the window mean of each mesh force [N] is the sample mean over whole periods (summation order
    # only: 1e-12 relative)
    np.testing.assert_allclose(r.mesh_forces_n.mean(axis=0).reshape(stages, stars), r.sharing.mean_force_n, rtol=1e-12)
    # the stage LSC is the largest instantaneous LSC, refined between samples: never below the
    # sampled maximum, and above it by less than the sampling error (1e-3 at 200 samples per period)
    sampled = r.lsc_history().max(axis=0).reshape(stages, stars)
    assert (r.star_max >= sampled - 1e-12).all() and (r.star_max - sampled < 1e-3).all()
    assert r.lsc[0] == r.star_max[0].max()
    # forces in newtons: kN-level tooth forces of a ~3 MW train (table in README: ~100–500 kN)
    assert 1e4 < r.sharing.nominal_force_n.min() < 1e7
    assert 0 < r.wall_time_s < 60  # the Rust run alone [s]


def test_modes_first_frequency_is_the_cli_s(cli_json):
    m = epicyclic.modes()
    n = len(m.dof_names)
    assert m.frequencies_hz.shape == m.damping_ratios.shape == (n,)
    assert m.shapes.shape == (n, n) and len(m.classes) == n
    assert round(float(m.frequencies_hz[0]), 2) == 1594.47  # MODEL.md / README: lowest mode of paper
    assert (np.diff(m.frequencies_hz) >= 0).all()
    cli = cli_json("modes")
    assert [row["frequency_hz"] for row in cli["modes"]] == list(m.frequencies_hz)
    assert [row["class"] for row in cli["modes"]] == m.classes


def test_simulate_matches_cli_and_reports_statistics(cli_json):
    args = dict(method="dopri5", t_end_s=0.25)
    r = epicyclic.simulate("paper", **args)
    cli = cli_json("simulate", "--method", "dopri5", "--t-end", "0.25")
    r.summary["solver"]["stats"].pop("wall_time_s")
    cli["solver"]["stats"].pop("wall_time_s")
    assert r.summary == cli
    assert r.stats["accepted_steps"] > 0 and r.stop == "Completed"
    assert r.times_s.shape[0] == r.mesh_forces_n.shape[0] and r.mesh_forces_n.shape[1] == 6


def test_bad_field_raises_model_error_naming_it(run_cli):
    model = Model.preset("paper").set("stage1.drive_pressure_angle_deg", 95)
    with pytest.raises(ModelError) as info:
        epicyclic.run(model)
    assert isinstance(info.value, ValueError)
    assert info.value.field == "stage1.drive_pressure_angle_deg"
    # the CLI's message (exit code 2), word for word
    done = run_cli("run", "--set", "stage1.drive_pressure_angle_deg=95")
    assert done.returncode == 2
    assert done.stderr.strip() == f"error: {info.value}"
    assert "= 95 deg:" in str(info.value)  # the value as written, with its unit


@pytest.mark.parametrize(
    "make, field",
    [
        (lambda: Model.preset("paper").set("stage1.no_such_field", 1), "stage1.no_such_field"),
        (lambda: Model.from_dict({"stage1": {"no_such_field": 1}}), "stage1.no_such_field"),
        (lambda: Model.from_toml("[stage1]\nno_such_field = 1\n"), "stage1.no_such_field"),
    ],
)
def test_unknown_key_is_refused(make, field):
    with pytest.raises(ModelError) as info:
        make()
    assert "no_such_field" in str(info.value)
    assert info.value.field == field


def test_set_reaches_nested_and_indexed_fields():
    m = Model.preset("paper")
    m.set("errors.small_star.eccentricity_um", [6, 0, 0]).set("errors.small_star.eccentricity_um[1]", 3.5)
    m.set("star_angles_deg", [0, 120, 240]).set("star_angles_deg[1]", 125)
    m.set("stage2.law", {"kind": "Backlash", "backlash_um": 50})
    d = m.to_dict()
    assert d["errors"]["small_star"]["eccentricity_um"] == [6.0, 3.5, 0.0]
    assert d["star_angles_deg"] == [0.0, 125.0, 240.0]
    assert d["stage2"]["law"] == {"kind": "Backlash", "backlash_um": 50.0}
    with pytest.raises(ModelError) as info:
        m.set("star_angles_deg[7]", 1)
    assert info.value.field == "star_angles_deg[7]" and "out of range" in str(info.value)
    # the whole model survives a round trip through TOML, dict and pickle
    assert Model.from_toml(m.to_toml()) == m == Model.from_dict(d) == pickle.loads(pickle.dumps(m))


def test_model_from_toml_file(tmp_path):
    path = tmp_path / "m.toml"
    path.write_text('anchor = "PaperCompat"\n')
    m = Model.from_toml(path)
    assert m.label == str(path) and m == Model.preset("paper-compat")
    assert Model.from_toml(str(path)) == m
    with pytest.raises(FileNotFoundError):
        Model.from_toml(str(tmp_path / "missing.toml"))


def test_numerical_failure_raises_solve_error():
    # explicit Dormand–Prince with a fixed 1 ms step is far beyond the stability limit of the
    # ~kHz mesh modes: the state blows up and the library reports it
    with pytest.raises(SolveError) as info:
        epicyclic.simulate("paper", method="dopri5", fixed_step_s=1e-3, t_end_s=0.3)
    assert isinstance(info.value, RuntimeError) and "unstable" in str(info.value)


def test_errors_pickle_with_their_field():
    e = pickle.loads(pickle.dumps(ModelError("x = 1: expected 2", "x")))
    assert isinstance(e, ModelError) and e.field == "x" and str(e) == "x = 1: expected 2"


def test_bad_arguments_are_model_errors():
    with pytest.raises(ModelError) as info:
        epicyclic.simulate("paper", t_end_s=-1.0)
    assert info.value.field == "t_end_s"
    with pytest.raises(ModelError):
        epicyclic.simulate("paper", method="euler")
    with pytest.raises(ModelError):
        Model.preset("no-such-preset")
    assert math.isfinite(epicyclic.run("symmetric20").lsc[1])
