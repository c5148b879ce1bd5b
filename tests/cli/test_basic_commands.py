"""The closed-form commands: JSON keys, physical units, and input errors."""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

from neurogel import Dimensionless, PhysicalParameters
from neurogel.analytic import neurite, static_eps0
from neurogel.cli.main import app

runner = CliRunner()


def run_json(*args: str) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_state_json_keys_and_values_at_paper_defaults():
    """The full model by default: static at the cone's stall load Q_gc, with the axoplasm's
    static length at that load (the static solver at Q = Q_gc), and no comparison."""
    from neurogel.axoplasm.steady import solve_static

    p = Dimensionless()
    out = run_json("state")
    assert out["route"] == "full" and out["state"] == "static"
    for key in ("state", "length", "velocity", "Q_mu", "Q_s", "Q_gc"):
        assert key in out
    expected = solve_static(p.replace(Q=p.Q_gc)).length
    assert out["length"] == pytest.approx(expected, rel=1e-9)
    assert out["length_um"] == pytest.approx(expected * 0.4472135955, rel=1e-9)
    assert "relative_difference_from_full" not in out


def test_state_by_the_metamodel_names_its_distance_from_the_full_model():
    full = run_json("state")
    out = run_json("state", "--route", "metamodel")
    expected = neurite.neurite_state_metamodel(Dimensionless())
    assert out["route"] == "metamodel" and out["length"] == pytest.approx(expected.length)
    assert out["full_model_state"] == "static" and out["same_state_as_full"] is True
    assert out["compared_quantity"] == "length" and out["full_model_value"] == full["length"]
    assert out["relative_difference_from_full"] == pytest.approx(
        (expected.length - full["length"]) / full["length"], rel=1e-12)
    text = runner.invoke(app, ["state", "--route", "metamodel"]).output
    assert "neurite state (route metamodel)" in text
    assert "metamodel vs the full model (static): length" in text


def test_state_motile_with_options():
    out = run_json("state", "--Qmu", "-0.02")
    assert out["state"] == "motile" and out["velocity"] > 0
    assert out["velocity_um_per_h"] == pytest.approx(
        out["velocity"] * PhysicalParameters().scales.velocity.magnitude)


def test_static_and_threshold_by_the_full_model_and_the_approximations():
    """The full model by default; eps0 is its limit eps -> 0, so at eps = 1e-3 the two static
    lengths agree closely; the meta-model's threshold beside the full model's."""
    from neurogel.axoplasm.steady import solve_static, stalling_threshold

    full = run_json("static", "--Q", "0.04")
    assert full["route"] == "full"
    assert full["length"] == pytest.approx(solve_static(Dimensionless(Q=0.04)).length,
                                           rel=1e-9)
    out = run_json("static", "--Q", "0.04", "--route", "eps0")
    assert out["length"] == pytest.approx(
        static_eps0.static_length(Dimensionless(Q=0.04)).length, rel=1e-12)
    assert out["full_model_value"] == full["length"]
    assert abs(out["relative_difference_from_full"]) < 1e-4
    out = run_json("threshold", "--route", "metamodel", "--eps", "1")
    assert out["Q_s"] < static_eps0.threshold(Dimensionless())
    q_s = float(stalling_threshold(Dimensionless(eps=1.0)).Q_s)
    assert run_json("threshold", "--eps", "1")["Q_s"] == pytest.approx(q_s, rel=1e-9)
    assert out["relative_difference_from_full"] == pytest.approx((out["Q_s"] - q_s) / q_s,
                                                                 rel=1e-6)


def test_static_outside_range_reports_status():
    out = run_json("static", "--Q", "0.2", "--route", "eps0")
    assert out["status"] < 0 and out["state"] == "motile" and out["length"] is None
    assert "Qmu < Q < Q_s" in out["message"]
    assert out["full_model_state"] == "motile" and out["relative_difference_from_full"] is None
    assert out["not_compared_because"] == "the eps0 route gives no velocity here"


def test_params_from_physical_file(tmp_path):
    path = tmp_path / "p.toml"
    PhysicalParameters(E="200 Pa").to_file(path)
    out = run_json("params", "--params", str(path))
    assert out["a"] == pytest.approx(0.1)
    assert out["Qc"] == pytest.approx(90 / 200)
    assert out["stress_scale_Pa"] == 200.0


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["state", "--w", "1.5"], "'w' given an invalid value: 1.5; allowed range is (0, 1)"),
        (["static", "--a", "-1"], "'a'"),
        (["params", "--eps", "0"], "'eps'"),
        (["params", "--params", "/nonexistent.toml"], "does not exist"),
    ],
)
def test_bad_input_exits_2_with_message(args, fragment):
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    assert fragment in result.output


def test_every_command_has_help():
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0
    for name in ("params", "state", "static", "threshold", "reproduce"):
        sub = runner.invoke(app, [name, "--help"])
        assert sub.exit_code == 0 and "Usage" in sub.output


def test_reproduce_writes_png_and_pdf(tmp_path):
    result = runner.invoke(app, ["reproduce", "--out-dir", str(tmp_path), "--only", "fig3",
                                 "--only", "fig4", "--quick"])
    assert result.exit_code == 0, result.output
    for name in ("fig3", "fig4"):
        assert (tmp_path / f"{name}.png").stat().st_size > 10_000
        assert (tmp_path / f"{name}.pdf").exists()
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert set(manifest["figures"]) == {"fig3", "fig4"}
    bad = runner.invoke(app, ["reproduce", "--out-dir", str(tmp_path), "--only", "nope"])
    assert bad.exit_code == 2 and "valid names" in bad.output
    assert math.isfinite(manifest["figures"]["fig3"]["seconds"])
