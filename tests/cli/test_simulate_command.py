"""``neurogel simulate`` end to end."""

from __future__ import annotations

import json

import xarray as xr
from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()
ARGS = ["simulate", "--w", "0.5", "--a", "1", "--eps", "1", "--Q", "-0.3", "--l0", "1",
        "--n-cells", "16"]


def test_simulate_json_out_and_plot(tmp_path):
    out, plot = tmp_path / "run.nc", tmp_path / "run.png"
    res = runner.invoke(app, ARGS + ["--json", "--out", str(out), "--plot", str(plot)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["state"] == "collapse" and data["status"] == 1
    assert {"length", "velocity", "t_final", "message"} <= set(data)
    assert plot.stat().st_size > 0
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["state"] == "collapse" and "rho" in ds


def test_simulate_bad_input_exits_2():
    res = runner.invoke(app, ARGS + ["--n-cells", "3"])
    assert res.exit_code == 2 and "n_cells" in res.output
    res = runner.invoke(app, ARGS + ["--out", "x.txt"])
    assert res.exit_code == 2 and "--out" in res.output


def test_simulate_method_option():
    runs = [json.loads(runner.invoke(app, ARGS + ["--json", "--method", m]).stdout)
            for m in ("esdirk3", "trbdf2")]
    assert [r["state"] for r in runs] == ["collapse", "collapse"]
    assert abs(runs[0]["t_final"] - runs[1]["t_final"]) < 1e-3 * runs[1]["t_final"]
    res = runner.invoke(app, ARGS + ["--method", "euler"])
    assert res.exit_code == 2 and "'method'" in res.output
