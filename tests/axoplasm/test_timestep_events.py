"""State decisions from sampled l(t), V(t) (criteria of neurogel.axoplasm.events)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.axoplasm.events import StateMonitor, geometric_limit
from neurogel.parameters import Dimensionless
from neurogel.results import State

P = Dimensionless(eps=1e-3)
DT = 250.0


def _feed(lengths, velocities):
    mon = StateMonitor(P, static_tol=1e-6, motile_tol=1e-4, interval=DT, collapse_length=1e-3)
    for k, (length, v) in enumerate(zip(lengths, velocities, strict=True)):
        decision = mon.add(k * DT, float(length), float(v))
        if decision is not None:
            return k, decision
    return None, None


def test_slow_exponential_approach_is_static_with_the_extrapolated_length():
    t = np.arange(2000) * DT
    rate = 5e-6                                          # 0.005 eps: far slower than 1/eps
    lengths = 1.44 + 1.2 * np.exp(-rate * t)
    k, d = _feed(lengths, -1.2 * rate * np.exp(-rate * t))
    assert d.state is State.STATIC
    assert abs(d.value - 1.44) < 1e-5 and abs(d.rate - rate) < 0.1 * rate
    assert lengths[k] - 1.44 > 1e-2                      # decided long before l stopped moving


@pytest.mark.parametrize("drift", [1e-9, 1e-6, -1e-7])
def test_slow_linear_drift_is_never_static(drift):
    t = np.arange(400) * DT
    k, d = _feed(2.0 + drift * t, np.full(t.size, drift))
    assert d is None or d.state is not State.STATIC


def test_exponential_shrinking_is_a_collapse_with_extrapolated_time():
    t = np.arange(200) * DT
    rate = 3e-5
    lengths = 0.05 * np.exp(-rate * t)
    k, d = _feed(lengths, -rate * lengths)
    assert d.state is State.COLLAPSE
    expected = math.log(0.05 / 1e-3) / rate
    assert abs(d.value - expected) < 0.01 * expected


def test_converging_velocity_is_motile_and_decaying_velocity_is_not():
    t = np.arange(400) * DT
    V = 0.005 * (1.0 - 0.3 * np.exp(-1e-4 * t))
    k, d = _feed(100.0 + np.cumsum(V) * DT, V)
    assert d.state is State.MOTILE and abs(d.value - 0.005) < 1e-6
    V = 0.005 * np.exp(-1e-4 * t)                        # a neurite growing to a static length
    k, d = _feed(100.0 + np.cumsum(V) * DT, V)
    assert d is None or d.state is State.STATIC


def test_geometric_limit_rejects_inconsistent_ratios():
    assert geometric_limit([0.0, 1.0, 1.5, 1.6], 1) is None          # ratios 0.5 then 0.2
    assert geometric_limit([0.0, 1.0, 2.0, 3.0], 1) is None          # no decay
    assert geometric_limit([0.0, 1.0], 1) is None


@pytest.mark.parametrize(("load", "static"), [(P.Qmu, False), (P.Qmu - 0.01, False),
                                              (P.Qmu + 1e-6, True), (math.nan, True)])
def test_no_static_state_on_the_collapse_side_of_Qmu(load, static):
    """`simulate --Q 0.03 --eps 1e-8` (Q = Qmu) decided static from a slow shrinking mode;
    the state rule (collapse for a load at rest <= Q_mu) now holds in the time solver too."""
    t = np.arange(2000) * DT
    lengths = 0.3 + 0.01 * np.exp(-5e-6 * t)
    mon = StateMonitor(P, static_tol=1e-6, motile_tol=1e-4, interval=DT,
                       collapse_length=1e-3, rest_load=load)
    decisions = [mon.add(k * DT, float(x), 0.0) for k, x in enumerate(lengths)]
    states = {d.state for d in decisions if d is not None}
    assert (State.STATIC in states) is static
    assert mon.static_possible is static


def test_a_run_at_Q_equal_Qmu_is_never_static():
    from neurogel.axoplasm import AxoplasmProblem, simulate
    from neurogel.axoplasm.timestep import default_budget, default_start

    p = Dimensionless(Q=0.03, Qmu=0.03, eps=1e-8)       # as `neurogel simulate` starts it
    l0, rho0 = default_start(p)
    r = simulate(AxoplasmProblem(p, l0=l0, t_end=default_budget(p), rho0=rho0))
    assert r.state in (State.COLLAPSE, State.UNDECIDED)
