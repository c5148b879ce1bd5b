"""With c = c_bar the motor model gives the axoplasm's answer from the same engine.

Two ways: homogeneous motors (D = inf) run the axoplasm's own model, so every number must be
the axoplasm's to round-off; and the motor model with its motor field, relaxed to c_bar by a
fast turnover (tau_c -> 0), must approach it at first order in tau_c.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel import axoplasm
from neurogel.motors import MotorParameters, MotorProblem, simulate, static_state
from neurogel.motors.discrete_steady import discrete_static
from neurogel.motors.waves import stalling_threshold, travelling_wave
from neurogel.parameters import Dimensionless

HOM = MotorParameters(D=math.inf)
P = Dimensionless(eps=1.0, Q=0.05)
TIMES = (0.0, 0.5, 1.0, 2.0)


def _axoplasm_lengths(method: str = "esdirk3", rtol: float = 1e-6) -> np.ndarray:
    run = axoplasm.simulate(axoplasm.AxoplasmProblem(P, l0=1.0, t_end=2.0), n_cells=40,
                            uniform=True, decide=False, save_times=list(TIMES), rtol=rtol,
                            atol=1e-2 * rtol, method=method)
    assert run.success
    return run.to_xarray().length.values


def _motor_run(motors: MotorParameters, method: str = "esdirk3",  # type: ignore[no-untyped-def]
               rtol: float = 1e-6):
    pb = MotorProblem(P, motors, l0=1.0, t_end=2.0, n_cells=40, t_eval=TIMES, rtol=rtol,
                      atol=1e-2 * rtol)
    return simulate(pb, method=method)


@pytest.mark.parametrize("method", ["esdirk3", "trbdf2"])
def test_c_bar_run_is_the_axoplasms_run(method):
    """Same model, same tableau, same steps: l(t) to round-off."""
    mine = _motor_run(HOM, method)
    assert mine.success
    np.testing.assert_allclose(mine.length, _axoplasm_lengths(method), rtol=1e-13, atol=0.0)


def test_relaxed_motor_field_converges_to_the_axoplasm_in_time():
    """The three-field model with its motor field: |l - l_axoplasm| = O(tau_c).

    Both at rtol = 1e-10: the motor field's own corrections enter the Newton norm, so the two
    models' time errors differ at the level of the tolerance, far below the gaps measured."""
    ref = _axoplasm_lengths(rtol=1e-10)
    runs = [_motor_run(MotorParameters(D=0.1, tau_c=tau), rtol=1e-10) for tau in (1e-6, 1e-8)]
    gaps = [np.max(np.abs(r.length - ref) / ref) for r in runs]
    assert all(r.success for r in runs)
    assert gaps[1] < 1e-10
    assert 1.9 < math.log10(gaps[0] / gaps[1]) < 2.1
    assert runs[1].motor_balance_error < 1e-12


def test_c_bar_static_length_is_the_axoplasms():
    p = Dimensionless(eps=0.1, Q=0.04)
    mine = static_state(p, HOM)
    assert mine.success and mine.length == axoplasm.solve_static(p).length
    # the engine's scheme: its static state with the relaxed motor field approaches the
    # c = c_bar one at first order in tau_c
    hom = discrete_static(p, HOM, 40, mine)
    gaps = [abs(discrete_static(p, MotorParameters(D=0.1, tau_c=tau), 40, mine).length
                - hom.length) / hom.length for tau in (1e-6, 1e-8)]
    assert gaps[1] < 1e-8
    assert 1.9 < math.log10(gaps[0] / gaps[1]) < 2.1


def test_c_bar_wave_and_threshold_are_the_axoplasms():
    p = Dimensionless(eps=1.0, Q=0.5)
    assert travelling_wave(p, HOM).velocity == axoplasm.solve_travelling_wave(p).velocity
    assert stalling_threshold(p, HOM).Q_s == axoplasm.stalling_threshold(p).Q_s


def test_c_bar_on_graded_meshes_regrids_as_the_axoplasm():
    """A growing neurite on the axoplasm's graded meshes, rebuilt as l grows: the same
    steps, the same regrids, the same l(t)."""
    p, times = Dimensionless(eps=1.0, Q=0.5), (0.0, 5.0, 10.0)
    mine = simulate(MotorProblem(p, HOM, l0=1.0, t_end=10.0, n_cells=40, t_eval=times,
                                 uniform=False))
    ref = axoplasm.simulate(axoplasm.AxoplasmProblem(p, l0=1.0, t_end=10.0), n_cells=40,
                            decide=False, save_times=list(times), rtol=1e-6, atol=1e-9)
    assert mine.stats["regrids"] == ref.stats["regrids"] > 5
    assert mine.stats["steps"] == ref.stats["steps"]
    np.testing.assert_allclose(mine.length, ref.to_xarray().length.values, rtol=1e-13)


def test_motor_field_on_graded_meshes_keeps_both_balances():
    """The conservative remap carries c_hat (with its tip value c_tip) and the balance
    integrals: the balances hold to round-off across regrids; the length agrees with the
    uniform-mesh run to the discretisation error."""
    p, m = Dimensionless(eps=1.0, Q=0.5), MotorParameters(D=0.1, tau_c=1.0, c_tip=0.7)
    base = MotorProblem(p, m, l0=1.0, t_end=10.0, n_cells=40, t_eval=(0.0, 5.0, 10.0))
    graded, uniform = simulate(base.replace(uniform=False)), simulate(base)
    assert graded.success and graded.stats["regrids"] > 5
    assert graded.mt_balance_error < 1e-13 and graded.motor_balance_error < 1e-12
    assert graded.y.shape == (3, 40) and not np.allclose(graded.y[0], graded.y[-1])
    np.testing.assert_allclose(graded.length, uniform.length, rtol=2e-3)


@pytest.mark.parametrize("uniform", [True, False])
def test_compiled_loop_takes_the_reference_steppers_steps(uniform):
    """The motor model on the engine's compiled step loop and on its Python reference
    stepper: the same steps, Jacobians, factorisations and regrids, l(t) and c to round-off."""
    p = Dimensionless(eps=1.0, Q=0.5 if not uniform else 0.05)
    pb = MotorProblem(p, MotorParameters(D=0.1, tau_c=1.0, c_tip=0.7), l0=1.0, t_end=5.0,
                      n_cells=40, t_eval=(0.0, 2.5, 5.0), uniform=uniform,
                      c0=lambda x: 0.7 + 0.3 * (1.0 - x**2))
    fast, ref = simulate(pb), simulate(pb, compiled=False)
    assert fast.success and fast.stats == ref.stats
    assert uniform or fast.stats["regrids"] > 5
    np.testing.assert_allclose(fast.length, ref.length, rtol=1e-12)
    np.testing.assert_allclose(fast.c, ref.c, atol=1e-9)
    assert fast.mt_balance_error < 1e-13 and fast.motor_balance_error < 1e-12
