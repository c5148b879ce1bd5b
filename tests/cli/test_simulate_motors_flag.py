"""``neurogel simulate --motors`` runs the three-field model, like ``neurogel motors simulate``."""

from __future__ import annotations

import json

from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()


def test_simulate_motors_matches_the_motors_command():
    common = ["--t-end", "1", "--n-cells", "30", "--D", "0.5", "--json"]
    flag = runner.invoke(app, ["simulate", "--motors", *common])
    direct = runner.invoke(app, ["motors", "simulate", *common])
    assert flag.exit_code == direct.exit_code, flag.output
    a, b = json.loads(flag.stdout), json.loads(direct.stdout)
    assert a["length"] == b["length"] and a["motor_balance_error"] < 1e-12


def test_simulate_motors_refuses_growth_cone():
    result = runner.invoke(app, ["simulate", "--motors", "--growth-cone"])
    assert result.exit_code == 2 and "--motors takes neither" in result.output
