"""The ESDIRK tableaus: order conditions, stiff accuracy, stability of both solutions."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.engine.tableaus import TABLEAUS, stability_function


@pytest.mark.parametrize("name", sorted(TABLEAUS))
def test_structure_and_order_conditions(name):
    tab = TABLEAUS[name]
    A, c = tab.A, tab.c
    b, b_hat = A[-1], tab.b_hat
    assert np.all(A[0] == 0.0) and np.allclose(np.triu(A, 1), 0.0)
    assert np.allclose(np.diag(A)[1:], tab.gamma)                     # one LU per step
    assert np.allclose(A.sum(axis=1), c) and c[-1] == pytest.approx(1.0)   # stiffly accurate
    conditions = [b.sum() - 1, b @ c - 0.5]
    if tab.order >= 3:
        conditions += [b @ c**2 - 1 / 3, b @ (A @ c) - 1 / 6]
    assert np.allclose(conditions, 0.0, atol=1e-14)
    assert np.allclose([b_hat.sum() - 1, b_hat @ c - 0.5], 0.0, atol=1e-14)
    # the embedded solution is of lower order: its next condition fails
    nxt = b_hat @ c**2 - 1 / 3
    if tab.order == 3:
        assert abs(nxt) > 1e-2
    else:                                    # TR-BDF2's companion is third order
        assert abs(nxt) < 1e-14 and abs(b_hat @ c**3 - 0.25) > 1e-3


@pytest.mark.parametrize("name", sorted(TABLEAUS))
def test_l_stable_and_a_stable_estimate(name):
    tab = TABLEAUS[name]
    y = np.logspace(-3, 6, 400)
    assert np.max(np.abs(stability_function(tab.A[-1], tab.A, 1j * y))) <= 1.0 + 1e-12
    far = [abs(stability_function(tab.A[-1], tab.A, -z)) for z in (1e4, 1e6)]
    assert far[1] < 1e-5 and far[1] < 0.02 * far[0]                    # L-stable: R ~ 1/z
    left = -np.logspace(-3, 6, 200)
    assert np.max(np.abs(stability_function(tab.A[-1], tab.A, left))) <= 1.0 + 1e-12
    if name == "esdirk3":
        r_hat = stability_function(tab.b_hat, tab.A, 1j * y)
        assert np.max(np.abs(r_hat)) <= 1.0 + 1e-12
        assert abs(stability_function(tab.b_hat, tab.A, -1e7)) == pytest.approx(0.283,
                                                                                 abs=1e-3)


def test_esdirk3_gamma_is_the_l_stability_root():
    g = TABLEAUS["esdirk3"].gamma
    assert 6 * g**3 - 18 * g**2 + 9 * g - 1 == pytest.approx(0.0, abs=1e-15)
    assert g == pytest.approx(0.4358665215084590, abs=1e-15)
