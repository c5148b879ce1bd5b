"""The motor model on the engine: residual, balances, Jacobian structure and Newton matrix."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from neurogel.axoplasm.grid import graded_mesh, uniform_mesh
from neurogel.motors import MotorParameters
from neurogel.motors.discretization import MotorDiscretization, sg_flux
from neurogel.parameters import Dimensionless

MOTORS = MotorParameters(D=0.1, tau_c=1.0, c_tip=0.7)


def _state(d: MotorDiscretization, rng: np.random.Generator, length: float = 3.0,
           c_value: float | None = None) -> np.ndarray:
    n = d.N
    rho = 1.0 + 0.2 * rng.standard_normal(n).clip(-3, 3)
    c = 1.0 + 0.3 * rng.random(n) if c_value is None else np.full(n, c_value)
    v = 0.05 * rng.standard_normal(n)
    return d.pack(length * rho, length * c, v, length, 0.02, 0.1, 0.2)


def test_scharfetter_gummel_flux_limits():
    """Pure diffusion is the centred difference; pure drift is upwind."""
    left, right = np.array(2.0), np.array(1.0)
    assert float(sg_flux(left, right, np.array(0.0), 0.5, np.array(0.1))) == \
        pytest.approx(0.5 * (2.0 - 1.0) / 0.1, rel=1e-12)
    assert float(sg_flux(left, right, np.array(1e4), 1e-6, np.array(0.1))) == \
        pytest.approx(1e4 * 2.0, rel=1e-9)
    assert float(sg_flux(left, right, np.array(-1e4), 1e-6, np.array(0.1))) == \
        pytest.approx(-1e4 * 1.0, rel=1e-9)


def test_with_c_equal_to_c_bar_the_rows_are_the_axoplasms(rng):
    """c = c_tip = 1: the microtubule, momentum and border rows equal the axoplasm's
    residual bit for bit (the motor terms vanish), on a graded mesh."""
    p = Dimensionless(eps=0.3, Q=0.05, w=0.4)
    d = MotorDiscretization(p, MotorParameters(D=0.1, tau_c=1.0, c_tip=1.0),
                            graded_mesh(24, 30.0, 1.0))
    z = _state(d, rng, length=30.0, c_value=1.0)
    f = d.rhs(z)
    axo = d.axoplasm.rhs(z[d._axo_index])
    np.testing.assert_array_equal(f[d._axo_index], axo)


def test_compiled_rows_match_the_numpy_reference(rng):
    d = MotorDiscretization(Dimensionless(Q=0.05), MOTORS, graded_mesh(20, 5.0, 1.0))
    z = _state(d, rng)
    f, ref = d.rhs(z), d.rhs_reference(z)
    np.testing.assert_allclose(f, ref, rtol=1e-12, atol=1e-12 * np.max(np.abs(ref)))


@pytest.mark.parametrize("mesh", [uniform_mesh(13), graded_mesh(13, 10.0, 0.5)])
def test_coloured_jacobian_matches_central_differences(mesh, rng):
    d = MotorDiscretization(Dimensionless(Q=0.05, w=0.3), MOTORS, mesh)
    z = _state(d, rng)
    J = d.jacobian(z).toarray()
    ref = np.empty_like(J)
    for k in range(z.size):
        e = np.zeros(z.size)
        e[k] = 1e-6 * max(abs(z[k]), 1e-2)
        ref[:, k] = (d.rhs(z + e) - d.rhs(z - e)) / (2 * e[k])
    assert np.max(np.abs(J - ref)) < 1e-5 * np.max(np.abs(ref))
    # the band has half-width 3: nothing outside it in the cell block
    m = 3 * d.N
    rows, cols = np.nonzero(ref[:m, :m])
    assert np.max(np.abs(rows - cols)) <= 3


def test_newton_matrix_is_factored_by_the_bordered_banded_lu(rng):
    d = MotorDiscretization(Dimensionless(eps=0.1, Q=0.05), MOTORS, graded_mesh(30, 8.0, 1.0))
    z = _state(d, rng, length=8.0)
    jac = d.jacobian(z)
    for hd in (1e-3, 1.0, 1e3):
        K = d.newton_matrix(jac, hd).toarray()
        b = np.cos(np.arange(d.size))
        x = d.newton_factor(jac, hd).solve(b)
        assert np.max(np.abs(K @ x - b)) < 1e-9 * np.max(np.abs(K)) * np.max(np.abs(x))


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31), length=st.floats(0.05, 500.0), Q=st.floats(-0.5, 0.5),
       n=st.integers(4, 40))
def test_both_balances_close_to_round_off(seed, length, Q, n):
    """h . d(rho_hat)/dt = dS/dt (no microtubule flux through either end, the Stefan
    condition) and h . d(c_hat)/dt = dM/dt (turnover minus the tip flux)."""
    rng = np.random.default_rng(seed)
    d = MotorDiscretization(Dimensionless(Q=Q, eps=0.3), MOTORS, uniform_mesh(n))
    z = _state(d, rng, length)
    f = d.rhs(z)
    m = 3 * n
    mt_scale = np.max(np.abs(f[0:m:3])) + abs(f[d.iS])
    assert abs(d.h @ f[0:m:3] - f[d.iS]) <= 1e-13 * mt_scale
    motor_scale = np.max(np.abs(f[1:m:3])) + abs(f[d.iM])
    assert abs(d.h @ f[1:m:3] - f[d.iM]) <= 1e-13 * motor_scale


def test_motor_exchange_row_is_the_sum_of_the_motor_rows(rng):
    """The M row of the Jacobian is h times the c_hat rows: the invariant survives Newton."""
    d = MotorDiscretization(Dimensionless(Q=0.05), MOTORS, uniform_mesh(15))
    J = d.jacobian(_state(d, rng)).toarray()
    np.testing.assert_allclose(J[d.iM], d.h @ J[1:45:3], rtol=1e-12, atol=1e-14)


def test_homogeneous_state_is_exactly_steady_when_the_tip_is_neutral():
    """rho = c = 1, v = 0 solves the model when Q = Qmu = Qc c_tip (the stability base)."""
    p = Dimensionless(Q=2.0, Qmu=2.0, Qc=2.0, eps=0.5)
    d = MotorDiscretization(p, MOTORS.replace(c_tip=1.0), uniform_mesh(30))
    z = d.pack(7.0 * np.ones(30), 7.0 * np.ones(30), np.zeros(30), 7.0, 0.0, 0.0, 0.0)
    f = d.rhs(z)
    assert np.max(np.abs(f[:d.iS])) < 1e-10 and abs(f[d.iQ]) < 1e-15


def test_homogeneous_motors_are_the_axoplasms_model():
    with pytest.raises(ValueError, match="axoplasm"):
        MotorDiscretization(Dimensionless(), MotorParameters(D=math.inf), uniform_mesh(8))
