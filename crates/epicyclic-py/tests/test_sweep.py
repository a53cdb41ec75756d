"""`sweep`: the library's parallel sweep, row for row equal to `epicyclic sweep`'s sweep.csv."""

import csv
import math

import numpy as np
import pytest

import epicyclic
from epicyclic import Model, ModelError

GRID = {"stage1.drive_pressure_angle_deg": "20:34:8", "anchor": "SunAnchored,PaperCompat"}


def _same(cell: str, value) -> bool:
    """A sweep.csv cell against a Python value: floats bit for bit (the CSV holds the shortest
    round-trip text), missing values as empty cells."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return cell == "" or cell == "NaN"
    if isinstance(value, (float, np.floating)):
        return float(cell) == float(value)
    return cell == str(value)


def assert_sweep_is_the_cli_sweep(run_cli, out_dir, preset: str, grid, points: int) -> None:
    """`epicyclic.sweep(preset, grid)` against `epicyclic sweep --preset PRESET`'s sweep.csv:
    the same columns, `points` rows, every cell equal (see `_same`)."""
    args = ["sweep", "--preset", preset, "--threads", "2", "--progress", "never", "--out", str(out_dir)]
    for path, values in grid.items():
        args += ["--param", f"{path}={values}"]
    done = run_cli(*args)
    assert done.returncode == 0, done.stderr
    with open(out_dir / "sweep.csv", newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    table = epicyclic.sweep(preset, grid, threads=2, as_frame=False)
    assert list(table) == header
    assert len(body) == points and all(len(table[c]) == points for c in header)
    for r, row in enumerate(body):
        for c, name in enumerate(header):
            assert _same(row[c], table[name][r]), (r, name, row[c], table[name][r])


def test_sweep_equals_cli_sweep_row_for_row(run_cli, tmp_path):
    assert_sweep_is_the_cli_sweep(run_cli, tmp_path, "paper", GRID, 16)


def _column_bytes(table, name, rows=slice(None)):
    column = np.asarray(table[name])[rows]
    return column.tobytes() if column.dtype != object else list(column)


def test_rows_do_not_depend_on_threads_or_chunks():
    # every point is solved alone with sequential linear algebra: any pool size, any index range
    # gives bitwise the same rows (what distributed.sweep relies on)
    full = epicyclic.sweep("paper", GRID, threads=2, as_frame=False)
    one = epicyclic.sweep("paper", GRID, threads=1, as_frame=False)
    part = epicyclic.sweep("paper", GRID, threads=1, indices=(5, 11), as_frame=False)
    for name in full:
        assert _column_bytes(full, name) == _column_bytes(one, name), name
        assert _column_bytes(part, name) == _column_bytes(full, name, slice(5, 11)), name


def test_sequences_and_dataframe():
    pd = pytest.importorskip("pandas")
    frame = epicyclic.sweep(Model.preset("paper"), {"stage1.drive_pressure_angle_deg": np.linspace(20, 34, 8)})
    assert isinstance(frame, pd.DataFrame) and len(frame) == 8
    assert (frame["status"] == "ok").all()
    # the paper's Fig. 13 trend (MODEL.md §11 O21): stage-1 LSC falls from 1.3077 at 20° to 1.2586 at 34°
    assert abs(frame["stage1_lsc"].iloc[0] - 1.3077) < 5e-5 and abs(frame["stage1_lsc"].iloc[-1] - 1.2586) < 5e-5
    assert frame["stage1.drive_pressure_angle_deg"].tolist() == list(np.linspace(20, 34, 8))


def test_progress_callback_and_failed_points():
    seen = []
    table = epicyclic.sweep(
        "paper", {"stage1.drive_pressure_angle_deg": [20, 95]}, progress=lambda d, t: seen.append((d, t)), as_frame=False
    )
    assert seen[-1] == (2, 2)
    assert list(table["status"]) == ["ok", "failed"]
    assert "stage1.drive_pressure_angle_deg" in table["error"][1] and math.isnan(table["stage1_lsc"][1])


def test_bad_grid_raises_model_error_naming_the_axis():
    with pytest.raises(ModelError) as info:
        epicyclic.sweep("paper", {"stage1.no_such_field": [1, 2]})
    assert info.value.field == "stage1.no_such_field"
    with pytest.raises(ModelError) as info:
        epicyclic.sweep("paper", {"stage1.drive_pressure_angle_deg": "20:34"})
    assert info.value.field == "stage1.drive_pressure_angle_deg"


def test_warnings_column_holds_each_points_warnings_where_they_start():
    """The ring's eccentricity 0–100 µm in 10 µm steps: the linear law carries tension from 60 µm
    on (the minimum star LSC falls through zero between 50 and 60 µm). The `warnings` column (the
    last) is None up to 50 µm and from 60 µm holds the tension warning of both stages; a point's
    list is `split(" | ")`, the same messages `epicyclic.run` gives for that point."""
    table = epicyclic.sweep("paper", {"errors.ring.eccentricity_um": "0:100:11"})
    assert list(table.columns)[-1] == "warnings"
    # the paper preset's mesh stiffness (about 1 m of face width) is warned about at every point
    assert all("ISO 6336 estimate" in w for w in table["warnings"])
    warned = [i for i, w in enumerate(table["warnings"]) if "carries tension" in w]
    assert warned == list(range(6, 11))
    for i in (5, 6, 10):
        model = Model.preset("paper").set("errors.ring.eccentricity_um", float(table["errors.ring.eccentricity_um"][i]))
        run = epicyclic.run(model)
        expected = list(run.summary["warnings"])
        got = table["warnings"][i].split(" | ")
        assert got == expected, i
    assert all("carries tension" in w for w in table["warnings"][6:])
