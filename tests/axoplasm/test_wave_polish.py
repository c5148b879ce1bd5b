"""The wave polish: a run decides a motile state by the travelling wave it approaches.

Checked against an independent method (the collocation wave solver's recorded reference
velocity: the polished velocity converges to it as the mesh is refined, within the reported
error), against waiting for the extrapolation of ``V(t)`` (the same velocity within both
errors), on both steppers, for the tip-frame residual against its numpy reference and its
mass balance to round-off, and for a trend that does not point at the wave.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.axoplasm import AxoplasmProblem, simulate
from neurogel.axoplasm.discretization import Discretization
from neurogel.axoplasm.grid import graded_mesh
from neurogel.axoplasm.problem import SolverOptions, tip_layer
from neurogel.axoplasm.timestep import _initial_state, _make_mesh, _regrid, make_stepper
from neurogel.axoplasm.wave_polish import WavePolisher, wave_domain
from neurogel.parameters import Dimensionless
from neurogel.results import State

# the motile point of the time-solver benchmark: eps = 1, a = w = 0.1, from rho = 1, l0 = 1
P = Dimensionless(eps=1.0, a=0.1, w=0.1, Qc=0.3, Qmu=0.0, Q=0.06)
PROBLEM = AxoplasmProblem(P, l0=1.0, t_end=2000.0)
#: solve_travelling_wave(P, tol=1e-12).velocity, recorded in test_steady_reference_values.py
REFERENCE = 0.11476506695742084


def _tip_frame_state(n: int = 40, seed: int = 3) -> tuple[Discretization, np.ndarray]:
    rng = np.random.default_rng(seed)
    wave = Discretization(P, graded_mesh(n, 12.0, tip_layer(P)), tip_frame=True)
    rho = 1.0 + 0.3 * rng.random(n)
    z = wave.pack(12.0 * rho, 0.2 * rng.standard_normal(n), 12.0, 0.11, 0.7, 0.06)
    return wave, z


def test_tip_frame_residual_is_its_numpy_reference():
    wave, z = _tip_frame_state()
    np.testing.assert_allclose(wave.rhs(z), wave.rhs_reference(z), rtol=1e-12, atol=1e-12)
    f = wave.rhs(z)
    assert f[wave.il] == f[wave.iS] == 0.0              # l and S frozen


def test_tip_frame_mass_balance_holds_to_round_off():
    """sum h_i f_i = (outflow at the base) + eps (l - sum h_i rho_hat_i): the fluxes of the
    interior faces cancel and the tip face carries none."""
    wave, z = _tip_frame_state()
    f = wave.rhs(z)
    r, length, V = z[0:2 * wave.N:2], z[wave.il], z[wave.iV]
    balance = -V * r[0] / length + P.eps * (length - float(np.dot(wave.h, r)))
    assert float(np.dot(wave.h, f[0:2 * wave.N:2])) == pytest.approx(balance, rel=1e-13,
                                                                    abs=1e-13)


def test_polished_velocity_converges_to_the_reference_wave_within_its_error():
    errors = []
    for n in (100, 200, 400):
        res = simulate(PROBLEM, n_cells=n, n_saves=2)
        assert res.state is State.MOTILE and "travelling wave" in res.message, res.message
        assert abs(res.velocity - REFERENCE) <= res.error, (n, res.velocity, res.error)
        errors.append(abs(res.velocity - REFERENCE) / REFERENCE)
    orders = [math.log2(a / b) for a, b in zip(errors[:-1], errors[1:], strict=True)]
    assert all(q > 1.5 for q in orders), (errors, orders)
    assert errors[-1] < 1e-5                       # the performance target's accuracy


def test_polish_and_waiting_decide_the_same_velocity():
    fast = simulate(PROBLEM, n_cells=100, n_saves=2)
    slow = simulate(PROBLEM, n_cells=100, n_saves=2, polish=False)
    assert fast.state is slow.state is State.MOTILE
    assert "travelling wave" in fast.message and "extrapolation" in slow.message
    assert fast.t_final < slow.t_final
    assert abs(fast.velocity - slow.velocity) <= fast.error + slow.error


def test_both_steppers_polish_to_the_same_wave():
    runs = [simulate(PROBLEM, n_cells=64, n_saves=2, compiled=flag) for flag in (True, False)]
    assert all(r.state is State.MOTILE and "travelling wave" in r.message for r in runs)
    assert runs[0].velocity == pytest.approx(runs[1].velocity, rel=1e-8)


def _run_state(t_end: float, n: int = 100) -> tuple[Discretization, np.ndarray,
                                                  SolverOptions]:
    """The run's state at ``t_end`` (the stepper driven as :func:`simulate` drives it,
    regrids included, without decisions)."""
    options = SolverOptions(n_cells=n)
    disc, z = _initial_state(PROBLEM, options)
    stepper = make_stepper(disc, options)
    z, ok = stepper.consistent(z)
    stepper.start(z, np.where(disc.differential, disc.rhs(z), 0.0), 0.0, 1e-6)
    while stepper.t < t_end:
        length = float(stepper.z[disc.il])
        stepper.advance(t_end, t_end, 0.0, length / options.regrid_factor,
                        length * options.regrid_factor, 1e-14, math.inf, None, 10**6)
        if stepper.t < t_end:
            disc, z = _regrid(disc, stepper.z, options)
            assert stepper.regrid(disc, z)
    return disc, stepper.z, options


def test_a_trend_that_does_not_point_at_the_wave_is_refused():
    disc, z, options = _run_state(40.0)
    assert wave_domain(P, REFERENCE) > z[disc.il]    # the wave needs a longer domain

    def polish(limit: float):
        polisher = WavePolisher(lambda model: make_stepper(model, options),
                                lambda n, length: _make_mesh(SolverOptions(n_cells=n),
                                                             length, P),
                                options.rtol, options.atol)
        return polisher.polish(disc, z, (limit, 0.06), 1.0)

    V_run = float(z[disc.iV])
    right = polish(REFERENCE)
    assert right.accepted and abs(right.velocity - REFERENCE) <= right.error
    wrong = polish(V_run + 0.5 * (REFERENCE - V_run))   # the trend stops half-way
    assert not wrong.accepted and "misses the wave" in wrong.reason
    assert math.isnan(wrong.error)


def test_the_domain_spans_the_slowest_far_field_mode():
    """At eps = 10, w = 0.5 the cortex flow's decay length sqrt(w/a) = 2.2 is the slowest,
    six times the density tail's: a domain of density lengths alone (7.4) was 1.1 % off."""
    from neurogel.axoplasm.waves import solve_travelling_wave, stalling_threshold

    p = Dimensionless(eps=10.0, a=0.1, w=0.5, Qc=0.3, Qmu=0.0)
    p = p.replace(Q=stalling_threshold(p).Q_s + 0.01)
    V_wave = solve_travelling_wave(p, tol=1e-12).velocity
    res = simulate(AxoplasmProblem(p, l0=1.0, t_end=2000.0), n_cells=200, n_saves=2)
    assert res.state is State.MOTILE and "travelling wave" in res.message, res.message
    assert abs(res.velocity - V_wave) <= res.error <= 2e-3 * V_wave
