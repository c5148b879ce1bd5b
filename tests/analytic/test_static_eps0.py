"""Static states for eps -> 0 (Eq. eq_integ_length) against a direct collocation solution."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from neurogel import Dimensionless, Status
from neurogel.analytic import static_eps0


def direct_eps0_static(p: Dimensionless, l_guess: float):
    """Solve the eps -> 0 static problem directly, with the length as an unknown parameter.

    Unknowns on s = x / l in [0, 1]: v, v' (in x), rho and the cumulative mass M = int rho ds.
    Zero microtubule flux gives rho' = rho v / (1 - w); Eq. static_syst_1 gives v'';
    boundary conditions v(0) = 0, M(0) = 0, v'(l) = Q - Qc, rho(l) = e^{Qmu - Q}, M(1) = 1.
    """
    w, a = p.w, p.a

    def rhs(_s, y, par):
        ell = par[0]
        v, dv, rho, _m = y
        drho = rho * v / (1.0 - w)
        return np.vstack([ell * dv, ell * (a * v + (1.0 - w) * drho / rho) / w, ell * drho, rho])

    def bc(ya, yb, par):
        return np.array([ya[0], ya[3], yb[1] - (p.Q - p.Qc), yb[2] - p.tip_density, yb[3] - 1.0])

    # a crude start: the tip density everywhere and a linear velocity; the length is off by 20%
    s = np.linspace(0, 1, 400)
    dq = p.Q - p.Qc
    guess = np.vstack([dq * l_guess * s**2, 2 * dq * s, np.full_like(s, p.tip_density), s])
    sol = solve_bvp(rhs, bc, s, guess, p=[l_guess], tol=1e-9, max_nodes=100000)
    assert sol.success, sol.message
    return sol


@pytest.mark.parametrize("frac", [0.1, 0.5, 0.9])
@pytest.mark.parametrize(("w", "a"), [(0.1, 0.1), (0.5, 1.0), (0.3, 5.0)])
def test_integral_equation_matches_direct_solution(frac, w, a):
    base = Dimensionless(w=w, a=a, Qc=0.3, Qmu=0.03)
    qs0 = static_eps0.threshold(base)
    p = base.replace(Q=base.Qmu + frac * (qs0 - base.Qmu))
    r = static_eps0.static_length(p)
    assert r.success and abs(r.residual) < 1e-12
    sol = direct_eps0_static(p, r.length * 1.2)
    assert sol.p[0] == pytest.approx(r.length, rel=1e-6)
    # profiles: velocity, density and stress of Sec. II.F
    s = np.linspace(0, 1, 25)
    x = s * r.length
    np.testing.assert_allclose(static_eps0.velocity(x, r.length, p), sol.sol(s)[0], atol=1e-7)
    np.testing.assert_allclose(static_eps0.density(x, r.length, p), sol.sol(s)[2], rtol=1e-7)


def test_stress_satisfies_its_definition():
    p = Dimensionless(Q=0.04)
    ell = 3.0
    x = np.linspace(0, ell, 2001)
    sig = static_eps0.stress(x, ell, p)
    assert sig[-1] == pytest.approx(p.Q, abs=1e-15)  # sigma(l) = Q (printed formula gives 0)
    # sigma' = a v
    dsig = np.gradient(sig, x)
    np.testing.assert_allclose(dsig[1:-1], p.a * static_eps0.velocity(x, ell, p)[1:-1],
                               atol=1e-6)


def test_length_monotone_from_zero_to_infinity_over_static_range():
    base = Dimensionless(Qc=0.3, Qmu=0.03)
    qs0 = static_eps0.threshold(base)
    fracs = [1e-6, 1e-3, 0.1, 0.5, 0.9, 0.999, 1 - 1e-7]
    lengths = [static_eps0.static_length(base.replace(Q=0.03 + f * (qs0 - 0.03))).length
               for f in fracs]
    assert all(np.isfinite(lengths))
    assert np.all(np.diff(lengths) > 0)
    assert lengths[0] < 1e-2 and lengths[-1] > 1e4


def test_threshold_is_where_the_length_diverges():
    # near Qs0 the residual at large l is of order (Qs0 - Q): the root moves off to infinity
    base = Dimensionless(w=0.2, a=0.5, Qc=1.0, Qmu=0.0)
    qs0 = static_eps0.threshold(base)
    assert qs0 == pytest.approx(static_eps0.f0(0.2, 0.5) / (1 + static_eps0.f0(0.2, 0.5)))
    ls = [static_eps0.static_length(base.replace(Q=qs0 - d)).length for d in (1e-3, 1e-4, 1e-5)]
    # l ~ 1/(Qs0 - Q) as Q -> Qs0 (the mass deficit J stays bounded)
    assert ls[1] / ls[0] == pytest.approx(10.0, rel=0.05)
    assert ls[2] / ls[1] == pytest.approx(10.0, rel=0.01)


@pytest.mark.parametrize("Q", [0.03, 0.0, 0.06, 1.0])
def test_no_static_state_outside_range_reports_status(Q):
    r = static_eps0.static_length(Dimensionless(Q=Q))
    assert not r.success and r.status is Status.NO_SOLUTION and math.isnan(r.length)
    assert "strictly between Qmu = 0.03 and Qs0 = 0.0547706" in r.message


def test_shift_invariance():
    p = Dimensionless(Q=0.045, Qc=0.3, Qmu=0.03)
    q = p.replace(Q=p.Q + 0.7, Qc=p.Qc + 0.7, Qmu=p.Qmu + 0.7)
    assert static_eps0.static_length(p).length == pytest.approx(
        static_eps0.static_length(q).length, rel=1e-10)


@pytest.mark.parametrize("w", [0.99, 0.999, 0.9999])
def test_length_near_w_1_matches_the_direct_solution(w):
    """At w -> 1 the mean density 1 - J/l cancelled to a non-positive number and
    `static --Q 0.1 --w 0.999` failed with a math domain error; the length now agrees with
    the direct collocation solution."""
    p = Dimensionless(w=w, Q=0.1)
    r = static_eps0.static_length(p)
    assert r.success and abs(r.residual) < 1e-10
    sol = direct_eps0_static(p, r.length * 1.2)
    assert sol.p[0] == pytest.approx(r.length, rel=1e-6)


def test_the_log_mean_density_is_finite_up_to_w_1():
    for w in (0.999, 1 - 1e-6, 1 - 1e-9):
        p = Dimensionless(w=w, Q=0.1)
        for ell in (1e-6, 1e-3, 1.0, 1e3):
            assert math.isfinite(static_eps0.mass_residual(ell, p))
