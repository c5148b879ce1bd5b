"""Travelling waves of the three-field model, solved directly."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel import axoplasm
from neurogel.motors import MotorParameters
from neurogel.motors.waves import travelling_wave
from neurogel.parameters import Dimensionless

HOM = MotorParameters(D=math.inf)


@pytest.mark.parametrize("p", [Dimensionless(eps=1.0, Q=0.5),
                               Dimensionless(eps=1e-3, Q=0.1, Qmu=0.0)])
def test_homogeneous_motors_match_the_axoplasm_wave_solver(p):
    """c = c_bar is the axoplasm's model: its wave comes from the axoplasm's collocation
    (neurogel.axoplasm.waves), with the profiles in the motor result."""
    mine = travelling_wave(p, HOM)
    ref = axoplasm.solve_travelling_wave(p)
    assert mine.success and ref.success
    assert mine.velocity == pytest.approx(ref.velocity, rel=1e-6)
    assert mine.rho[-1] == pytest.approx(p.tip_density)
    assert abs(mine.v[0]) < 1e-8 and mine.sigma[-1] == pytest.approx(p.Q)


def test_reduction_rates_of_the_wave_speed():
    """tau_c -> 0 converges at first order; D -> inf approaches first order from below (the
    motor layer behind the tip widens like sqrt(D tau_c))."""
    p = Dimensionless(eps=1.0, Q=0.5)
    ref = travelling_wave(p, HOM).velocity
    gap_t = [abs(travelling_wave(p, MotorParameters(D=0.1, tau_c=t)).velocity - ref)
             for t in (1e-1, 1e-2, 1e-3)]
    np.testing.assert_allclose(np.log10(np.array(gap_t[:-1]) / gap_t[1:]), 1.0, atol=0.03)
    gap_d = [abs(travelling_wave(p, MotorParameters(D=d, tau_c=1.0)).velocity - ref)
             for d in (10.0, 100.0, 1000.0)]
    rates = np.log10(np.array(gap_d[:-1]) / gap_d[1:])
    assert rates[0] < rates[1] and 0.75 < rates[1] < 1.05


def test_motors_at_the_tip_change_the_speed_and_failures_are_statuses():
    p = Dimensionless(eps=1.0, Q=0.5)
    lower = travelling_wave(p, MotorParameters(D=0.1, tau_c=1.0, c_tip=0.5))
    higher = travelling_wave(p, MotorParameters(D=0.1, tau_c=1.0, c_tip=1.5))
    assert lower.success and higher.success
    assert lower.velocity > higher.velocity  # less contractility at the tip: faster
    far = travelling_wave(p, MotorParameters(D=0.1), V_guess=50.0)
    assert far.velocity == pytest.approx(travelling_wave(p, MotorParameters(D=0.1)).velocity,
                                         rel=1e-8)
    bad = travelling_wave(p, MotorParameters(D=0.1), V_guess=50.0, max_iter=2)
    assert not bad.success and math.isnan(bad.velocity) and "converge" in bad.message


def test_stalling_threshold_is_the_zero_speed_wave():
    from neurogel.motors.waves import stalling_threshold

    p = Dimensionless(eps=1.0)
    mine = stalling_threshold(p, HOM)
    assert mine.success and mine.evaluations < 20
    assert mine.Q_s == pytest.approx(axoplasm.stalling_threshold(p).Q_s, rel=1e-6)
    assert abs(travelling_wave(p.replace(Q=mine.Q_s), HOM).velocity) < 1e-8
    # fewer motors at the tip: a less contractile tip stalls at a lower load
    fewer = stalling_threshold(p, MotorParameters(D=0.1, tau_c=1.0, c_tip=0.5))
    same = stalling_threshold(p, MotorParameters(D=0.1, tau_c=1.0, c_tip=1.0))
    assert fewer.Q_s < same.Q_s


def test_invalid_options_are_rejected_before_work():
    from neurogel.motors.steady import static_state

    with pytest.raises(ValueError, match="n_widths"):
        travelling_wave(Dimensionless(), HOM, n_widths=0.0)
    with pytest.raises(ValueError, match="n_nodes"):
        static_state(Dimensionless(), HOM, n_nodes=3)
    with pytest.raises(ValueError, match="tol"):
        travelling_wave(Dimensionless(), HOM, tol=0.0)
