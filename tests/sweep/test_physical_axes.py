"""Sweeps over physical parameters of Table I, given with their units: each point is the
physical set with the swept values, mapped to its groups by Eq. (15); the store keeps both."""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

from neurogel.cli.main import app
from neurogel.parameters import Dimensionless, ParameterError
from neurogel.sweep import Grid, open_dataset, parse_axis

runner = CliRunner()


def test_values_with_units_make_a_physical_axis_in_table_i_units():
    ax = parse_axis("E=0.1kPa:1kPa:3:log")
    assert ax.physical and ax.unit == "Pa" and ax.scale == "log"
    assert ax.values == pytest.approx((1e2, math.sqrt(1e5), 1e3), rel=1e-14)
    lst = parse_axis("L=10um,20 um")
    assert lst.values == pytest.approx((1e-5, 2e-5)) and lst.unit == "m"
    assert not parse_axis("Q=0.01,0.02").physical
    assert parse_axis("Q=3Pa,6Pa").physical  # the tip stress, not the group


def test_a_physical_point_is_the_groups_of_its_physical_set():
    """sigma_mu and E swept: Qmu = sigma_mu/E, Qc = chi_cbar/E, vp = v_p sqrt(eta zeta_mu)/E
    at Table I's other values (eta 1e3 Pa s, zeta_mu 5e15 Pa s/m^2, chi_cbar 90 Pa,
    v_p 2e-8 m/s)."""
    g = Grid(Dimensionless(), (parse_axis("sigma_mu=-10Pa:20Pa:4"), parse_axis("E=200Pa,400Pa")))
    for i, sigma in enumerate((-10.0, 0.0, 10.0, 20.0)):
        for j, E in enumerate((200.0, 400.0)):
            p = g.params((i, j))
            assert p.Qmu == pytest.approx(sigma / E, abs=1e-15)
            assert p.Qc == pytest.approx(90.0 / E, rel=1e-14)
            assert p.vp == pytest.approx(2e-8 * math.sqrt(1e3 * 5e15) / E, rel=1e-14)
            assert (p.a, p.eps, p.w) == pytest.approx((0.1, 1e-3, 0.1), rel=1e-14)


def test_the_coordinates_carry_both_systems():
    g = Grid(Dimensionless(), (parse_axis("sigma_mu=-10Pa:20Pa:4"), parse_axis("E=200Pa,400Pa")))
    coords = g.coords()
    assert coords["E"][2]["units"] == "Pa" and coords["sigma_mu"][2]["units"] == "Pa"
    dims, values, _ = coords["Qmu_dimensionless"]
    assert dims == ("sigma_mu", "E") and values[3, 0] == pytest.approx(0.1)
    assert coords["Qc_dimensionless"][0] == ("E",)
    assert "a_dimensionless" not in coords  # nothing swept moves a


def test_a_group_set_by_a_physical_axis_too_is_refused():
    with pytest.raises(ParameterError, match="both set the group 'Qmu'"):
        Grid(Dimensionless(), (parse_axis("sigma_mu=1Pa,2Pa"), parse_axis("Qmu=0,0.1")))
    Grid(Dimensionless(), (parse_axis("sigma_mu=1Pa,2Pa"), parse_axis("eps=0.1,1")))


@pytest.mark.parametrize("spec,words", [
    ("sigma_mu=-10:20:3", ("physical parameter", "with their unit", "Pa")),
    ("E=1s:2s:3", ("'E'", "wrong units")),
    ("E=-1Pa:2Pa:3", ("'E'",)),
    ("nonsense=1Pa:2Pa:3", ("unknown physical parameter",)),
])
def test_bad_physical_axes_are_refused_by_name(spec, words):
    with pytest.raises(ParameterError) as exc:
        Grid(Dimensionless(), (parse_axis(spec),))
    assert all(w in str(exc.value) for w in words), str(exc.value)


def test_the_cli_sweeps_a_physical_plane_into_a_store_in_both_systems(tmp_path):
    store = tmp_path / "phys.zarr"
    result = runner.invoke(app, ["sweep", "--grid", "sigma_mu=-10Pa:20Pa:3", "--grid",
                                 "E=0.1kPa:1kPa:2:log", "--route", "eps0", "--Q", "0.01",
                                 "--store", str(store), "--quiet", "--json"])
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["total"] == 6
    ds = open_dataset(store)
    assert ds.E.attrs["units"] == "Pa" and list(ds.E.values) == pytest.approx([1e2, 1e3])
    assert float(ds.Qmu_dimensionless.sel(sigma_mu=20.0, E=1e3)) == pytest.approx(0.02)
    assert float(ds.Q_mu.sel(sigma_mu=20.0, E=1e3)) == pytest.approx(0.02)
    # the same physical sweep again resumes; a group sweep of Q is another sweep
    again = runner.invoke(app, ["sweep", "--grid", "sigma_mu=-10Pa:20Pa:3", "--grid",
                                "E=0.1kPa:1kPa:2:log", "--route", "eps0", "--Q", "0.01",
                                "--store", str(store), "--quiet", "--json"])
    assert again.exit_code == 0 and json.loads(again.stdout)["resumed"] == 6


def test_a_physical_base_file_is_the_set_the_axes_change(tmp_path):
    params = tmp_path / "p.toml"
    params.write_text('[physical]\nE = "250 Pa"\n')
    store = tmp_path / "s.zarr"
    result = runner.invoke(app, ["sweep", "--params", str(params), "--grid",
                                 "sigma_mu=5Pa,10Pa", "--route", "eps0", "--store", str(store),
                                 "--quiet"])
    assert result.exit_code == 0, result.output
    assert list(open_dataset(store).Qmu_dimensionless.values) == pytest.approx([0.02, 0.04])


def test_a_phase_diagram_refuses_physical_axes_before_the_work(tmp_path):
    result = runner.invoke(app, ["phase-diagram", "--store", str(tmp_path / "pd.zarr"),
                                 "--grid", "Q=3Pa:6Pa:2", "--grid", "eps=0.1,1", "--route",
                                 "eps0", "--out", str(tmp_path / "pd.png")])
    assert result.exit_code == 2 and "exactly Q and eps (the groups" in result.output
    assert not (tmp_path / "pd.zarr").exists()
