"""Sobol' indices: the Ishigami function's known indices, exact zeros of the model, shrinking
intervals, and bad input."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.parameters import ParameterError
from neurogel.uq import groups
from neurogel.uq.sensitivity import ranking, sobol_indices, sobol_unit
from neurogel.uq.space import ParameterSpace

# Ishigami function, a = 7, b = 0.1: exact first-order and total indices.
ISHIGAMI_S1 = np.array([0.3139, 0.4424, 0.0])
ISHIGAMI_ST = np.array([0.5576, 0.4424, 0.2437])


def ishigami(U: np.ndarray) -> dict[str, np.ndarray]:
    x = -np.pi + 2 * np.pi * U
    y = np.sin(x[:, 0]) + 7 * np.sin(x[:, 1]) ** 2 + 0.1 * x[:, 2] ** 4 * np.sin(x[:, 0])
    return {"y": y, "flat": np.ones(len(U))}


def test_ishigami_indices_are_recovered_within_their_intervals():
    ds = sobol_unit(ishigami, ["x1", "x2", "x3"], 2048, outputs=["y"], seed=3)
    s1, st = ds.S1.sel(output="y").values, ds.ST.sel(output="y").values
    s1c, stc = ds.S1_conf.sel(output="y").values, ds.ST_conf.sel(output="y").values
    assert np.all(np.abs(s1 - ISHIGAMI_S1) <= np.maximum(2 * s1c, 0.02))
    assert np.all(np.abs(st - ISHIGAMI_ST) <= np.maximum(2 * stc, 0.02))


def test_intervals_shrink_with_the_base_sample():
    small = sobol_unit(ishigami, ["x1", "x2", "x3"], 256, outputs=["y"], seed=1)
    large = sobol_unit(ishigami, ["x1", "x2", "x3"], 4096, outputs=["y"], seed=1)
    ratio = large.ST_conf.values / small.ST_conf.values
    assert np.all(ratio < 0.45)  # ideal 1/4 for a 16-fold sample


def test_constant_output_is_flagged_not_divided_by_zero():
    ds = sobol_unit(ishigami, ["x1", "x2", "x3"], 64, outputs=["y", "flat"], seed=0)
    assert bool(ds.valid.sel(output="y")) and not bool(ds.valid.sel(output="flat"))
    assert np.all(np.isnan(ds.S1.sel(output="flat")))
    assert "flat: constant" in ds.attrs["messages"]


@pytest.mark.parametrize(("route", "invariance"), [("full", 1e-8), ("metamodel", 1e-12)])
def test_model_indices_have_the_exact_zeros_and_the_deciding_parameter(route, invariance):
    ds = sobol_indices(ParameterSpace.table_i(), 256, seed=2, route=route)
    assert ds.attrs["route"] == route
    # chi_cbar and E tau do not enter Q_gc - Q_mu; the physical velocity is invariant in E
    # (every load and vp scale as 1/E, the velocity scale as E): exactly in the closed
    # forms, to the solver tolerance (a variance share: its square) in the full model.
    assert ds.ST.sel(output="margin_mu", parameter="chi_cbar") == 0.0
    assert ds.ST.sel(output="margin_mu", parameter="E_tau") == 0.0
    assert abs(float(ds.ST.sel(output="velocity", parameter="E"))) < invariance
    # the friction decides the state boundaries at the Table I ranges
    for output in ("velocity", "margin_s", "margin_mu"):
        assert ranking(ds, output)[0][0] == "zeta_c"
    assert ds.attrs["n_evaluations"] == 256 * (5 + 2)


def test_seed_reproduces():
    space = ParameterSpace.table_i(["zeta_c", "chi_cbar"])
    a = sobol_indices(space, 32, seed=4)
    b = sobol_indices(space, 32, seed=4)
    np.testing.assert_array_equal(a.ST.values, b.ST.values)
    np.testing.assert_array_equal(a.ST_conf.values, b.ST_conf.values)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"n": 100}, "power of 2"),
    ({"n": 64, "outputs": ["length"]}, "valid outputs"),
    ({"n": 64, "level": 2.0}, "level"),
])
def test_bad_input(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        sobol_indices(ParameterSpace.table_i(["E"]), **kwargs)


def _quadrature_indices(space: ParameterSpace, n: int = 16) -> tuple[np.ndarray, np.ndarray]:
    """Exact S1 and ST of Q_gc - Q_mu by tensor Gauss-Legendre quadrature (d = 3)."""
    nodes, weights = np.polynomial.legendre.leggauss(n)
    u, w = (nodes + 1) / 2, weights / 2
    U = np.stack(np.meshgrid(u, u, u, indexing="ij"), axis=-1).reshape(-1, 3)
    g = groups.dimensionless_columns(space, space.from_unit(U))
    Y = (np.sqrt(g["a"]) * g["vp"] * np.tanh(g["gc_length_ratio"]) - g["Qmu"]).reshape(n, n, n)
    W = w[:, None, None] * w[None, :, None] * w[None, None, :]
    mean = np.sum(W * Y)
    var = np.sum(W * (Y - mean) ** 2)
    s1, st = np.empty(3), np.empty(3)
    for i in range(3):
        Yi = np.moveaxis(Y, i, 0)
        others = np.outer(w, w)
        cond_mean = np.einsum("ajk,jk->a", Yi, others)  # E[Y | X_i]
        s1[i] = np.sum(w * (cond_mean - mean) ** 2) / var
        m_i = np.einsum("ajk,a->jk", Yi, w)  # E[Y | X_~i]
        st[i] = np.sum(others * np.einsum("ajk,a->jk", (Yi - m_i) ** 2, w)) / var
    return s1, st


def test_model_indices_agree_with_quadrature():
    space = ParameterSpace.table_i(["E", "zeta_c", "L"])
    s1_exact, st_exact = _quadrature_indices(space)
    # Q_gc - Q_mu is the same by every route: the closed forms, asked for by name, suffice
    ds = sobol_indices(space, 1024, outputs=["margin_mu"], seed=5, route="metamodel")
    row = ds.sel(output="margin_mu")
    assert np.all(np.abs(row.S1.values - s1_exact) <= np.maximum(2 * row.S1_conf.values, 0.01))
    assert np.all(np.abs(row.ST.values - st_exact) <= np.maximum(2 * row.ST_conf.values, 0.01))
    assert st_exact[1] > 0.8 and st_exact[2] < 1e-3  # zeta_c decides, L barely enters
