"""The example notebook runs headless (nbclient) and writes its figures."""

from pathlib import Path

import pytest

NOTEBOOK = Path(__file__).resolve().parents[3] / "examples" / "paper.ipynb"


def test_paper_notebook_executes_and_writes_its_figures(tmp_path, monkeypatch):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    monkeypatch.setenv("EPICYCLIC_FIGURES", str(tmp_path))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbclient.NotebookClient(nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    for name in ("lsc_history.png", "pressure_angle_sweep.png", "anchor_comparison.png"):
        png = tmp_path / name
        assert png.stat().st_size > 10_000, name  # a drawn figure, not an empty canvas
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    outputs = "".join(str(o.get("text", "")) for c in nb.cells if c.cell_type == "code" for o in c.outputs)
    assert "LSC = 1.264924" in outputs  # the paper preset's stage-1 LSC, printed by the notebook
