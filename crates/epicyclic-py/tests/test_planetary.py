"""Planetary (topology-form) models: presets, TOML, `set`, `run`, `simulate`, `modes` and
`sweep` equal to the CLI.

Python and the CLI call the same library code (`model::Document`, `PlanetaryRun`,
`PlanetarySimulationRun`, `PlanetarySummary`, `modal::train_modes`, `study::Sweep`), so the comparisons are exact: equal JSON values (serde
prints the shortest round-trip float, so an equal parsed value means equal bits), not a tolerance."""

import json
from pathlib import Path

import numpy as np
import pytest

import epicyclic
from epicyclic import Model, ModelError

ROOT = Path(__file__).resolve().parents[3]
PLANETARY = ("lin-parker-1999", "demo-30-30-90")


def test_planetary_presets_are_listed_beside_the_star_presets(run_cli):
    # property: `epicyclic.presets()` is the CLI's `epicyclic presets` list, both forms
    names = epicyclic.presets()
    done = run_cli("presets")
    assert done.returncode == 0, done.stderr
    listed = [line.split()[0] for line in done.stdout.splitlines() if line.strip()]
    assert list(names) == listed
    for name in PLANETARY:
        assert Model.preset(name).form == "topology"
    assert Model.preset("paper").form == "star"


def test_planetary_run_summary_equals_the_cli_json(cli_json):
    # property: the whole `run --format json` summary of the planetary preset, bit for bit, and
    # the per-group `.lsc` are the summary's `sharing.stages[].lsc`
    for name in ("demo-30-30-90",):
        cli = cli_json("run", "--preset", name)
        result = epicyclic.run(Model.preset(name))
        assert result.summary == cli, name
        lsc = [g["lsc"] for g in cli["sharing"]["stages"]]
        assert result.lsc.tolist() == lsc, name
        assert result.stage_names == [g["name"] for g in cli["sharing"]["stages"]]
        groups, planets = len(lsc), len(cli["sharing"]["stages"][0]["star_max"])
        assert result.sharing.star_max.shape == (groups, planets)
        assert result.mesh_forces_n.shape == (len(result.times_s), len(result.mesh_names))


def test_planetary_summary_text_is_the_cli_stdout(run_cli):
    # property: the native call's summary text is byte-identical to the CLI's stdout
    done = run_cli("run", "--preset", "demo-30-30-90", "--format", "json")
    assert done.returncode == 0, done.stderr
    model = Model.preset("demo-30-30-90")
    assert epicyclic._native.run(model.to_toml(), "demo-30-30-90")["summary_json"] + "\n" == done.stdout


def test_planetary_modes_equal_the_cli_json(cli_json):
    # property: frequencies, classes, multiplicities and whirl of every mode, the rigid-body count
    # and the mesh-harmonic selection equal `epicyclic modes --format json` exactly
    for name in PLANETARY:
        cli = cli_json("modes", "--preset", name)
        m = epicyclic.modes(Model.preset(name))
        assert isinstance(m, epicyclic.TrainModesResult)
        assert m.frequencies_hz.tolist() == [r["frequency_hz"] for r in cli["modes"]], name
        assert m.classes == [r["class"] for r in cli["modes"]], name
        assert m.multiplicities == [r["multiplicity"] for r in cli["modes"]], name
        assert m.whirls == [r.get("whirl") for r in cli["modes"]], name
        assert m.rigid_body_modes == cli["rigid_body_modes"]
        assert m.carrier_speed_rpm == cli["carrier_speed_rpm"]
        assert len(m.dof_names) == cli["dofs"] == len(m.frequencies_hz)
        assert m.mesh_harmonics == cli.get("mesh_harmonics", [])


def test_lin_parker_modes_have_the_published_structure():
    # property (Lin & Parker 1999): a planar N = 3 train has rotational modes of multiplicity 1,
    # translational modes in pairs, and here one rigid-body mode at 0 Hz first
    m = epicyclic.modes("lin-parker-1999")
    assert m.rigid_body_modes == 1 and m.classes[0] == "rigid-body" and m.frequencies_hz[0] == 0.0
    for cls, mult in zip(m.classes, m.multiplicities):
        if cls == "rotational":
            assert mult == 1
        if cls == "translational":
            assert mult == 2
    assert np.all(np.diff(m.frequencies_hz) >= 0)


def test_set_reaches_indexed_planetary_fields_as_the_cli_set(cli_json):
    # property: `set("planet_set[0].count", 4)` is `--set planet_set[0].count=4`: same summary
    model = Model.preset("demo-30-30-90").set("planet_set[0].count", 4)
    cli = cli_json("run", "--preset", "demo-30-30-90", "--set", "planet_set[0].count=4")
    result = epicyclic.run(model)
    assert result.summary == cli
    assert result.sharing.star_max.shape[1] == 4
    modes = epicyclic.modes(Model.preset("lin-parker-1999").set("planet_set[0].count", 4))
    assert modes.frequencies_hz.tolist() == [
        r["frequency_hz"] for r in cli_json("modes", "--preset", "lin-parker-1999", "--set", "planet_set[0].count=4")["modes"]
    ]


def test_planetary_toml_round_trips_and_reads_the_example_file(cli_json):
    # property: to_toml → from_toml is the identity; the example [[member]] file reads to the
    # model the CLI runs from it (the same summary, label = the path as given)
    for name in PLANETARY:
        model = Model.preset(name)
        again = Model.from_toml(model.to_toml())
        assert again == model and again.form == "topology"
        assert Model.from_dict(model.to_dict()) == model
    path = ROOT / "examples" / "demo-30-30-90.toml"
    from_file = Model.from_toml(path)
    assert from_file.form == "topology"
    cli = cli_json("run", str(path))
    assert epicyclic.run(from_file).summary == cli


def test_planetary_bad_field_raises_model_error_naming_it(run_cli):
    # property: the error carries the CLI's message (its stderr) and the field path
    with pytest.raises(ModelError) as e:
        Model.preset("demo-30-30-90").set("planet_set[0].no_such_field", 1)
    assert e.value.field == "planet_set[0].no_such_field"
    done = run_cli("run", "--preset", "demo-30-30-90", "--set", "planet_set[0].no_such_field=1")
    assert done.returncode == 2
    assert str(e.value) in done.stderr
    bad = Model.preset("demo-30-30-90").set("planet_set[0].count", 0)
    with pytest.raises(ModelError) as e:
        epicyclic.run(bad)
    done = run_cli("run", "--preset", "demo-30-30-90", "--set", "planet_set[0].count=0")
    assert done.returncode == 2
    assert str(e.value) in done.stderr
    assert e.value.field is not None and "planet_set[0]" in e.value.field


def test_an_unanchored_train_refuses_to_run_with_the_cli_message(run_cli):
    # property: lin-parker-1999 has a free rotation; `run` raises ModelError with the CLI's
    # message (exit code 2), as the CLI refers to `modes` for it
    with pytest.raises(ModelError) as e:
        epicyclic.run("lin-parker-1999")
    done = run_cli("run", "--preset", "lin-parker-1999", "--format", "json")
    assert done.returncode == 2
    assert done.stderr == f"error: {e.value}\n"
    assert "free rotation" in str(e.value)


def test_planetary_simulate_equals_the_cli_json(cli_json):
    # property: the same PlanetarySimulationRun behind both front ends: the whole summary (load
    # sharing per group, solver statistics) equals `simulate --format json` apart from the
    # wall-clock time, for HHT-α and Dormand–Prince
    for args, flags in (
        (dict(), ()),
        (dict(method="dopri5", t_end_s=0.3), ("--method", "dopri5", "--t-end", "0.3")),
    ):
        r = epicyclic.simulate("demo-30-30-90", **args)
        cli = cli_json("simulate", "--preset", "demo-30-30-90", *flags)
        r.summary["solver"]["stats"].pop("wall_time_s")
        cli["solver"]["stats"].pop("wall_time_s")
        assert r.summary == cli, flags
        assert r.stop == "Completed" and r.stats["accepted_steps"] > 0
        # the explicit dopri5 run's short window has a transient with a negative total mesh
        # force: load sharing undefined, and said so in the same words by both front ends
        assert r.sharing_error == cli.get("sharing_error")
        if cli["sharing"] is not None:
            assert r.lsc.tolist() == [g["lsc"] for g in cli["sharing"]["stages"]]
        assert r.mesh_forces_n.shape == (len(r.times_s), len(r.mesh_names))


def test_planetary_sweep_equals_cli_sweep_row_for_row(run_cli, tmp_path):
    # property: the library's Sweep over a topology model, in one call: every cell of the CLI's
    # sweep.csv (floats bit for bit; groups with fewer planets have empty cells) for a grid that
    # changes the planet count and the speed
    from test_sweep import assert_sweep_is_the_cli_sweep

    grid = {"planet_set[0].count": "3,4,5", "operating.input_speed_rpm": "500:1500:2"}
    assert_sweep_is_the_cli_sweep(run_cli, tmp_path, "demo-30-30-90", grid, 6)


def test_star_only_calls_refuse_a_planetary_model_clearly():
    # property: the Monte Carlo, not yet exposed for planetary models, raises ModelError saying
    # so, not a parse error of the star form
    with pytest.raises(ModelError, match="planetary"):
        epicyclic.monte_carlo(Model.preset("demo-30-30-90"), str(ROOT / "examples" / "tolerances-class5.toml"), samples=4)


def test_planetary_mode_shapes_are_m_orthonormal_and_give_the_frequencies(run_cli, tmp_path):
    # property: at Ω_c = 0 (lin-parker-1999, one rigid-body mode) the shapes are real, ΦᵀMΦ = I
    # (1e-12: round-off of 18 terms of order 1) and the Rayleigh quotient φᵀKφ/φᵀMφ of each is its
    # ω² (1e-10 of ω², the spectrum spans six decades); M and K are the CLI's `export-system`
    # arrays, rows named as `dof_names`; damping ratios are 0 (no damping) and NaN for the
    # rigid-body mode
    out = tmp_path / "system.json"
    done = run_cli("export-system", "--preset", "lin-parker-1999", "--out", str(out))
    assert done.returncode == 0, done.stderr
    system = json.loads(out.read_text())
    m = epicyclic.modes(Model.preset("lin-parker-1999"))
    assert m.dof_names == system["dof_names"]
    phi = m.shapes
    n = len(m.dof_names)
    assert phi.shape == (n, n) and np.iscomplexobj(phi)
    assert np.all(phi.imag == 0.0)
    mass = np.diag(system["mass"])
    stiffness = np.array(system["stiffness"])
    assert np.max(np.abs(phi.real.T @ mass @ phi.real - np.eye(n))) < 1e-12
    w2 = (2 * np.pi * m.frequencies_hz) ** 2
    rayleigh = np.einsum("ij,ik,kj->j", phi.real, stiffness, phi.real)
    flexible = np.array([c != "rigid-body" for c in m.classes])
    assert np.all(np.abs(rayleigh[flexible] - w2[flexible]) < 1e-10 * w2[flexible])
    assert np.all(np.isnan(m.damping_ratios[~flexible])) and np.all(m.damping_ratios[flexible] == 0.0)
    assert set(m.shape(0)) == set(m.dof_names)


def test_planetary_damping_ratios_follow_proportional_damping():
    # property: with C = βK (every element c = β k) the modes are classically damped, ζ = βω/2
    # (1e-9: round-off of φᵀCφ)
    beta = 1e-6
    model = Model.preset("lin-parker-1999")
    for path, k in [
        ("planet_set[0].steps[0].meshes[0]", 5e8),
        ("planet_set[0].steps[0].meshes[1]", 5e8),
    ]:
        model = model.set(f"{path}.damping_ns_per_m", beta * k)
    model = model.set("planet_set[0].bearing.radial_ns_per_m", beta * 1e8)
    model = model.set("planet_set[0].bearing.tangential_ns_per_m", beta * 1e8)
    for i in range(3):
        model = model.set(f"member[{i}].support.radial_ns_per_m", beta * 1e8)
    model = model.set("member[1].role.held.torsional_damping_u_ns_per_m", beta * 1e9)
    m = epicyclic.modes(model)
    flexible = np.array([c != "rigid-body" for c in m.classes])
    expected = beta * 2 * np.pi * m.frequencies_hz[flexible] / 2
    assert np.all(np.abs(m.damping_ratios[flexible] - expected) < 1e-9 * expected)


def test_campbell_equals_the_cli_csv(run_cli, tmp_path):
    # property: epicyclic.campbell is the library's modal::campbell that `modes --campbell` writes,
    # so every number of campbell.csv and campbell_lines.csv is equal (the CSV prints the shortest
    # round-trip float); coincident excitation lines are merged, one line naming both meshes
    done = run_cli("modes", "--preset", "demo-30-30-90", "--campbell", "0:3000:31", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    rows = [line.split(",") for line in (tmp_path / "campbell.csv").read_text().splitlines()]
    table = np.array([[float(x) for x in r] for r in rows[1:]])
    c = epicyclic.campbell(Model.preset("demo-30-30-90"), rpm_range=(0, 3000, 31))
    assert c.reference == "input speed"
    assert c.speeds_rpm.tolist() == table[:, 0].tolist()
    assert c.carrier_speeds_rpm.tolist() == table[:, 1].tolist()
    assert c.frequencies_hz.tolist() == table[:, 2:].tolist()
    lines = [line.rsplit(",", 1) for line in (tmp_path / "campbell_lines.csv").read_text().splitlines()[1:]]
    assert [l["name"] for l in c.lines] == [name for name, _ in lines]
    assert [l["order_hz_per_rpm"] for l in c.lines] == [float(o) for _, o in lines]
    assert c.lines[2]["name"] == "mesh sun, ring 1× (rotational)" and c.lines[2]["harmonic"] == 1
    frame = c.frame()
    assert list(frame.columns) == rows[0] and frame.shape == table.shape
    with pytest.raises(ModelError):
        epicyclic.campbell(Model.preset("demo-30-30-90"), rpm_range=(3000, 0, 31))
    with pytest.raises(ModelError):
        epicyclic.campbell(Model.preset("paper"))


def test_planetary_time_varying_run_equals_the_cli_json(cli_json):
    # property: a planetary model with time-varying mesh stiffness runs (shooting over the
    # carrier-frame mesh period, the library's PlanetaryPeriodic) and its summary is the CLI's,
    # bit for bit; a 10 µm pin error makes the shares unequal
    mesh = "planet_set[0].steps[0].meshes"
    fields = [
        (f"{mesh}[0].stiffness_model", "Rectangular", "Rectangular"),
        (f"{mesh}[1].stiffness_model", "Rectangular", "Rectangular"),
        (f"{mesh}[0].damping_ns_per_m", 1e4, "1e4"),
        (f"{mesh}[1].damping_ns_per_m", 1e4, "1e4"),
        ("planet_set[0].pin_errors_um", [{"planet": 1, "tangential": 10.0}], "[{planet=1,tangential=10.0}]"),
    ]
    args = [a for path, _, text in fields for a in ("--set", f"{path}={text}")]
    cli = cli_json("run", "--preset", "demo-30-30-90", *args)
    model = Model.preset("demo-30-30-90")
    for path, value, _ in fields:
        model = model.set(path, value)
    result = epicyclic.run(model)
    assert "time-varying stiffness" in cli["method"]
    assert result.summary == cli
    assert all(g["lsc"] > 1.01 for g in cli["sharing"]["stages"])
