"""``neurogel simulate`` end to end."""

from __future__ import annotations

import json

import pytest
import xarray as xr
from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()
ARGS = ["simulate", "--w", "0.5", "--a", "1", "--eps", "1", "--Q", "-0.3",
        "--l0", "0.4472135954999579 um", "--n-cells", "16"]  # l0 = 1 length scale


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
        # the record ends with the state the collapse was decided from, at its own time
        assert float(ds.time[-1]) == pytest.approx(data["decision_time_h"], rel=1e-12)
        assert float(ds.length[-1]) == pytest.approx(data["final_length_um"], rel=1e-12)
        # decided (at the end of the record) before the collapse time it extrapolates to
        extrapolated = "(extrapolated)" in data["message"]
        assert extrapolated and data["decision_time"] < data["t_final"]


def test_simulate_bad_input_exits_2():
    res = runner.invoke(app, ARGS + ["--n-cells", "3"])
    assert res.exit_code == 2 and "--n-cells" in res.output
    res = runner.invoke(app, ARGS + ["--out", "x.txt"])
    assert res.exit_code == 2 and "--out" in res.output


def test_simulate_method_option():
    runs = [json.loads(runner.invoke(app, ARGS + ["--json", "--method", m]).stdout)
            for m in ("esdirk3", "trbdf2")]
    assert [r["state"] for r in runs] == ["collapse", "collapse"]
    assert abs(runs[0]["t_final"] - runs[1]["t_final"]) < 1e-3 * runs[1]["t_final"]
    res = runner.invoke(app, ARGS + ["--method", "euler"])
    assert res.exit_code == 2 and "--method must be one of esdirk3, trbdf2" in res.output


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
        # a polished motile decision, and the record ends there: 128.5 um at 37.0 h
        assert "polished" in data["message"] and data["state"] == "motile"
        assert float(ds.time[-1]) == pytest.approx(data["t_final_h"], rel=1e-12)
        assert float(ds.length[-1]) == pytest.approx(data["length_um"], rel=1e-12)
    dimensionless = tmp_path / "nd.nc"
    runner.invoke(app, ["simulate", "--Q", "0.1", "--json", "--dimensionless",
                        "--out", str(dimensionless)])
    with xr.open_dataset(dimensionless, engine="h5netcdf") as ds:
        assert ds.time.attrs["units"] == "1" and "eta/E" in ds.time.attrs["long_name"]
        assert float(ds.time[-1]) == pytest.approx(data["t_final"], rel=1e-12)


#: Short runs to a decision: a polished static state, a motile one and the growth cone's.
DECIDED = {"static": ["--Q", "0.045"], "motile": ["--Q", "0.1", "--eps", "0.01"],
           "growth cone": ["--Q", "0.045", "--growth-cone"]}


@pytest.mark.parametrize("case", sorted(DECIDED))
def test_summary_file_and_plot_describe_the_same_run(tmp_path, case):
    """The JSON's end of the run (decision time, length there) is the file's last time and
    length, and the decision time is marked in the file and the plot."""
    from neurogel.axoplasm.plotting import plot_run

    out, plot = tmp_path / "run.nc", tmp_path / "run.png"
    res = runner.invoke(app, ["simulate", *DECIDED[case], "--n-cells", "32", "--json",
                              "--out", str(out), "--plot", str(plot)])
    assert res.exit_code == 0, res.output
    data = json.loads(res.stdout)
    assert data["state"] == ("motile" if case == "motile" else "static")
    assert data["decision_time"] == data["t_final"] and plot.stat().st_size > 0
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        a = ds.attrs
        assert float(ds.time[-1]) == pytest.approx(data["decision_time_h"], rel=1e-12)
        assert float(ds.length[-1]) == pytest.approx(data["final_length_um"], rel=1e-12)
        assert float(ds.velocity[-1]) == pytest.approx(data["final_velocity_um_per_h"],
                                                       rel=1e-12)
        assert a["decision_time_h"] == pytest.approx(data["decision_time_h"], rel=1e-12)
        assert a["decision_time_dimensionless"] == data["decision_time"]
        assert a["final_length_um"] == pytest.approx(float(ds.length[-1]), rel=1e-12)
        if case == "motile":       # the answer's length is where the run ended
            assert data["final_length"] == data["length"]
        else:                      # the static length it approaches, drawn dashed
            assert float(ds.decided_length) == pytest.approx(data["length_um"], rel=1e-12)
        figure = plot_run(ds)
    ax = figure.axes[0]
    marks = [line for line in ax.get_lines() if str(line.get_label()).startswith("decided")]
    assert [line.get_label() for line in marks][-1].startswith(
        f"decided {data['state']} at t = {data['decision_time_h']:.4g} h")
    assert marks[-1].get_xdata()[0] == pytest.approx(data["decision_time_h"], rel=1e-12)


def test_global_attributes_carry_their_units(tmp_path):
    """Physical files: every dimensional attribute in um, h, um/h (or per h) beside its value
    in the scales of Eq. (15); --dimensionless files say so and carry only the latter."""
    physical, scaled = tmp_path / "run.nc", tmp_path / "nd.nc"
    for path, extra in ((physical, []), (scaled, ["--dimensionless"])):
        res = runner.invoke(app, ["simulate", "--Q", "0.045", "--n-cells", "32", "--json",
                                  "--out", str(path), *extra])
        assert res.exit_code == 0, res.output
    with xr.open_dataset(physical, engine="h5netcdf") as ds:
        a = ds.attrs
        assert a["units_system"] == "physical"
        scale = {"um": a["length_scale_um"], "h": a["time_scale_h"],
                 "um_per_h": a["velocity_scale_um_per_h"], "per_h": 1.0 / a["time_scale_h"]}
        for name in ("length", "velocity", "t_final", "l0", "t_end", "rate", "error"):
            assert name not in a              # no bare dimensional value
        pairs = 0
        for key, value in a.items():
            if not key.endswith("_dimensionless") or isinstance(value, str):
                continue
            stem = key.removesuffix("_dimensionless")
            (unit,) = [u for u in scale if f"{stem}_{u}" in a]
            assert a[f"{stem}_{unit}"] == pytest.approx(value * scale[unit], rel=1e-12)
            pairs += 1
        assert pairs >= 9
        assert a["l0_um"] == pytest.approx(float(ds.length[0]), rel=1e-12)
    with xr.open_dataset(scaled, engine="h5netcdf") as ds:
        a = ds.attrs
        assert a["units_system"] == "dimensionless"
        assert not [k for k in a if k.endswith(("_um", "_h", "_um_per_h", "_per_h"))]
        assert a["decision_time_dimensionless"] == float(ds.time[-1])
        assert a["length_dimensionless"] == pytest.approx(float(ds.decided_length), rel=1e-12)
