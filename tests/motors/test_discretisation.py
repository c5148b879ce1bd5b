"""The finite-volume semi-discretisation and its sparse DAE form."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from neurogel.motors import MotorParameters
from neurogel.motors.dae import DAEForm
from neurogel.motors.discretisation import Discretisation, bernoulli
from neurogel.parameters import Dimensionless

MOTORS = [MotorParameters(D=0.1, tau_c=1.0, c_tip=0.7), MotorParameters(D=math.inf)]


def _state(d: Discretisation, rng: np.random.Generator, length: float = 3.0) -> np.ndarray:
    n = d.n_cells
    rho = 1.0 + 0.2 * rng.standard_normal(n).clip(-3, 3)
    c = 1.0 + 0.3 * rng.random(n)
    return d.pack(rho, c, length)


def test_bernoulli_is_smooth_across_zero():
    z = np.array([-1e-5, -1e-7, 0.0, 1e-7, 1e-5])
    exact = np.array([v / math.expm1(v) if v else 1.0 for v in z])
    np.testing.assert_allclose(bernoulli(z), exact, rtol=1e-12)
    assert bernoulli(np.array([800.0]))[0] == pytest.approx(0.0, abs=1e-200)


@pytest.mark.parametrize("motors", MOTORS)
def test_dae_residual_matches_the_reduced_rhs(motors, rng):
    d = Discretisation(Dimensionless(Q=0.05), motors, 17)
    dae = DAEForm(d)
    u = _state(d, rng)
    z = dae.from_state(u)
    r = dae.residual(z)
    np.testing.assert_allclose(r[dae.differential], d.rhs(u), rtol=1e-10, atol=1e-12)
    assert np.max(np.abs(r[~dae.differential])) < 1e-12
    np.testing.assert_array_equal(dae.to_state(z), u)


@pytest.mark.parametrize("motors", MOTORS)
def test_sparse_jacobian_matches_column_by_column_differences(motors, rng):
    d = Discretisation(Dimensionless(Q=0.05, w=0.3), motors, 13)
    dae = DAEForm(d)
    z = dae.from_state(_state(d, rng))
    r0 = dae.residual(z)
    J = dae.jacobian(z, r0).toarray()
    ref = np.empty_like(J)
    for k in range(z.size):
        e = np.zeros(z.size)
        e[k] = 1e-6 * max(abs(z[k]), 1e-2)
        ref[:, k] = (dae.residual(z + e) - dae.residual(z - e)) / (2 * e[k])
    assert np.max(np.abs(J - ref)) < 1e-5 * np.max(np.abs(ref))


def test_dense_jacobian_of_the_reduced_form(rng):
    d = Discretisation(Dimensionless(Q=0.05), MOTORS[0], 9)
    u = _state(d, rng)
    J = d.jacobian(u)
    e = np.zeros(u.size)
    e[3] = 1e-6
    np.testing.assert_allclose(J[:, 3], (d.rhs(u + e) - d.rhs(u - e)) / 2e-6, rtol=1e-4,
                               atol=1e-6 * np.abs(J).max())


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31), length=st.floats(0.05, 500.0), Q=st.floats(-0.5, 0.5),
       n=st.integers(4, 40))
def test_no_microtubule_flux_leaves_the_domain(seed, length, Q, n):
    """h sum dU/dt = eps (l - M) exactly: both end fluxes vanish (Stefan condition)."""
    rng = np.random.default_rng(seed)
    d = Discretisation(Dimensionless(Q=Q, eps=0.3), MOTORS[0], n)
    u = _state(d, rng, length)
    du = d.rhs(u)
    mt_rate = d.balance_rates(u)[0]
    flux_scale = np.max(np.abs(du[:n])) * d.h + abs(mt_rate)
    assert abs(d.h * du[:n].sum() - mt_rate) <= 1e-13 * flux_scale


def test_motor_balance_rate_is_turnover_minus_tip_flux(rng):
    d = Discretisation(Dimensionless(Q=0.05), MOTORS[0], 20)
    u = _state(d, rng)
    n = d.n_cells
    du = d.rhs(u)
    assert d.h * du[n:2 * n].sum() == pytest.approx(d.balance_rates(u)[1], rel=1e-11)


def test_homogeneous_state_is_exactly_steady_when_the_tip_is_neutral():
    """rho = c = 1, v = 0 solves the model when Q = Qmu = Qc c_tip (the stability base)."""
    p = Dimensionless(Q=2.0, Qmu=2.0, Qc=2.0, eps=0.5)
    d = Discretisation(p, MOTORS[0].replace(c_tip=1.0), 30)
    u = d.pack(np.ones(30), np.ones(30), 7.0)
    assert np.max(np.abs(d.rhs(u))) < 1e-10
