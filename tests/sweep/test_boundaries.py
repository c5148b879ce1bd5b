"""Direct phase boundaries, the boundary read off a classified grid, and the m fit."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.analytic import metamodel, static_eps0
from neurogel.parameters import Dimensionless
from neurogel.results import Status
from neurogel.sweep import Grid, open_dataset, parse_axis, run_sweep
from neurogel.sweep.boundaries import (
    fit_exponent,
    grid_boundary,
    inconsistent_cells,
    stalling_boundary,
)

BASE = Dimensionless(w=0.1, a=0.1, Qc=0.3, Qmu=0.0)


def test_closed_form_boundaries():
    eps = np.array([10.0, 1e-3, 1.0])
    meta = stalling_boundary(BASE, eps, "metamodel")
    for e, q in zip(eps, meta["Q_s"].values, strict=True):
        assert q == metamodel.threshold(BASE.replace(eps=float(e)))
    assert float(meta["Q_mu"]) == 0.0 and (meta["status"] == 0).all()
    flat = stalling_boundary(BASE, eps, "eps0")
    np.testing.assert_allclose(flat["Q_s"].values, static_eps0.threshold(BASE))


@pytest.mark.parametrize("eps", [[], [1.0, -1.0], [[1.0]], [np.nan]])
def test_boundary_rejects_bad_eps(eps):
    with pytest.raises(ValueError, match="positive values"):
        stalling_boundary(BASE, eps, "metamodel")


@pytest.mark.parametrize("method", ["metamodel", "eps0"])
def test_classified_grid_agrees_with_direct_boundary(tmp_path, method):
    g = Grid(BASE, (parse_axis("Q=-0.02:0.06:21"), parse_axis("eps=1e-3:10:5:log")))
    run_sweep(g, method, tmp_path / "m.zarr", workers=1)
    ds = open_dataset(tmp_path / "m.zarr").load()
    assert inconsistent_cells(ds) == 0
    gb = grid_boundary(ds)
    direct = stalling_boundary(BASE, ds["eps"].values, method)
    assert ((direct.Q_s >= gb.Q_s_lower) & (direct.Q_s <= gb.Q_s_upper)).all()
    assert float((gb.Q_s_upper - gb.Q_s_lower).max()) == pytest.approx(0.004, rel=1e-6)
    assert int(gb.n_failed.sum()) == 0


def test_inconsistent_cell_is_counted(tmp_path):
    g = Grid(BASE, (parse_axis("Q=-0.02:0.06:9"), parse_axis("eps=1e-3,1")))
    run_sweep(g, "metamodel", tmp_path / "m.zarr", workers=1)
    ds = open_dataset(tmp_path / "m.zarr").load()
    ds["state"] = ds["state"].astype(object)
    ds["state"][-1, 0] = "static"
    assert inconsistent_cells(ds) == 1


@pytest.mark.parametrize("m", [0.1, 0.2, 0.45])
def test_fit_recovers_the_exponent_of_synthetic_data(m, rng):
    eps = np.logspace(-3, 1, 12)
    Q = np.array([metamodel.threshold(BASE.replace(eps=float(e)), m=m) for e in eps])
    fit = fit_exponent(BASE, eps, Q)
    assert fit.status is Status.SUCCESS and fit.m == pytest.approx(m, abs=1e-6)
    noisy = fit_exponent(BASE, eps, Q + 1e-5 * rng.standard_normal(Q.size))
    assert noisy.m == pytest.approx(m, abs=0.02) and noisy.rms < 2e-5


def test_fit_needs_two_points():
    fit = fit_exponent(BASE, [1.0, 2.0], [0.02, np.nan])
    assert fit.status is Status.NO_SOLUTION and np.isnan(fit.m)
    with pytest.raises(ValueError, match="same shape"):
        fit_exponent(BASE, [1.0, 2.0], [0.02])
