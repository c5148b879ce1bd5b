"""Static states solved directly: closed-form limit, reduction, spatial order of the scheme."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.analytic import static_eps0
from neurogel.motors import MotorParameters
from neurogel.motors.discrete_steady import discrete_static
from neurogel.motors.steady import static_state
from neurogel.parameters import Dimensionless
from neurogel.results import Status


@pytest.mark.parametrize("Q", [0.035, 0.04, 0.05])
def test_eps_to_zero_matches_eq_integ_length(Q):
    p = Dimensionless(eps=1e-7, Q=Q)
    st = static_state(p, MotorParameters(D=math.inf))
    assert st.success
    assert st.length == pytest.approx(static_eps0.static_length(p).length, rel=1e-5)
    assert abs(st.mass_residual) < 1e-6


def test_reduction_to_c_bar_at_first_order_in_one_over_D():
    p = Dimensionless(eps=0.1, Q=0.04)
    ref = static_state(p, MotorParameters(D=math.inf), tol=1e-10).length
    gaps = [abs(static_state(p, MotorParameters(D=D, tau_c=1.0), tol=1e-10).length - ref)
            for D in (10.0, 100.0, 1000.0)]
    rates = np.log10(np.array(gaps[:-1]) / np.array(gaps[1:]))
    np.testing.assert_allclose(rates, 1.0, atol=0.05)


def test_motors_balance_turnover_against_the_tip_flux():
    st = static_state(Dimensionless(eps=0.1, Q=0.04), MotorParameters(D=0.5, tau_c=2.0,
                                                                        c_tip=0.6))
    assert st.success
    assert st.c[-1] == pytest.approx(0.6)
    assert abs(st.motor_residual) < 1e-5 * np.max(np.abs(st.motor_flux))
    assert abs(st.mt_flux[-1]) < 1e-10 and abs(st.v[0]) < 1e-12


@pytest.mark.parametrize("motors", [MotorParameters(D=1.0, tau_c=1.0, c_tip=0.8),
                                    MotorParameters(D=math.inf)])
def test_finite_volume_static_length_converges_at_second_order(motors):
    """The scheme's own static state against the collocation solution (independent)."""
    p = Dimensionless(eps=0.1, Q=0.04)
    st = static_state(p, motors, tol=1e-10)
    errs = [abs(discrete_static(p, motors, n, st).length - st.length) for n in (40, 80, 160)]
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(orders > 1.9)


def test_failures_are_statuses():
    st = static_state(Dimensionless(Q=1.0), MotorParameters())
    assert st.status is Status.NO_SOLUTION and math.isnan(st.length)
    assert "guess" in st.message
    with pytest.raises(ValueError, match="guess"):
        discrete_static(Dimensionless(Q=1.0), MotorParameters(), 10, st)
