"""Motile decisions of the time-dependent solver against the travelling waves (steady solver).

At slow points (near ``Q_s``, small ``eps``) the velocity approaches the wave velocity over
the tail length of the density as ``l`` grows; a motile state must be reported only with its
velocity within the reported error, and "undecided" is acceptable only close to ``Q_s``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.axoplasm import classify_by_simulation
from neurogel.axoplasm.events import StateMonitor, tail_length
from neurogel.axoplasm.waves import solve_travelling_wave, stalling_threshold
from neurogel.neurite.dynamics import simulate_neurite
from neurogel.parameters import Dimensionless
from neurogel.results import State

SLOW = Dimensionless(eps=1e-3, Qc=0.1)          # paper defaults otherwise


def _check(res, V_wave: float, near_threshold: bool) -> None:
    assert res.success
    if res.state is State.UNDECIDED:
        assert near_threshold, res.message
        return
    assert res.state is State.MOTILE, res.message
    assert abs(res.velocity - V_wave) <= res.error, (res.velocity, V_wave, res.error)
    assert res.error <= 2e-3 * res.velocity            # time and mesh: a useful estimate


@pytest.mark.parametrize("p, dQ", [(SLOW, 0.001), (SLOW, 0.005), (SLOW, 0.02),
                                   (Dimensionless(eps=1e-3), 0.01),
                                   (Dimensionless(eps=1e-2), 0.01)])
def test_motile_velocity_within_reported_error(p, dQ):
    pq = p.replace(Q=stalling_threshold(p).Q_s + dQ)
    V_wave = solve_travelling_wave(pq).velocity
    _check(classify_by_simulation(pq), V_wave, near_threshold=dQ <= 0.002)


def test_coupled_growth_cone_velocity_within_reported_error():
    """eps = 1e-3, Qc = 0.1: the coupled neurite moves at V_gc(Q) = V_wave(Q)."""
    from scipy.optimize import brentq

    from neurogel.analytic import growth_cone

    q_s = stalling_threshold(SLOW).Q_s
    assert SLOW.Q_gc > q_s

    def gap(Q: float) -> float:
        return growth_cone.velocity(SLOW, Q) - solve_travelling_wave(SLOW.replace(Q=Q)).velocity

    Q = brentq(gap, q_s + 1e-6, SLOW.Q_gc, xtol=1e-13)
    _check(simulate_neurite(SLOW).result, growth_cone.velocity(SLOW, Q), near_threshold=False)


def test_slow_tail_is_not_a_plateau():
    """V approaching V0 over the tail length as l grows, 2 % short of it for a long time."""
    p, dt, V0 = SLOW, 250.0, 5e-4
    lam = tail_length(p, V0)
    mon = StateMonitor(p, static_tol=1e-6, motile_tol=1e-3, interval=dt, collapse_length=1e-3)
    length = 100.0
    for k in range(20000):
        V = V0 * (1.0 - 0.02 * math.exp(-(length - 100.0) / (0.5 * lam)))
        d = mon.add(k * dt, length, V)
        if d is not None:
            break
        length += V * dt
    assert d is not None and d.state is State.MOTILE
    assert abs(d.value - V0) <= d.remaining <= 5e-4 * V0
    assert length - 100.0 > lam             # never decided before l grew by a tail length


def test_tail_length_limits():
    p = SLOW
    assert np.isclose(tail_length(p, 0.0), p.density_layer_width)
    V = 10.0
    assert np.isclose(tail_length(p, V), V / p.eps, rtol=1e-3)     # advection-dominated
