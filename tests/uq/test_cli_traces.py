"""``neurogel fit-traces`` end to end on the shipped synthetic traces: the long file (control
only) and the lab file (wide, minutes, gaps, a protocol map), at small size."""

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
    assert res.exit_code == 2 and "conditions without protocol ['control']" in res.output
    res = runner.invoke(app, ["fit-traces", str(csv), "--protocol", "control",
                              "--fit", "sigma_mu=3Pa:15Pa"])
    assert res.exit_code == 2 and "CONDITION=FILE.toml" in res.output
    res = runner.invoke(app, ["fit-traces", str(csv), "--protocol",
                              f"control={DATA / 'fit_control.toml'}", "--fit", "sigma_mu=3Pa:15Pa",
                              "--x0", "1 Pa", "--x0", "2 Pa"])
    assert res.exit_code == 2 and "one --x0 per --fit" in res.output
    res = runner.invoke(app, ["fit-traces", str(csv), "--protocol",
                              f"control={DATA / 'fit_control.toml'}", "--fit", "sigma_mu=3Pa:15Pa",
                              "--x0", "8"])
    assert res.exit_code == 2 and "'sigma_mu' needs a unit" in res.output


LAB = DATA / "lab_traces.csv"
LAB_MAP = DATA / "lab_protocols.toml"
TRUTH_SIGMA_MU = 7.0    # Pa: the value lab_traces.csv was computed at (its header)


def test_the_lab_file_fits_back_the_value_it_was_computed_at():
    """Wide file in minutes, five neurites in two conditions, five gaps, one protocol map,
    each neurite from its own first length; at the mesh of the synthetic data (16 cells)
    and two starting points, the 95 % interval of sigma_mu holds the true 7 Pa."""
    assert f"sigma_mu = {TRUTH_SIGMA_MU:g} Pa" in LAB.read_text()
    res = runner.invoke(app, ["fit-traces", str(LAB), "--protocols", str(LAB_MAP),
                              "--fit", "sigma_mu=3Pa:15Pa", "--starts", "2", "--n-cells", "16",
                              "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    fitted = data["parameters"]["sigma_mu"]
    assert fitted["low"] < TRUTH_SIGMA_MU < fitted["high"], fitted
    assert fitted["std"] < 0.01 * TRUTH_SIGMA_MU              # the data do constrain it
    assert (data["traces"], data["conditions"], data["skipped_cells"]) == (5, 2, 5)
    first = [line for line in LAB.read_text().splitlines() if line[:1].isdigit()][0]
    names = [line for line in LAB.read_text().splitlines() if line.startswith("time")][0]
    for name, value in zip(names.split(",")[1:], first.split(",")[1:], strict=True):
        assert data["trace_data"][name]["l0_um"] == float(value)    # its first observation
    per = data["trace_data"]
    assert sum(t["points"] for t in per.values()) == data["observations"] == 5 * 17 - 5


def test_the_table_prints_the_count_of_gaps_skipped():
    res = runner.invoke(app, ["fit-traces", str(LAB), "--protocols", str(LAB_MAP),
                              "--fit", "sigma_mu=3Pa:15Pa", "--x0", "7.5 Pa", "--n-cells", "12"])
    assert res.exit_code == 0, res.output
    rows = dict(line.split(None, 1) for line in res.output.splitlines()[3:] if line.strip())
    assert rows["skipped_cells"].strip() == "5" and rows["traces"].strip() == "5"


def test_a_lab_file_without_all_its_protocols_or_with_bad_columns_is_refused(tmp_path):
    res = runner.invoke(app, ["fit-traces", str(LAB), "--protocol",
                              f"control={DATA / 'fit_control.toml'}", "--fit",
                              "sigma_mu=3Pa:15Pa"])
    assert res.exit_code == 2
    assert "conditions without protocol ['blebbistatin']" in res.output
    bad = tmp_path / "bad.csv"
    bad.write_text("time_min,control_1,control_1\n0,1,1\n30,1,1\n")
    res = runner.invoke(app, ["fit-traces", str(bad), "--protocols", str(LAB_MAP),
                              "--fit", "sigma_mu=3Pa:15Pa"])
    assert res.exit_code == 2
    assert f"{str(bad)!r}, line 1, column 3 ('control_1'): duplicate column" in res.output
    res = runner.invoke(app, ["fit-traces", str(LAB), "--protocols", str(LAB_MAP),
                              "--protocol", f"control={DATA / 'fit_control.toml'}",
                              "--fit", "sigma_mu=3Pa:15Pa"])
    assert res.exit_code == 2 and "given twice for ['control']" in res.output
    res = runner.invoke(app, ["fit-traces", str(LAB), "--protocols", str(LAB_MAP),
                              "--fit", "sigma_mu=3Pa:15Pa", "--time-unit", "h"])
    assert res.exit_code == 2 and "the header states 'min' but --time-unit 'h'" in res.output
    res = runner.invoke(app, ["fit-traces", str(LAB), "--protocols", str(LAB_MAP),
                              "--fit", "sigma_mu=3Pa:15Pa", "--l0", "3"])
    assert res.exit_code == 2 and "--l0 must carry units of um" in res.output
