"""``neurogel simulate`` end to end."""

from __future__ import annotations

import json

import numpy as np
import pytest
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


def test_the_readme_run_saves_over_its_span_in_physical_units_and_cf_form(tmp_path):
    out = tmp_path / "run.nc"
    res = runner.invoke(app, ["simulate", "--Q", "0.1", "--json", "--out", str(out)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["Conventions"] == "CF-1.10"
        assert ds.sizes["time"] >= 50 and ds.sizes["time"] == data["n_saved"]
        assert all("units" in v.attrs and "long_name" in v.attrs for v in ds.variables.values())
        assert (ds.time.attrs["units"], ds.x_cell.attrs["units"], ds.sigma.attrs["units"]) == (
            "h", "um", "Pa")
        assert float(ds.time[0]) == 0.0
        # a polished motile decision: the saves go on for three relaxation times more
        assert "polished" in data["message"]
        hours = data["t_final_h"] / data["t_final"]
        span = data["t_final"] + 3.0 / data["rate"]
        assert float(ds.time[-1]) == pytest.approx(span * hours, rel=1e-12)
        decided = int(np.argmin(np.abs(ds.time.values - data["t_final_h"])))
        assert float(ds.length[decided]) == pytest.approx(data["length_um"], rel=0.05)
    dimensionless = tmp_path / "nd.nc"
    runner.invoke(app, ["simulate", "--Q", "0.1", "--json", "--dimensionless",
                        "--out", str(dimensionless)])
    with xr.open_dataset(dimensionless, engine="h5netcdf") as ds:
        assert ds.time.attrs["units"] == "1" and "eta/E" in ds.time.attrs["long_name"]
        assert float(ds.time[-1]) == pytest.approx(span, rel=1e-12)
