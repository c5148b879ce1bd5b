"""``neurogel fit-traces`` end to end on the shipped synthetic traces (control only)."""

from __future__ import annotations

import json
from pathlib import Path

import xarray as xr
from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()
DATA = Path(__file__).resolve().parents[2] / "examples" / "data"


def _control_csv(tmp_path: Path) -> Path:
    lines = [line for line in (DATA / "synthetic_traces.csv").read_text().splitlines()
             if line.startswith(("trace,", "control,"))]
    path = tmp_path / "control.csv"
    path.write_text("\n".join(lines[::3] + [lines[-1]]) + "\n")
    return path


def test_fit_traces_fits_and_writes_the_curves(tmp_path):
    out, plot = tmp_path / "fit.nc", tmp_path / "fit.png"
    res = runner.invoke(app, [
        "fit-traces", str(_control_csv(tmp_path)),
        "--protocol", f"control={DATA / 'fit_control.toml'}", "--fit", "sigma_mu=3Pa:15Pa",
        "--x0", "8 Pa", "--l0", "3 um", "--n-cells", "12", "--json", "--out", str(out),
        "--plot", str(plot)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["status"] == 0 and data["dof"] > 0
    fitted = data["parameters"]["sigma_mu"]
    assert fitted["unit"] == "Pa" and isinstance(fitted["value"], float)
    assert abs(fitted["value"] - 7.0) < 0.1 and 0.0 < fitted["std"] < 0.1   # synthetic truth 7 Pa
    assert fitted["low"] < fitted["value"] < fitted["high"]
    assert plot.stat().st_size > 0
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds["fit_control"].attrs["units"] == "um"


def test_fit_traces_refuses_missing_protocols_and_bad_pairs(tmp_path):
    csv = _control_csv(tmp_path)
    res = runner.invoke(app, ["fit-traces", str(csv), "--protocol",
                              f"other={DATA / 'fit_control.toml'}", "--fit", "sigma_mu=3Pa:15Pa"])
    assert res.exit_code == 2 and "traces without protocol ['control']" in res.output
    res = runner.invoke(app, ["fit-traces", str(csv), "--protocol", "control",
                              "--fit", "sigma_mu=3Pa:15Pa"])
    assert res.exit_code == 2 and "TRACE=FILE.toml" in res.output
    res = runner.invoke(app, ["fit-traces", str(csv), "--protocol",
                              f"control={DATA / 'fit_control.toml'}", "--fit", "sigma_mu=3Pa:15Pa",
                              "--x0", "1 Pa", "--x0", "2 Pa"])
    assert res.exit_code == 2 and "one --x0 per --fit" in res.output
    res = runner.invoke(app, ["fit-traces", str(csv), "--protocol",
                              f"control={DATA / 'fit_control.toml'}", "--fit", "sigma_mu=3Pa:15Pa",
                              "--x0", "8"])
    assert res.exit_code == 2 and "'sigma_mu' needs a unit" in res.output
