"""Time-dependent solver: balances, integrators, orders, reductions and failure statuses."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel import axoplasm
from neurogel.analytic import fluid
from neurogel.motors import MotorParameters, MotorProblem, simulate
from neurogel.motors.discrete_steady import discrete_static
from neurogel.motors.steady import static_state
from neurogel.parameters import Dimensionless, ParameterError
from neurogel.results import State, Status

P = Dimensionless(eps=1.0, Q=0.05)
Q_SHIFT = P.Qmu - P.Q


def _problem(motors: MotorParameters, **kw) -> MotorProblem:
    args = dict(l0=1.0, t_end=1.0, n_cells=16, t_eval=(0.0, 0.5, 1.0),
                rho0=lambda x: np.exp(Q_SHIFT * x**2),
                c0=lambda x: 1.0 + 0.1 * (1.0 + np.cos(np.pi * x)))
    args.update(kw)
    return MotorProblem(kw.pop("params", P), motors, **args)


def test_balances_hold_to_round_off():
    r = simulate(_problem(MotorParameters(D=0.1, tau_c=1.0, c_tip=0.7), t_end=2.0,
                          c0=lambda x: 0.7 + 0.3 * (1.0 - x**2)))
    assert r.success and r.status is Status.MAX_TIME and r.state is State.UNDECIDED
    assert r.mt_balance_error < 1e-13
    assert r.motor_balance_error < 1e-12
    assert r.stats["steps"] < 300 and r.stats["jacobians"] < 10


def test_two_time_integrators_agree():
    """The engine's two tableaus (third-order ESDIRK and TR-BDF2) on the motor model."""
    pb = _problem(MotorParameters(D=0.1, tau_c=1.0, c_tip=0.7), rtol=1e-6, atol=1e-9,
                  t_end=0.5, t_eval=(0.0, 0.25, 0.5), c0=lambda x: 0.7 + 0.3 * (1.0 - x**2))
    a, b = simulate(pb), simulate(pb, method="trbdf2")
    np.testing.assert_allclose(a.t, b.t)
    np.testing.assert_allclose(a.length, b.length, rtol=1e-5)
    np.testing.assert_allclose(a.c, b.c, atol=1e-4)


@pytest.mark.parametrize(("method", "order"), [("trbdf2", 2), ("esdirk3", 3)])
def test_design_order_in_time(method, order):
    """Fixed steps of the engine's tableaus on the motor model: orders 2 and 3."""
    base = _problem(MotorParameters(D=0.1, tau_c=1.0), t_end=0.4, t_eval=(0.0, 0.4))
    ls = [simulate(base.replace(fixed_step=dt), method=method).length[-1]
          for dt in (0.1, 0.05, 0.025)]
    d = np.abs(np.diff(ls))
    assert order - 0.3 < math.log2(d[0] / d[1]) < order + 0.4


def test_reduction_to_homogeneous_motors_at_first_order():
    """D -> inf and tau_c -> 0 (c_tip = 1) converge to the c = c_bar model like 1/D, tau_c."""
    base = _problem(MotorParameters(D=math.inf), fixed_step=0.02, t_eval=(0.0, 1.0))
    ref = simulate(base).length[-1]
    gap = lambda m: abs(simulate(base.replace(motors=m)).length[-1] - ref)  # noqa: E731
    d_rate = math.log10(gap(MotorParameters(D=10.0)) / gap(MotorParameters(D=100.0)))
    t_rate = math.log10(gap(MotorParameters(D=0.1, tau_c=0.01))
                        / gap(MotorParameters(D=0.1, tau_c=0.001)))
    assert 0.85 < d_rate < 1.15
    assert 0.85 < t_rate < 1.15


def test_homogeneous_motors_agree_with_the_axoplasm_solver():
    """c = c_bar is the axoplasm's model on the same engine (its own controller here, with
    state checks and regrids; tests/motors/test_engine.py compares step for step)."""
    pb = MotorProblem(P, MotorParameters(D=math.inf), l0=1.0, t_end=2.0, n_cells=40,
                      t_eval=(0.0, 2.0))
    mine = simulate(pb).length[-1]
    other = axoplasm.simulate(axoplasm.AxoplasmProblem(P, l0=1.0, t_end=2.0), n_cells=40,
                              uniform=True, decide=False, save_times=[0.0, 2.0])
    assert other.success
    assert mine == pytest.approx(float(other.to_xarray().length.values[-1]), rel=3e-4)


def test_fluid_limit_w_to_one():
    """w -> 1: sinh(sqrt(a) l) = sinh(sqrt(a) l0) exp((Q - Qc) t) (analytic.fluid).

    The microtubule layer at the tip does not vanish with 1 - w unless the density stays at
    its tip value, hence Q = Qmu and a fast turnover; the agreement is then within 0.5 %.
    """
    p = Dimensionless(w=0.999, a=0.1, eps=50.0, Q=0.5, Qc=0.3, Qmu=0.5)
    pb = MotorProblem(p, MotorParameters(D=math.inf), l0=2.0, t_end=2.0, n_cells=32,
                      t_eval=(0.0, 2.0))
    exact = float(fluid.length(2.0, 2.0, p.a, p.Q, p.Qc))
    assert simulate(pb).length[-1] == pytest.approx(exact, rel=5e-3)


def test_discrete_static_state_is_a_fixed_point_and_attracts():
    """The Newton static state of the scheme is steady under the time-stepper, and a
    perturbed length relaxes towards it."""
    p, m = Dimensionless(eps=0.5, Q=0.04), MotorParameters(D=1.0, tau_c=1.0, c_tip=0.8)
    disc = discrete_static(p, m, 20, static_state(p, m))
    y = (np.arange(20) + 0.5) / 20
    start = dict(n_cells=20, rho0=lambda x: np.interp(x / disc.length, y, disc.rho),
                 c0=lambda x: np.interp(x / disc.length, y, disc.c), t_eval=(0.0, 5.0, 10.0))
    still = simulate(MotorProblem(p, m, l0=disc.length, t_end=10.0, static_tol=0.0,
                                  **start))
    assert np.max(np.abs(still.length - disc.length)) < 1e-8 * disc.length
    assert np.max(np.abs(still.ldot)) < 1e-8
    assert still.stats["steps"] < 60
    moved = simulate(MotorProblem(p, m, l0=1.05 * disc.length, t_end=10.0, **start))
    gaps = np.abs(moved.length - disc.length)
    assert gaps[2] < gaps[1] < gaps[0]


def test_collapse_event_and_failure_statuses():
    p = Dimensionless(w=0.5, a=1.0, eps=1.0, Q=-0.5)
    r = simulate(MotorProblem(p, MotorParameters(), l0=1.0, t_end=200.0, n_cells=12,
                              collapse_length=0.5))
    assert r.status is Status.EVENT and r.state is State.COLLAPSE and r.length[-1] < 0.5
    short = simulate(_problem(MotorParameters(), max_steps=3))
    assert short.status is Status.MAX_ITERATIONS and not short.success
    assert "3 steps" in short.message and short.state is State.FAILED
    with pytest.raises(ParameterError, match="method"):
        simulate(_problem(MotorParameters()), method="euler")
    blocked = simulate(_problem(MotorParameters(), fixed_step=50.0, t_end=100.0,
                                t_eval=(0.0, 100.0), collapse_length=0.0))
    assert not blocked.success and blocked.state is State.FAILED and "t = " in blocked.message


def test_dataset_carries_fields_and_provenance():
    r = simulate(_problem(MotorParameters(D=0.1)))
    ds = r.to_xarray()
    assert ds.rho.shape == (3, 16) and ds.v.shape == (3, 17)
    assert ds.attrs["motor_D"] == 0.1 and ds.attrs["status"] == int(r.status)
    assert "neurogel_version" in ds.attrs
    np.testing.assert_allclose(ds.v.values[:, 0], 0.0)
