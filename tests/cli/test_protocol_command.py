"""``neurogel protocol FILE.toml`` end to end: outputs, refusals and exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import xarray as xr
from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()

FILE = """
name = "wash-in"
duration = "3 h"
[run]
save_every = "0.5 h"
n_cells = 16
[[events]]
drug = "blebbistatin"
dose = 1.0
at = "1 h"
[[events]]
drug = "blebbistatin"
dose = 0.0
at = "2 h"
over = "30 min"
"""


def _file(tmp_path, text=FILE):
    path = tmp_path / "p.toml"
    path.write_text(text)
    return path


def test_protocol_writes_the_trace_and_the_plot(tmp_path):
    out, plot = tmp_path / "run.nc", tmp_path / "run.png"
    res = runner.invoke(app, ["protocol", str(_file(tmp_path)), "--json", "--out", str(out),
                              "--plot", str(plot)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["protocol"] == "wash-in" and data["t_final_h"] == 3.0
    assert data["events"] == ["blebbistatin dose 1 at 1 h", "blebbistatin dose 0, ramp 2-2.5 h"]
    assert plot.stat().st_size > 0
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.length.attrs["units"] == "um" and ds.time.attrs["units"] == "h"
        assert ds.event_start.values.tolist() == [1.0, 2.0]
        assert {0.0, 1.0, 2.0, 2.5, 3.0} <= set(ds.time.values.tolist())


def test_protocol_never_overwrites_an_output(tmp_path):
    out = tmp_path / "run.nc"
    out.write_text("keep")
    res = runner.invoke(app, ["protocol", str(_file(tmp_path)), "--out", str(out)])
    assert res.exit_code == 2 and "exists" in res.output and "--overwrite" in res.output
    assert out.read_text() == "keep"
    link = tmp_path / "link.nc"
    link.symlink_to(out)
    res = runner.invoke(app, ["protocol", str(_file(tmp_path)), "--out", str(link)])
    assert res.exit_code == 2 and "symbolic link" in res.output and out.read_text() == "keep"
    res = runner.invoke(app, ["protocol", str(_file(tmp_path)), "--out", str(out),
                              "--overwrite"])
    assert res.exit_code == 0
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.length.attrs["units"] == "um"


def test_a_bad_protocol_file_exits_2_naming_the_problem(tmp_path):
    path = _file(tmp_path, FILE.replace('"blebbistatin"', '"aspirin"', 1))
    res = runner.invoke(app, ["protocol", str(path)])
    assert res.exit_code == 2 and "unknown drug 'aspirin'" in res.output
    res = runner.invoke(app, ["protocol", str(_file(tmp_path)), "--out", "x.zarr"])
    assert res.exit_code == 2 and "--out must end in .nc" in res.output


def test_a_failed_segment_exits_1_and_still_writes_the_trace(tmp_path):
    path = _file(tmp_path, FILE.replace("n_cells = 16", "n_cells = 16\nmax_steps = 30"))
    out = tmp_path / "run.nc"
    res = runner.invoke(app, ["protocol", str(path), "--json", "--out", str(out)])
    assert res.exit_code == 1, res.output
    data = json.loads(res.stdout)
    assert data["status"] < 0 and "segment" in data["message"]
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["status"] == data["status"]


EXAMPLE = Path(__file__).parents[2] / "examples" / "protocols" / "nocodazole_washout.toml"


@pytest.mark.parametrize("duration, settled", [("12 h", False), ("60 h", True)])
def test_the_washout_says_whether_it_settled_or_is_heading_to_its_static_state(
        tmp_path, duration, settled):
    """6 h after the washout the neurite is 25 % short of the static length the run
    predicts, still growing; 54 h after, it has settled there."""
    path = _file(tmp_path, EXAMPLE.read_text().replace('duration = "12 h"',
                                                       f'duration = "{duration}"'))
    out = tmp_path / "run.nc"
    res = runner.invoke(app, ["protocol", str(path), "--json", "--out", str(out)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["state"] == data["predicted_state"] == "static"
    assert data["settled"] is settled
    assert data["end_state"] == ("settled" if settled else "heading")
    steady, final = data["steady_length_um"], data["final_length_um"]
    assert data["relative_distance"] == pytest.approx((steady - final) / steady, rel=1e-12)
    if settled:
        assert abs(data["relative_distance"]) <= data["settle_tolerance"] == 0.01
        assert data["end"].startswith(f"settled static {steady:.3g} um")
    else:
        assert 0.2 < data["relative_distance"] < 0.3 and data["final_velocity_um_per_h"] > 0
        assert data["end"].startswith(f"heading to static {steady:.3g} um (now {final:.3g} um")
        assert "growing" in data["end"] and data["end"] in data["message"]
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["settled"] == int(settled) and ds.attrs["end"] == data["end"]
        assert ds.attrs["steady_length_um"] == steady
        assert float(ds.length[-1]) == final
