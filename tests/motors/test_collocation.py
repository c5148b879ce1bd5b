"""The steady three-field model on the axoplasm's collocation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel import axoplasm
from neurogel.axoplasm.collocation import SteadySystem, Unknown
from neurogel.axoplasm.mesh import ChebyshevMesh
from neurogel.motors import MotorParameters, static_state
from neurogel.motors.collocation import MotorSteadySystem
from neurogel.motors.waves import travelling_wave
from neurogel.parameters import Dimensionless

MOTORS = MotorParameters(D=0.3, tau_c=2.0, c_tip=0.7)


def _system(unknown: Unknown, motors: MotorParameters = MOTORS) -> MotorSteadySystem:
    base = SteadySystem(Dimensionless(Q=0.05, eps=0.3), ChebyshevMesh(10, 1.0), unknown,
                        length=5.0, velocity=0.2)
    return MotorSteadySystem(base, motors)


@pytest.mark.parametrize("unknown", list(Unknown))
def test_analytic_jacobian_matches_central_differences(unknown, rng):
    system = _system(unknown)
    z = 0.3 * rng.standard_normal(system.size)
    K = system.jacobian(z)
    ref = np.empty_like(K)
    for k in range(z.size):
        e = np.zeros(z.size)
        e[k] = 1e-6
        ref[:, k] = (system.residual(z + e) - system.residual(z - e)) / 2e-6
    assert np.max(np.abs(K - ref)) < 1e-8 * np.max(np.abs(ref))


def test_with_c_equal_to_c_bar_the_rows_are_the_axoplasms(rng):
    system = _system(Unknown.LENGTH, MotorParameters(D=0.3, tau_c=2.0, c_tip=1.0))
    m = system.points
    z = 0.3 * rng.standard_normal(system.size)
    z[3 * m:4 * m] = 1.0
    F = system.residual(z)
    base = system.base.residual(np.concatenate([z[:3 * m], z[-1:]]))
    np.testing.assert_array_equal(np.concatenate([F[:3 * m], F[-1:]]), base)


def test_static_length_converges_spectrally_in_the_collocation_points():
    """Each two more points gain more than a decade, down to round-off by 18 points."""
    p, m = Dimensionless(eps=0.1, Q=0.04), MotorParameters(D=1.0, tau_c=1.0, c_tip=0.8)
    ref = static_state(p, m, n_nodes=81).length
    errs = np.array([abs(static_state(p, m, n_nodes=n).length - ref) for n in (10, 12, 14)])
    assert np.all(errs[1:] < 0.1 * errs[:-1])
    assert abs(static_state(p, m, n_nodes=18).length - ref) < 1e-11 * ref


def test_relaxed_motor_field_approaches_the_axoplasms_steady_states():
    """tau_c -> 0: the static length and the wave speed of the motor collocation approach
    those of the axoplasm's at first order."""
    p = Dimensionless(eps=0.1, Q=0.04)
    ref = axoplasm.solve_static(p).length
    gaps = [abs(static_state(p, MotorParameters(D=0.1, tau_c=t)).length - ref) / ref
            for t in (1e-4, 1e-6)]
    assert gaps[1] < 2e-7 and 1.9 < math.log10(gaps[0] / gaps[1]) < 2.1
    pw = Dimensionless(eps=1.0, Q=0.5)
    V = axoplasm.solve_travelling_wave(pw).velocity
    gaps = [abs(travelling_wave(pw, MotorParameters(D=0.1, tau_c=t)).velocity - V) / V
            for t in (1e-4, 1e-6)]
    assert gaps[1] < 2e-8 and 1.9 < math.log10(gaps[0] / gaps[1]) < 2.1
