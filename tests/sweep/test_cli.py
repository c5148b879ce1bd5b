"""``neurogel sweep`` and ``neurogel phase-diagram``: summary, resume, refusals, plotting."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from neurogel.cli.main import app
from neurogel.parameters import Dimensionless, ParameterError
from neurogel.sweep import Grid, parse_axis, run_sweep

runner = CliRunner()
GRID = ["--grid", "Q=-0.02:0.06:17", "--grid", "eps=1e-3:10:6:log", "--a", "0.1", "--w", "0.1",
        "--Qc", "0.3", "--Qmu", "0"]


def sweep_json(*args: str) -> dict:
    result = runner.invoke(app, ["sweep", *args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_sweep_then_resume_then_refuse(tmp_path):
    store = str(tmp_path / "m.zarr")
    out = sweep_json(*GRID, "--route", "metamodel", "--store", store, "--workers", "1")
    assert out["complete"] and out["total"] == 17 * 6 and out["computed"] == 102
    assert set(out["counts"]) == {"collapse", "static", "motile"}
    again = sweep_json(*GRID, "--route", "metamodel", "--store", store)
    assert again["computed"] == 0 and again["resumed"] == 102 and again["counts"] == out["counts"]
    bad = runner.invoke(app, ["sweep", *GRID[:-1], "0.01", "--route", "metamodel",
                              "--store", store])
    assert bad.exit_code == 2 and "other parameters or settings" in bad.output


def test_sweep_table_output(tmp_path):
    result = runner.invoke(app, ["sweep", *GRID, "--route", "eps0", "--store",
                                 str(tmp_path / "e.zarr"), "--workers", "1"])
    assert result.exit_code == 0, result.output
    assert "sweep summary" in result.output and "points static" in result.output


def test_points_file(tmp_path):
    pts = tmp_path / "pts.csv"
    pts.write_text("Q,eps\n0.0,0.001\n0.04,0.001\n0.2,1\n")
    out = sweep_json("--points", str(pts), "--Qmu", "0.03", "--route", "metamodel",
                     "--store", str(tmp_path / "p.zarr"), "--workers", "1")
    assert out["counts"] == {"collapse": 1, "static": 1, "motile": 1}


@pytest.mark.parametrize("args, fragment", [
    (["--grid", "Q=0:1"], "NAME=START:STOP:N"),
    (["--grid", "w=0:2:3"], "'w'"),
    ([], "either as --grid"),
    (["--grid", "Q=0:0.1:3", "--route", "newton"], "newton"),
])
def test_input_errors(tmp_path, args, fragment):
    result = runner.invoke(app, ["sweep", *args, "--store", str(tmp_path / "x.zarr")])
    assert result.exit_code == 2 and fragment in result.output
    assert not (tmp_path / "x.zarr").exists()


def test_a_route_without_points_fails_before_work(tmp_path):
    result = runner.invoke(app, ["sweep", *GRID, "--route", "motors", "--store",
                                 str(tmp_path / "f.zarr")])
    assert result.exit_code == 2 and "motors" in result.output
    with pytest.raises(ParameterError, match="route 'motors' has no point evaluator"):
        run_sweep(Grid(Dimensionless(), (parse_axis("Q=0:0.1:3"),)), "motors",
                  tmp_path / "f.zarr")
    assert not (tmp_path / "f.zarr").exists()


def test_phase_diagram_computes_plots_and_fits_m(tmp_path):
    """On a meta-model store the fitted exponent is the meta-model's own m = 1/5."""
    store, out = str(tmp_path / "pd.zarr"), tmp_path / "pd.png"
    result = runner.invoke(app, ["phase-diagram", *GRID[:4], "--a", "0.1", "--w", "0.1",
                                 "--Qc", "0.3", "--Qmu", "0", "--route", "metamodel",
                                 "--store", store, "--out", str(out), "--workers", "1",
                                 "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert out.exists() and out.stat().st_size > 1000
    assert data["m_fit"] == pytest.approx(0.2, abs=1e-6) and data["m_paper"] == 0.2
    assert data["inconsistent_cells"] == 0
    assert data["eps_rows_bracketing_Q_s"] == data["eps_rows"] == 6
    refused = runner.invoke(app, ["phase-diagram", "--store", store, "--out", str(out)])
    assert refused.exit_code == 2 and "--overwrite" in refused.output
    replot = runner.invoke(app, ["phase-diagram", "--store", store, "--out", str(out),
                                 "--overwrite"])
    assert replot.exit_code == 0 and "m = 0.2000" in replot.output


def test_phase_diagram_refuses_missing_or_wrong_store(tmp_path):
    missing = runner.invoke(app, ["phase-diagram", "--store", str(tmp_path / "none.zarr")])
    assert missing.exit_code == 2 and "does not exist" in missing.output
    store = str(tmp_path / "q.zarr")
    sweep_json("--grid", "Q=0:0.1:3", "--route", "metamodel", "--store", store,
               "--workers", "1")
    wrong = runner.invoke(app, ["phase-diagram", "--store", store])
    assert wrong.exit_code == 2 and "exactly Q and eps" in wrong.output
