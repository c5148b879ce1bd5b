"""The w -> 1 and w -> 0 limits against independent numerical solutions."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_bvp, solve_ivp

from neurogel.analytic import fluid, solid


@pytest.mark.parametrize(("Q", "l0"), [(0.5, 1.0), (0.1, 3.0), (0.35, 0.2)])
def test_fluid_length_matches_tip_ode(Q, l0):
    a, Qc = 0.1, 0.3
    t = np.linspace(0.0, 40.0, 41)
    sol = solve_ivp(lambda _t, y: fluid.tip_velocity(y, a, Q, Qc), (0, 40), [l0],
                    t_eval=t, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(fluid.length(t, l0, a, Q, Qc), sol.y[0], rtol=1e-8)


def test_fluid_length_large_times_without_overflow():
    out = fluid.length(np.array([1e4]), 1.0, 0.1, 0.5, 0.3)
    assert np.isfinite(out).all()
    # long-time velocity (Q - Qc)/sqrt(a)
    v = (fluid.length(1e4 + 1.0, 1.0, 0.1, 0.5, 0.3) - out[0])
    assert float(v) == pytest.approx(fluid.limiting_velocity(0.1, 0.5, 0.3), rel=1e-10)


def test_fluid_velocity_field_solves_bvp():
    a, Q, Qc, ell = 0.2, 0.6, 0.3, 4.0
    x = np.linspace(0, ell, 50)
    bvp = solve_bvp(lambda _x, y: np.vstack([y[1], a * y[0]]),
                    lambda ya, yb: np.array([ya[0], yb[1] - (Q - Qc)]),
                    x, np.zeros((2, x.size)), tol=1e-10)
    assert bvp.success
    np.testing.assert_allclose(fluid.velocity(x, ell, a, Q, Qc), bvp.sol(x)[0], atol=1e-8)


def _numerical_wave(a: float, eps: float, Q: float, Qmu: float, depth: float):
    """Travelling wave of the w = 0 problem by collocation, V as an unknown parameter."""
    D = 1.0 + 1.0 / a
    rho_tip = np.exp(Qmu - Q)
    y = np.linspace(-depth, 0.0, 400)

    def rhs(_y, u, par):
        V = par[0]
        return np.vstack([u[1], (-V * u[1] - eps * (1.0 - u[0])) / D])

    def bc(ua, ub, par):
        V = par[0]
        return np.array([ua[1], ub[0] - rho_tip, V + D * ub[1] / ub[0]])

    guess = np.vstack([np.ones_like(y), np.zeros_like(y)])
    sol = solve_bvp(rhs, bc, y, guess, p=[0.0], tol=1e-9, max_nodes=100000)
    assert sol.success, sol.message
    return sol


@pytest.mark.parametrize("Q", [0.0, 0.03, 0.08, 0.2])
def test_solid_wave_velocity_and_profile(Q):
    a, eps, Qmu = 0.1, 1e-3, 0.03
    ell = solid.layer_length(a, eps, Q, Qmu)
    sol = _numerical_wave(a, eps, Q, Qmu, depth=30 * ell)
    assert sol.p[0] == pytest.approx(solid.tip_velocity(a, eps, Q, Qmu), rel=1e-5, abs=1e-10)
    y = np.linspace(-5 * ell, 0, 30)
    np.testing.assert_allclose(solid.density(y, a, eps, Q, Qmu), sol.sol(y)[0], rtol=1e-6)
    # microtubule velocity v_mu = -(1 + 1/a) rho'/rho (the printed middle expression has + sign)
    u = sol.sol(y)
    v_mu = -(1 + 1 / a) * u[1] / u[0]
    np.testing.assert_allclose(solid.microtubule_velocity(y, a, eps, Q, Qmu), v_mu,
                               rtol=1e-4, atol=1e-9)
    assert solid.microtubule_velocity(0.0, a, eps, Q, Qmu) == pytest.approx(
        solid.tip_velocity(a, eps, Q, Qmu), rel=1e-12, abs=1e-15)


def test_solid_signs():
    assert solid.tip_velocity(0.1, 1e-3, 0.0, 0.03) < 0  # Q < Qmu: collapse
    assert solid.tip_velocity(0.1, 1e-3, 0.1, 0.03) > 0
    assert solid.driving_force(0.03, 0.03) == 0.0
