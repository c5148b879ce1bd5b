"""``neurogel motors`` commands."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()


def _json(args: list[str]) -> dict:
    res = runner.invoke(app, ["motors", *args, "--json"])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def test_stability_reports_the_threshold():
    out = _json(["stability", "--Qc", "5.0", "--D", "0.1", "--tau-c", "1.0"])
    assert out["kind"] == "stationary" and out["unstable"] is True
    assert out["Qc_star"] == pytest.approx(4.1974, rel=1e-4)
    assert out["growth_rate"] > 0


def test_phase_and_simulate_and_static(tmp_path):
    ph = _json(["phase", "--n", "4", "--out", str(tmp_path / "ph.nc"), "--plot",
                str(tmp_path / "ph.png")])
    assert ph["points"] == 16 and (tmp_path / "ph.png").stat().st_size > 0
    waves = _json(["phase", "--n", "2", "--route", "waves", "--eps", "1.0", "--x", "Q",
                   "--x-range", "0.04", "0.06", "--y", "Qc", "--y-range", "0.3", "0.31"])
    assert waves["fraction_static"] == 0.5 and waves["fraction_motile"] == 0.5
    sim = _json(["simulate", "--eps", "1.0", "--Q", "0.05", "--t-end", "0.5", "--n-cells",
                 "12", "--out", str(tmp_path / "run.nc")])
    assert sim["status"] == 2 and sim["mt_balance_error"] < 1e-12
    assert (tmp_path / "run.nc").exists()
    st = _json(["static", "--eps", "0.1", "--Q", "0.04", "--D", "1.0"])
    assert st["status"] == 0 and 0.4 < st["length"] < 0.6
    wv = _json(["wave", "--eps", "1.0", "--Q", "0.5", "--D", "0.1"])
    assert wv["status"] == 0 and wv["velocity"] > 0


def test_invalid_input_exits_with_code_2():
    res = runner.invoke(app, ["motors", "stability", "--D", "-1"])
    assert res.exit_code == 2 and "'D'" in res.output
    res = runner.invoke(app, ["motors", "simulate", "--out", "x.txt"])
    assert res.exit_code == 2


@pytest.mark.parametrize("Qc", ["2.0", "3.0"])
def test_a_static_solve_that_runs_away_is_a_failure_with_its_reason(Qc):
    """Newton's iterate ran to a length whose residual under- or overflows: a status and a
    message, null values, exit 1 (it was a ZeroDivisionError / OverflowError traceback)."""
    result = runner.invoke(app, ["motors", "static", "--Qc", Qc, "--Q", "0.1", "--json"])
    assert result.exit_code == 1, result.output
    out = json.loads(result.stdout)
    assert out["status"] < 0 and out["message"] and out["length"] is None
