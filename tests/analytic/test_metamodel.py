"""Meta-model (Sec. II.H), growth cone (Sec. III) and whole neurite (Sec. IV.A)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_bvp
from scipy.optimize import brentq

from neurogel import Dimensionless, State
from neurogel.analytic import growth_cone, metamodel, neurite, static_eps0
from neurogel.results import classify


def _phases_front_velocity(p: Dimensionless, length: float) -> float:
    """Front velocity from solving Eqs. contra_phase and expan_phase numerically."""
    z, e = metamodel.zeta_eff(p.a), metamodel.eta_eff(p.eps)
    x = np.linspace(0, length, 200)
    # contractile phase: v_c'' = zeta v_c, v_c(0) = 0, v_c'(l) = Q - Qc
    c = solve_bvp(lambda _x, y: np.vstack([y[1], z * y[0]]),
                  lambda ya, yb: np.array([ya[0], yb[1] - (p.Q - p.Qc)]),
                  x, np.zeros((2, x.size)), tol=1e-8, max_nodes=50000)
    # growing phase: eta v_mu'' = v_mu, v_mu(0) = 0, eta v_mu'(l) = Q - Qmu
    g = solve_bvp(lambda _x, y: np.vstack([y[1], y[0] / e]),
                  lambda ya, yb: np.array([ya[0], e * yb[1] - (p.Q - p.Qmu)]),
                  x, np.zeros((2, x.size)), tol=1e-8, max_nodes=50000)
    assert c.success and g.success
    return p.w * c.sol(length)[0] + (1 - p.w) * g.sol(length)[0]


@pytest.mark.parametrize("length", [0.3, 2.0, 8.0])
def test_corrected_front_law_matches_phase_equations(length):
    p = Dimensionless(eps=0.5, Q=0.06)
    numeric = _phases_front_velocity(p, length)
    assert metamodel.front_velocity(length, p, localised=False) == pytest.approx(numeric, rel=1e-6)
    # the printed Eq. simplified_front (no 1/sqrt(zeta_eff)) does not
    z = math.sqrt(metamodel.zeta_eff(p.a))
    printed = (p.w * (p.Q - p.Qc) * math.tanh(z * length)
               + (1 - p.w) * (p.Q - p.Qmu) * math.tanh(length / math.sqrt(metamodel.eta_eff(p.eps)))
               / math.sqrt(metamodel.eta_eff(p.eps)))
    assert abs(printed - numeric) > 1e-3 * abs(numeric)


@pytest.mark.parametrize("eps", [1e-3, 1.0, 10.0])
@pytest.mark.parametrize("frac", [0.2, 0.6, 0.95])
def test_static_length_is_long_time_limit_of_front_ode(eps, frac):
    base = Dimensionless(eps=eps)
    qs = metamodel.threshold(base)
    p = base.replace(Q=base.Qmu + frac * (qs - base.Qmu))
    expected = metamodel.static_length(p)
    traj = metamodel.integrate_front(p, l0=0.5 * expected + 0.1, t_end=4e4)
    assert traj.state is State.STATIC
    assert traj.length[-1] == pytest.approx(expected, rel=1e-8)
    assert metamodel.front_velocity(expected, p) == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("eps", [1e-3, 1.0])
def test_velocity_is_long_time_limit_of_front_ode(eps):
    base = Dimensionless(eps=eps)
    p = base.replace(Q=metamodel.threshold(base) + 0.05)
    traj = metamodel.integrate_front(p, l0=1.0, t_end=200.0, n_save=2001)
    assert traj.state is State.MOTILE
    assert traj.velocity == pytest.approx(metamodel.motile_velocity(p), rel=1e-7)


def test_front_ode_collapse_for_load_below_qmu():
    traj = metamodel.integrate_front(Dimensionless(Q=0.0), l0=2.0, t_end=1e3)
    assert traj.state is State.COLLAPSE and traj.length[-1] == 0.0


def test_meta_threshold_limits():
    base = Dimensionless()
    # n = 2 recovers Qs0 of Eq. eq_thresh_static as eps -> 0
    assert metamodel.threshold(base.replace(eps=1e-12)) == pytest.approx(
        static_eps0.threshold(base), rel=1e-10)
    # and Q_s -> Qmu as eps -> infinity
    assert metamodel.threshold(base.replace(eps=1e40)) == pytest.approx(base.Qmu, abs=1e-4)
    assert metamodel.static_length(base.replace(Q=0.0)) == 0.0
    assert metamodel.static_length(base.replace(Q=0.2)) == math.inf


def test_growth_cone_velocity_from_its_boundary_value_problem():
    """Solve Eq. stress_gc with Eq. bc_gc and the fixed-length constraint numerically."""
    p = Dimensionless(a=0.1, vp=0.14, gc_length_ratio=1.3)
    Q = 0.02
    lc = 1.0 / math.sqrt(p.a)  # l_c in units of sqrt(eta/zeta_mu)
    L = 2 * p.gc_length_ratio * lc
    x = np.linspace(0.0, L, 200)

    def velocities(C):
        sol = solve_bvp(lambda _x, y: np.vstack([y[1], (y[0] - C) / lc**2]),
                        lambda ya, yb: np.array([ya[0] - Q, yb[0]]),
                        x, np.zeros((2, x.size)), tol=1e-8, max_nodes=50000)
        assert sol.success
        v = sol.sol(x)[1] / p.a  # sigma' = a v
        return v[0], v[-1]

    # the pressure adjusts so that rear and front move together: v(rear) = v(front) + vp
    C = brentq(lambda c: velocities(c)[0] - velocities(c)[1] - p.vp, -10, 10, xtol=1e-13)
    assert growth_cone.velocity(p, Q) == pytest.approx(velocities(C)[0], rel=1e-6)
    assert growth_cone.velocity(p, growth_cone.stall_load(p)) == pytest.approx(0.0, abs=1e-15)
    assert growth_cone.stall_load(Dimensionless(a=0.1, vp=0.14, gc_length_ratio=math.inf)) == (
        pytest.approx(math.sqrt(0.1) * 0.14))


@pytest.mark.parametrize("Qmu", [-0.05, -0.02, 0.0])
def test_coupled_velocity_solves_stress_continuity(Qmu):
    p = Dimensionless(Qmu=Qmu)
    res = neurite.neurite_state_metamodel(p)
    assert res.state is State.MOTILE
    Q = brentq(lambda q: growth_cone.velocity(p, q) - metamodel.motile_velocity(p.replace(Q=q)),
               res.Q_s, res.Q_gc, xtol=1e-15)
    assert res.Q_tip == pytest.approx(Q, rel=1e-10)
    assert res.velocity == pytest.approx(growth_cone.velocity(p, Q), rel=1e-10)
    # the printed Eq. velocity_total_neurite (slope K in place of 1/K) disagrees
    K = metamodel.axoplasm_slope(p)
    printed = (res.Q_gc - res.Q_s) / (2 * math.sqrt(p.a) + K)
    assert abs(printed - res.velocity) > 1e-3 * res.velocity


def test_neurite_states_in_each_regime():
    assert neurite.neurite_state_metamodel(Dimensionless(vp=0.05)).state is State.COLLAPSE
    static = neurite.neurite_state_metamodel(Dimensionless())
    assert static.state is State.STATIC and static.Q_tip == static.Q_gc
    assert static.length == pytest.approx(
        metamodel.static_length(Dimensionless(Q=static.Q_gc)), rel=1e-14)
    motile = neurite.neurite_state_metamodel(Dimensionless(vp=0.5))
    assert motile.state is State.MOTILE and motile.velocity > 0
    assert classify(0.0, 1.0, -1.0) is State.COLLAPSE
    assert motile.to_dict()["length"] == float("inf")
