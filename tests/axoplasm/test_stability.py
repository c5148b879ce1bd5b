"""Linear stability of static states, checked against time-dependent runs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from neurogel.axoplasm import AxoplasmProblem, simulate, solve_static, stalling_threshold
from neurogel.axoplasm.stability import FreeBoundarySystem, static_stability
from neurogel.parameters import Dimensionless
from neurogel.results import Status


@pytest.mark.parametrize("eps,Q", [(1e-3, 0.035), (1e-2, 0.045), (1.0, 0.05), (30.0, 0.04)])
def test_static_states_are_linearly_stable(eps, Q):
    r = static_stability(Dimensionless(eps=eps, Q=Q), n=32)
    assert r.success and r.stable
    assert np.all(r.eigenvalues.real < 0)
    assert r.leading_eigenvalue.imag == 0.0 and r.leading_rate > 0
    assert r.leading_mode[-1] == 1.0  # the slow mode moves the tip


def test_leading_eigenvalue_converges_with_the_mesh():
    p = Dimensionless(eps=1e-2, Q=0.05)
    rates = [static_stability(p, n=n).leading_rate for n in (20, 32, 48)]
    assert rates[1] == pytest.approx(rates[2], rel=1e-7)
    assert rates[0] == pytest.approx(rates[2], rel=1e-5)


def test_equilibrium_of_the_semi_discrete_system_is_the_static_state():
    p = Dimensionless(eps=0.1, Q=0.045)
    assert static_stability(p, n=40).length == pytest.approx(solve_static(p).length, rel=1e-8)


def test_slow_mode_rate_is_proportional_to_eps_at_small_eps():
    p = Dimensionless(Q=0.045)
    r3, r4 = (static_stability(p.replace(eps=e), n=32).leading_rate for e in (1e-3, 1e-4))
    assert r3 / r4 == pytest.approx(10.0, rel=0.01)


def test_slow_mode_rate_vanishes_at_the_stalling_threshold():
    p = Dimensionless(eps=0.1)
    Q_s = stalling_threshold(p).Q_s
    rates = [static_stability(p.replace(Q=Q_s - d), n=40).leading_rate
             for d in (1e-2, 1e-3, 1e-4)]
    assert rates[0] > rates[1] > rates[2] > 0
    assert rates[2] < 0.2 * rates[0]


def _three_point_rates(t: np.ndarray, length: np.ndarray) -> np.ndarray:
    """Decay rates of l(t) from successive differences at equal spacing (no l_inf needed)."""
    d = np.diff(length)
    return -np.log(np.abs(d[1:] / d[:-1])) / np.diff(t)[1:]


def test_leading_rate_matches_own_nonlinear_integration():
    p = Dimensionless(eps=1.0, Q=0.045)
    s = solve_static(p, n=24)
    r = static_stability(p, solution=s)
    system = FreeBoundarySystem(p, s.mesh)
    d0 = system.state_of(s)
    d0[-1] += 0.01  # tip moved by 1 %, fields kept in y
    t = np.linspace(0.0, 8.0 / r.leading_rate, 17)
    sol = solve_ivp(lambda _t, d: system.rhs(d), (0.0, t[-1]), d0, method="BDF",
                    t_eval=t, jac=lambda _t, d: system.jacobian(d), rtol=1e-10, atol=1e-12)
    assert sol.success
    rates = _three_point_rates(sol.t, np.exp(sol.y[-1]))
    assert np.median(rates[4:]) == pytest.approx(r.leading_rate, rel=1e-3)


@pytest.mark.slow
def test_leading_rate_matches_the_time_dependent_solver():
    p = Dimensionless(eps=1.0, Q=0.045)
    s = solve_static(p)
    r = static_stability(p, solution=s)
    t = np.linspace(0.0, 12.0 / r.leading_rate, 41)
    run = simulate(AxoplasmProblem(p, l0=1.02 * s.length, t_end=float(t[-1])), n_cells=100,
                   decide=False, save_times=t, rtol=1e-8, atol=1e-10)
    ds = run.to_xarray()
    rates = _three_point_rates(ds["time"].values, ds["length"].values)
    assert np.median(rates[5:30]) == pytest.approx(r.leading_rate, rel=3e-3)
    assert run.length == pytest.approx(s.length, rel=1e-3)


def test_failures_are_passed_on_and_inputs_checked():
    p = Dimensionless(eps=1.0)
    Q_s = stalling_threshold(p).Q_s
    r = static_stability(p.replace(Q=Q_s + 0.01), n=24)
    assert r.status is Status.NO_SOLUTION and not r.stable and math.isnan(r.leading_rate)
    s = solve_static(p.replace(Q=0.04), n=24)
    with pytest.raises(ValueError, match="solution"):
        static_stability(p.replace(Q=0.045), solution=s)
