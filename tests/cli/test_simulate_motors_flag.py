"""``neurogel simulate --motors`` runs the three-field model, like ``neurogel motors simulate``."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()


@pytest.mark.parametrize("extra", [[], ["--method", "trbdf2"], ["--n-cells", "30"]])
def test_simulate_motors_matches_the_motors_command(extra):
    """The same run by both doors: the time (1 = eta/E = 3.33 s), the method and the cells
    passed on, every other option at `motors simulate`'s defaults."""
    common = ["--D", "0.5", "--json", *extra]
    flag = runner.invoke(app, ["simulate", "--motors", "--t-end", "3.3333333333333335 s",
                               *common])
    direct = runner.invoke(app, ["motors", "simulate", "--t-end", "1", *common])
    assert flag.exit_code == direct.exit_code, flag.output
    a, b = json.loads(flag.stdout), json.loads(direct.stdout)
    assert a["length"] == b["length"] and a["motor_balance_error"] < 1e-12
    assert a["steps"] == b["steps"]


def test_motor_options_without_motors_and_a_bogus_method_are_refused():
    for args, words in ((["--D", "0.5"], "--D set the motor model"),
                        (["--tau-c", "2", "--c-tip", "1"], "--tau-c, --c-tip"),
                        (["--method", "bogus"], "--method must be one of")):
        result = runner.invoke(app, ["simulate", *args])
        assert result.exit_code == 2 and words in result.output, result.output


def test_simulate_motors_refuses_growth_cone():
    result = runner.invoke(app, ["simulate", "--motors", "--growth-cone"])
    assert result.exit_code == 2 and "--motors takes neither" in result.output


def test_the_motor_file_ends_where_the_summary_does(tmp_path):
    """A collapse of the motor model: the JSON's end (time, length) is the file's last, the
    decision time is marked, and the file says it is in the scales of Eq. (15)."""
    import xarray as xr

    out = tmp_path / "motors.nc"
    res = runner.invoke(app, ["simulate", "--motors", "--Q", "-0.3", "--eps", "1", "--w", "0.5",
                              "--a", "1", "--t-end", "166.66666666666669 s", "--n-cells", "16",
                              "--json", "--out", str(out)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["state"] == "collapse" and data["decision_time"] == data["t_final"] < 50.0
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        a = ds.attrs
        assert (float(ds.t[-1]), float(ds.length[-1])) == (data["t_final"], data["length"])
        assert a["decision_time_dimensionless"] == data["decision_time"]
        assert a["final_length_dimensionless"] == data["length"]
        assert a["units_system"] == "dimensionless" and a["Conventions"] == "CF-1.10"
        assert all(v.attrs["units"] == "1" for v in ds.variables.values())
        assert data["length"] < 1e-3                   # below the collapse length l_min
