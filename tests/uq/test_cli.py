"""The ``uq``, ``sensitivity`` and ``fit`` commands: outputs, files, and input errors."""

from __future__ import annotations

import json
import warnings
from pathlib import Path

import pytest
import xarray as xr
from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()


def _json(result):
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_uq_reports_probabilities_and_writes_the_summary(tmp_path):
    out = tmp_path / "summary.nc"
    data = _json(runner.invoke(app, ["uq", "--n", "200", "--seed", "3", "--vary", "chi_cbar",
                                     "--vary", "zeta_c=1e14Pa*s/m^2:1e15Pa*s/m^2:log-uniform",
                                     "--out", str(out), "--json"]))
    prob = data["probabilities"]
    assert sum(p["estimate"] for p in prob.values()) == pytest.approx(1.0)
    ds = xr.open_dataset(out, engine="h5netcdf")
    assert ds.attrs["n_samples"] == data["n"] == 200
    for state, p in prob.items():   # the JSON's numbers are the file's
        lo, hi = p["interval"]
        assert [p["estimate"], lo, hi] == ds.probability.sel(state=state).values.tolist()
    table = runner.invoke(app, ["uq", "--n", "50", "--seed", "3"])
    assert table.exit_code == 0 and "P(motile)" in table.stdout


def test_uq_sensitivity_and_fit_default_to_the_full_model_and_name_their_route(tmp_path):
    """The full model unless an approximation is asked for by name; the table's title and a
    row, the JSON's ``route`` key and the file's attribute say which; an approximation says
    that its difference from the full model was not computed."""
    out = tmp_path / "uq.nc"
    table = runner.invoke(app, ["uq", "--n", "20", "--seed", "1", "--workers", "1",
                                "--out", str(out)])
    assert table.exit_code == 0, table.output
    assert "20 samples, full route" in table.stdout
    assert [line.split() for line in table.stdout.splitlines()][3] == ["route", "full"]
    assert "difference" not in table.stdout
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.attrs["route"] == "full"
    data = _json(runner.invoke(app, ["uq", "--n", "20", "--seed", "1", "--workers", "1",
                                     "--json"]))
    assert data["route"] == "full"
    assert "difference_from_full" not in data
    meta = _json(runner.invoke(app, ["uq", "--n", "20", "--seed", "1", "--workers", "1",
                                     "--route", "metamodel", "--json"]))
    assert meta["route"] == "metamodel" and meta["difference_from_full"] is None
    assert "not computed" in meta["difference_note"]
    velocities = [d["velocity_um_per_h"]["mean"]["estimate"] for d in (data, meta)]
    assert abs(velocities[1] / velocities[0] - 1) > 0.1  # the two routes' answers differ
    text = runner.invoke(app, ["uq", "--n", "20", "--route", "metamodel"]).stdout
    assert "metamodel route" in text and "difference from the full model  not computed" in text
    sobol = _json(runner.invoke(app, ["sensitivity", "--n", "4", "--vary", "zeta_c",
                                      "--workers", "1", "--json"]))
    assert sobol["route"] == sobol["attrs"]["route"] == "full"
    sobol_text = runner.invoke(app, ["sensitivity", "--n", "4", "--vary", "zeta_c",
                                     "--workers", "1"]).stdout
    assert "Sobol' indices of velocity, full route" in sobol_text
    csv = tmp_path / "v.csv"
    csv.write_text("observable,force_pN,value,sigma\nneurite_velocity,,10,1\n")
    fitted = tmp_path / "fit.nc"
    fit = _json(runner.invoke(app, ["fit", "--data", str(csv), "--fit", "sigma_mu=-90Pa:90Pa",
                                    "--json", "--out", str(fitted)]))
    assert fit["route"] == "full" and fit["status"] == 0
    assert fit["Qmu"] < -0.1  # the full model's 10 um/h (the meta-model's: -0.0158)
    with xr.open_dataset(fitted, engine="h5netcdf") as ds:
        assert ds.attrs["route"] == "full"


def test_sensitivity_command(tmp_path):
    out = tmp_path / "sobol.zarr"
    result = runner.invoke(app, ["sensitivity", "--n", "32", "--vary", "zeta_c", "--vary",
                                 "chi_cbar", "--quantity", "margin_s", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "zeta_c" in result.stdout and "ST" in result.stdout
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # consolidated: plain xarray opens it without warnings
        ds = xr.open_zarr(out)
    assert set(ds.parameter.values) == {"zeta_c", "chi_cbar"}


def test_fit_reproduces_the_choice_of_qmu(tmp_path):
    csv = tmp_path / "v.csv"
    csv.write_text("observable,force_pN,value,sigma\nneurite_velocity,,10,1\n")
    data = _json(runner.invoke(app, ["fit", "--data", str(csv), "--fit", "sigma_mu=-90Pa:90Pa",
                                     "--route", "metamodel", "--json",
                                     "--out", str(tmp_path / "fit.nc")]))
    assert data["route"] == "metamodel"
    assert data["Qmu"] == pytest.approx(-0.0158, abs=5e-4)
    assert data["status"] == 0


def test_fit_with_mcmc(tmp_path):
    csv = tmp_path / "v.csv"
    csv.write_text("observable,force_pN,value,sigma\nvelocity,30,5.0,0.5\nvelocity,50,11.0,0.5\n")
    post = tmp_path / "post.nc"
    data = _json(runner.invoke(app, ["fit", "--data", str(csv), "--fit", "chi_cbar", "--mcmc",
                                     "--steps", "60", "--burn", "20", "--posterior-out",
                                     str(post), "--json"]))
    assert data["posterior"]["chi_cbar"]["unit"] == "Pa"
    with xr.open_dataset(post, engine="h5netcdf") as ds:   # CF: one unit per variable
        assert ds["samples_chi_cbar"].shape == (16 * 40,)
        assert ds["samples_chi_cbar"].attrs["units"] == "Pa" and "samples" not in ds
        assert ds.attrs["Conventions"].startswith("CF-")
        assert all("units" in v.attrs for v in ds.data_vars.values())


@pytest.mark.parametrize(("args", "message"), [
    (["uq", "--vary", "stiffness"], "unknown physical parameter 'stiffness'"),
    (["uq", "--vary", "E=400Pa:200Pa"], "low < high"),
    (["uq", "--fix", "E"], "NAME=VALUE"),
    (["uq", "--n", "50", "--vary", "L=10:20"], "'L' needs a unit (Table I: m)"),
    (["uq", "--n", "5", "--fix", "sigma_mu=-4.7"], "'sigma_mu' needs a unit (Table I: Pa)"),
    (["fit", "--data", "obs.csv", "--fit", "sigma_mu=-90:90"], "'sigma_mu' needs a unit"),
    (["uq", "--out", "x.txt", "--n", "5"], "must end in .nc or .zarr"),
    (["sensitivity", "--n", "100"], "power of 2"),
    (["sensitivity", "--quantity", "length", "--n", "8"], "valid outputs"),
])
def test_bad_input_exits_2_with_the_reason(args, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "obs.csv").write_text("observable,force_pN,value\nneurite_velocity,,10\n")
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    assert message in result.output


def test_malformed_csv_exits_2(tmp_path):
    csv = tmp_path / "bad.csv"
    csv.write_text("observable,value\nspeed,3\n")
    result = runner.invoke(app, ["fit", "--data", str(csv), "--fit", "chi_cbar"])
    assert result.exit_code == 2 and "unknown observable 'speed'" in result.output


def test_fixed_parameters_from_options_and_files(tmp_path):
    toml = tmp_path / "phys.toml"
    toml.write_text('[physical]\nsigma_mu = "-4.75 Pa"\n')
    csv = tmp_path / "v.csv"
    csv.write_text("observable,force_pN,value,sigma\nneurite_velocity,,10,1\n")
    # with sigma_mu fixed at the meta-model's calibrated value, fitting chi_cbar by the
    # meta-model returns Table I's 90 Pa
    for extra in (["--params", str(toml)], ["--fix", "sigma_mu=-0.00475 kPa"]):
        data = _json(runner.invoke(app, ["fit", "--data", str(csv), "--fit", "chi_cbar",
                                         "--route", "metamodel", "--json", *extra]))
        value = data["parameters"]["chi_cbar"]["value"]
        assert value == pytest.approx(90.0, rel=1e-3)


def test_a_bare_number_in_a_physical_table_is_refused_by_name(tmp_path):
    toml = tmp_path / "phys.toml"
    toml.write_text("[physical]\nL = 15\n")
    result = runner.invoke(app, ["uq", "--n", "5", "--params", str(toml)])
    assert result.exit_code == 2 and "'L' needs a unit (Table I: m)" in result.output


def test_uq_store_resumes_and_refuses_another_sample(tmp_path):
    store = str(tmp_path / "sample.zarr")
    args = ["uq", "--n", "40", "--seed", "2", "--store", store, "--workers", "1", "--json"]
    first = _json(runner.invoke(app, args))
    again = _json(runner.invoke(app, args))  # every block already stored: read back
    assert again == first
    other = runner.invoke(app, [*args[:4], "3", *args[5:]])
    assert other.exit_code == 2 and "other parameters or settings" in other.output


def test_uq_outputs_are_cf(tmp_path):
    """Every numeric variable of the uq, sensitivity and fit files has units (one each)."""
    obs = Path(__file__).parents[2] / "examples" / "data" / "observations.csv"
    runs = {"uq.nc": ["uq", "--n", "40", "--seed", "1"], "sobol.nc": ["sensitivity", "--n", "8"],
            "fit.nc": ["fit", "--data", str(obs), "--fit", "sigma_mu=-90Pa:90Pa"]}
    for name, args in runs.items():
        out = tmp_path / name
        res = runner.invoke(app, [*args, "--out", str(out)])
        assert res.exit_code == 0, res.output
        with xr.open_dataset(out, engine="h5netcdf") as ds:
            assert ds.attrs["Conventions"].startswith("CF-")
            numeric = [v for v in ds.variables.values() if v.dtype.kind in "iufc"]
            assert numeric and all("units" in v.attrs and "long_name" in v.attrs
                                   for v in numeric), name
    with xr.open_dataset(tmp_path / "fit.nc", engine="h5netcdf") as ds:
        assert ds["value_sigma_mu"].attrs["units"] == "Pa"
        assert ds["observed_0"].attrs["units"] == "um/h"


def test_uq_json_is_numbers_with_the_units_in_the_keys():
    """The documented layout (docs/howto/uncertainty.md): every value a number (or a list of
    two numbers for an interval), the unit in the key, the Table I base in SI units."""
    data = _json(runner.invoke(app, ["uq", "--n", "16", "--seed", "0", "--route", "metamodel",
                                     "--vary", "L=10um:20um", "--vary", "E", "--json"]))
    assert (data["route"], data["n"], data["seed"], data["sampler"]) == (
        "metamodel", 16, 0, "random")
    assert data["level"] == 0.95
    assert data["space"]["L"] == {"low_m": pytest.approx(1e-5), "high_m": pytest.approx(2e-5),
                                  "dist": "uniform"}
    assert data["space"]["E"] == {"low_Pa": 200.0, "high_Pa": 400.0, "dist": "uniform"}
    assert data["base"]["E_Pa"] == 300.0 and data["base"]["zeta_c_Pa_s_per_m2"] == 5e14
    assert data["base"]["w_dimensionless"] == 0.1 and data["tie_zeta_mu"] is True
    assert all(isinstance(v, float) for v in data["base"].values())
    n_static = data["length_um"]["n"]
    counts = round(data["probabilities"]["static"]["estimate"] * 16)
    assert n_static == counts and isinstance(n_static, int)
    for group in ("velocity_um_per_h", "length_um"):
        assert sorted(data[group]["quantiles"]) == ["q05", "q25", "q50", "q75", "q95"]
    for p in data["probabilities"].values():
        lo, hi = p["interval"]
        assert isinstance(p["estimate"], float) and 0 <= lo <= p["estimate"] <= hi <= 1
    mean = data["length_um"]["mean"]
    if n_static:
        lo, hi = mean["interval"]
        assert lo <= mean["estimate"] <= hi
