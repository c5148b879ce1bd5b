"""Verification of the time-dependent solver against closed forms, invariants and itself."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import FULL
from neurogel.analytic import fluid, solid, static_eps0
from neurogel.axoplasm import AxoplasmProblem, simulate
from neurogel.parameters import Dimensionless
from neurogel.results import State, Status

STATIC = Dimensionless(w=0.5, a=1.0, eps=0.1, Q=0.08, Qc=0.3, Qmu=0.03)
MOTILE = Dimensionless(w=0.1, a=0.1, eps=1.0, Q=0.5, Qc=0.3, Qmu=0.03)


def _near_static(p: Dimensionless, t_end_eps: float = 2000.0) -> AxoplasmProblem:
    """Start from the eps -> 0 static profile: only the slow mode is left to relax."""
    s0 = static_eps0.static_length(p)
    return AxoplasmProblem(p, l0=s0.length, t_end=t_end_eps / p.eps,
                           rho0=lambda x: static_eps0.density(x, s0.length, p))


def _smooth_start(p: Dimensionless, l0: float, t_end: float) -> AxoplasmProblem:
    """Initial density meeting the tip condition, so that the transient is smooth."""
    return AxoplasmProblem(p, l0=l0, t_end=t_end,
                           rho0=lambda x: 1.0 + (p.tip_density - 1.0) * np.exp((x - l0) / 2.0))


def _order(values: list[float]) -> np.ndarray:
    d = np.abs(np.diff(values))
    return np.log2(d[:-1] / d[1:])


def test_mass_balance_to_round_off_over_a_run_with_regrids():
    """int rho dx - M0 equals the integrated source int eps int (1 - rho) dx dt."""
    res = simulate(AxoplasmProblem(MOTILE, l0=10.0, t_end=10.0), n_cells=32, decide=False)
    assert res.success and res.stats["regrids"] >= 3
    assert res.mass_error < 1e-12
    ds = res.to_xarray()
    balance = ds.mass - ds.mass[0] - ds.source_integral
    assert float(np.max(np.abs(balance)) / ds.mass[0]) < 1e-12


def test_static_length_second_order_in_space():
    lengths = [simulate(_near_static(STATIC), n_cells=n, n_saves=2, static_tol=1e-9,
                        rtol=1e-9, atol=1e-10).length for n in (16, 32, 64)]
    assert 1.8 < _order(lengths)[0] < 2.3


def test_motile_velocity_second_order_in_space():
    prob = _smooth_start(MOTILE, 10.0, 2.0)
    V = [simulate(prob, n_cells=n, n_saves=2, rtol=1e-8, atol=1e-9, decide=False).velocity
         for n in (16, 32, 64)]
    assert 1.8 < _order(V)[0] < 2.4


@pytest.mark.parametrize("method, order", [("trbdf2", 2), ("esdirk3", 3)])
@pytest.mark.parametrize("p, l0, steps", [(MOTILE, 10.0, (10, 20, 40)),
                                           (STATIC, 0.6, (40, 80, 160))])
def test_design_order_in_time_with_fixed_steps(p, l0, steps, method, order):
    """Length and tip velocity at t = 2 with h, h/2, h/4 (a motile and a static transient).

    Newton stops at ``0.05 rtol`` of the stage solution: with rtol = 1e-7 that is below the
    time error at these steps (a tighter rtol makes Newton fail at the coarsest step)."""
    prob = _smooth_start(p, l0, 2.0)
    runs = [simulate(prob, n_cells=24, n_saves=2, fixed_step=2.0 / m, decide=False,
                     regrid_factor=np.inf, method=method, rtol=1e-7, atol=1e-9)
            for m in steps]
    assert all(r.success and r.stats["steps"] == m for r, m in zip(runs, steps, strict=True))
    assert order - 0.35 < _order([r.length for r in runs])[0] < order + 0.35
    assert order - 0.35 < _order([r.velocity for r in runs])[0] < order + 0.35


def test_fluid_limit_trend():
    """w -> 1: l(t) tends to sinh(sqrt(a) l) = sinh(sqrt(a) l0) e^{(Q-Qc) t}.

    The density layer carries a correction ~ (1 - w)^(1/2) to the Stefan velocity.
    """
    errors = []
    for w in (0.98, 0.995):
        p = MOTILE.replace(w=w)
        res = simulate(AxoplasmProblem(p, l0=2.0, t_end=5.0), n_cells=32, n_saves=11,
                       decide=False, rtol=1e-7)
        ds = res.to_xarray()
        exact = fluid.length(ds.time.values, 2.0, p.a, p.Q, p.Qc)
        errors.append(float(np.max(np.abs(ds.length.values - exact) / exact)))
    assert errors[1] < errors[0] < 0.8 * np.sqrt(1 - 0.98)
    assert 0.35 < np.log(errors[0] / errors[1]) / np.log(4.0) < 0.75


def test_solid_limit_velocity():
    """w -> 0: the motile velocity tends to p sqrt(eps (1 + 1/a) / (1 + p)), error ~ w."""
    exact = solid.tip_velocity(MOTILE.a, MOTILE.eps, MOTILE.Q, MOTILE.Qmu)
    rel = []
    for w in (0.02, 0.01):
        res = simulate(AxoplasmProblem(MOTILE.replace(w=w), l0=10.0, t_end=100.0),
                       n_cells=48, n_saves=2)
        assert res.state is State.MOTILE and res.status is Status.EVENT
        rel.append(abs(res.velocity - exact) / exact)
    assert rel[1] < rel[0] < 1.5 * 0.02
    assert 1.6 < rel[0] / rel[1] < 2.4


def test_static_length_tends_to_eps0_limit():
    """eps -> 0: the static length tends to the root of Eq. eq_integ_length, error ~ eps."""
    exact = static_eps0.static_length(STATIC).length
    eps_values = (0.1, 0.03, 0.01) if FULL else (0.1, 0.01)
    rel = []
    for eps in eps_values:
        res = simulate(_near_static(STATIC.replace(eps=eps)), n_cells=32, n_saves=2)
        assert res.state is State.STATIC and res.residual < 1e-3
        rel.append(abs(res.length - exact) / exact)
    assert all(b < a for a, b in zip(rel, rel[1:], strict=False))
    assert rel[-1] < 0.15 * eps_values[-1]
    assert 0.8 < np.log(rel[0] / rel[-1]) / np.log(eps_values[0] / eps_values[-1]) < 1.2


def test_only_shifted_loads_matter():
    base = simulate(AxoplasmProblem(STATIC, l0=0.6, t_end=5.0), n_cells=16, decide=False)
    for shift in (-0.02, 0.7):
        p = STATIC.replace(Q=STATIC.Q + shift, Qc=STATIC.Qc + shift, Qmu=STATIC.Qmu + shift)
        res = simulate(AxoplasmProblem(p, l0=0.6, t_end=5.0), n_cells=16, decide=False)
        assert abs(res.length - base.length) < 1e-9 * base.length
        assert abs(res.velocity - base.velocity) < 1e-7 * abs(base.velocity) + 1e-12


def test_final_state_independent_of_initial_condition():
    """From the static profile and from 2.5 times longer: the same static length up to the
    spatial error (the two runs end on meshes graded for different lengths), which falls
    with the second order of the scheme."""
    s0 = static_eps0.static_length(STATIC).length
    gaps = []
    for n in (24, 48):
        first = simulate(_near_static(STATIC), n_cells=n, n_saves=2)
        other = simulate(AxoplasmProblem(
            STATIC, l0=2.5 * s0, t_end=2e4,
            rho0=lambda x: 1.0 + 0.3 * np.cos(np.pi * x / (2.5 * s0))), n_cells=n, n_saves=2)
        assert first.state is State.STATIC and other.state is State.STATIC
        gaps.append(abs(first.length - other.length) / first.length)
    assert gaps[0] < 1e-4 and gaps[1] < gaps[0] / 3.0


def test_collapse_below_stall_load():
    res = simulate(AxoplasmProblem(STATIC.replace(Q=-0.3, eps=1.0), l0=1.0, t_end=200.0),
                   n_cells=16)
    assert res.state is State.COLLAPSE and res.status is Status.EVENT
    assert 0.0 < res.t_final < 200.0 and res.length < 1.0
