"""Motor groups (Eq. mot_bal scaled) and the time-dependent problem: validation and mapping."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.motors import MotorParameters, MotorProblem, motor_groups
from neurogel.parameters import Dimensionless, ParameterError
from neurogel.physical import PhysicalParameters
from neurogel.units import Quantity


@pytest.mark.parametrize("kw, name", [
    (dict(D=0.0), "D"), (dict(D=-1.0), "D"), (dict(tau_c=-0.1), "tau_c"),
    (dict(c_tip=-1.0), "c_tip"), (dict(D=math.inf, c_tip=0.5), "c_tip"),
    (dict(tau_c=0.0, c_tip=2.0), "c_tip"), (dict(D=math.nan), "D"), (dict(tau_c="x"), "tau_c"),
])
def test_invalid_motor_groups_name_the_parameter(kw, name):
    with pytest.raises(ParameterError, match=name):
        MotorParameters(**kw)


def test_homogeneous_limits():
    assert MotorParameters(D=math.inf).homogeneous
    assert MotorParameters(tau_c=0.0).homogeneous
    assert not MotorParameters(D=1e6, tau_c=1e-6).homogeneous
    assert MotorParameters(tau_c=0.0).turnover_rate == math.inf
    with pytest.raises(ParameterError, match="valid names"):
        MotorParameters().replace(Dm=1.0)


def test_motor_groups_use_the_scales_of_non_dim():
    ph = PhysicalParameters()
    D = Quantity(0.3, "um**2/s")
    tau = Quantity(20.0, "s")
    m = motor_groups(D, tau, 0.5, ph)
    # D zeta_mu / E and tau_c E / eta, by hand in SI units
    assert m.D == pytest.approx(0.3e-12 * 5e15 / 300.0, rel=1e-12)
    assert m.tau_c == pytest.approx(20.0 * 300.0 / 1e3, rel=1e-12)
    assert m.c_tip == 0.5
    with pytest.raises(ParameterError, match="area per time"):
        motor_groups(Quantity(1.0, "s"), tau)


def test_problem_validation_before_work():
    p, m = Dimensionless(), MotorParameters()
    for kw, name in [(dict(l0=0.0), "l0"), (dict(t_end=-1.0), "t_end"),
                     (dict(n_cells=3), "n_cells"), (dict(collapse_length=2.0), "collapse_length"),
                     (dict(t_eval=(0.0, 5.0)), "t_eval"), (dict(fixed_step=0.0), "fixed_step"),
                     (dict(regrid_factor=1.0), "regrid_factor"),
                     (dict(rho0=lambda x: -np.ones_like(x)), "rho0"),
                     (dict(c0=lambda x: np.full_like(x, np.nan)), "c0")]:
        args = dict(l0=1.0, t_end=1.0) | kw
        with pytest.raises(ParameterError, match=name):
            MotorProblem(p, m, **args)
    with pytest.raises(ParameterError, match="motors"):
        MotorProblem(p, None, l0=1.0, t_end=1.0)  # type: ignore[arg-type]


def test_initial_profiles_are_cell_values():
    pb = MotorProblem(Dimensionless(), MotorParameters(), l0=2.0, t_end=1.0, n_cells=4,
                      rho0=lambda x: 1.0 + x, c0=lambda x: 2.0 + 0 * x)
    rho, c = pb.initial_profiles()
    np.testing.assert_allclose(rho, 1.0 + np.array([0.25, 0.75, 1.25, 1.75]))
    np.testing.assert_allclose(c, 2.0)
    hom = pb.replace(motors=MotorParameters(D=math.inf))
    np.testing.assert_allclose(hom.initial_profiles()[1], 1.0)
    graded = np.array([0.1, 0.4, 0.7, 0.9])
    np.testing.assert_allclose(pb.initial_profiles(graded)[0], 1.0 + 2.0 * graded)
