"""The commands of the steady solvers: velocity, stability and --method full."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from neurogel.axoplasm import solve_static, solve_travelling_wave, stalling_threshold
from neurogel.cli.main import app
from neurogel.parameters import Dimensionless

runner = CliRunner()


def run_json(*args: str) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_velocity_reports_the_motile_wave():
    out = run_json("velocity", "--Q", "0.2", "--eps", "0.01")
    p = Dimensionless(Q=0.2, eps=0.01)
    assert out["state"] == "motile" and out["status"] == 0
    assert out["velocity"] == pytest.approx(solve_travelling_wave(p).velocity, rel=1e-10)
    assert out["Q_s"] == pytest.approx(stalling_threshold(p).Q_s, rel=1e-10)
    assert out["velocity_um_per_h"] > 0


def test_velocity_below_threshold_is_zero_with_the_negative_wave_velocity():
    out = run_json("velocity", "--Q", "0.0")
    assert out["state"] == "collapse" and out["velocity"] == 0.0 and out["wave_velocity"] < 0


def test_stability_reports_a_stable_static_state():
    out = run_json("stability", "--Q", "0.045", "--eps", "1", "--n", "24")
    assert out["stable"] is True and out["n_unstable"] == 0 and out["leading_rate"] > 0
    assert len(out["eigenvalues_real"]) == 5 and out["eigenvalues_real"][0] < 0


def test_stability_without_static_state_reports_the_status():
    out = run_json("stability", "--Q", "0.3", "--n", "24")
    assert out["status"] == -6 and "motile" in out["message"]


def test_full_method_of_static_and_threshold():
    out = run_json("static", "--route", "full", "--Q", "0.045", "--eps", "0.1")
    assert out["state"] == "static"
    assert out["length"] == pytest.approx(
        solve_static(Dimensionless(Q=0.045, eps=0.1)).length, rel=1e-10)
    thr = run_json("threshold", "--route", "full", "--eps", "0.1")
    assert thr["Q_s"] == pytest.approx(stalling_threshold(Dimensionless(eps=0.1)).Q_s)
    assert thr["status"] == 0


def test_invalid_input_exits_with_code_2():
    result = runner.invoke(app, ["velocity", "--w", "1.5"])
    assert result.exit_code == 2 and "'w'" in result.output
    result = runner.invoke(app, ["stability", "--n-eigenvalues", "0"])
    assert result.exit_code == 2
