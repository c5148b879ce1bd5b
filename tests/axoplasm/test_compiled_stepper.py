"""The compiled step loop against the Python reference stepper: same steps, same answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.analytic import growth_cone
from neurogel.axoplasm import AxoplasmProblem, SolverOptions, TipCoupling, kernels, simulate
from neurogel.axoplasm.discretization import Discretization
from neurogel.axoplasm.grid import graded_mesh
from neurogel.axoplasm.kernels import bernoulli_pair, bernoulli_slope
from neurogel.axoplasm.timestep import make_stepper
from neurogel.engine.compiled import CompiledStepper
from neurogel.engine.stepper import ReferenceStepper
from neurogel.engine.tableaus import ESDIRK3_TABLEAU
from neurogel.parameters import Dimensionless, ParameterError

MOTILE = Dimensionless(w=0.1, a=0.1, eps=0.1, Q=0.2, Qc=0.3, Qmu=0.03)
STATIC = Dimensionless(w=0.5, a=1.0, eps=0.1, Q=0.08, Qc=0.3, Qmu=0.03)
COLLAPSE = Dimensionless(w=0.5, a=1.0, eps=1.0, Q=-0.5)


def _pair(problem: AxoplasmProblem, **options: object) -> tuple:
    runs = [simulate(problem, SolverOptions(compiled=flag, **options), n_saves=5)
            for flag in (False, True)]
    return runs[0], runs[1]


@pytest.mark.parametrize("method", ["esdirk3", "trbdf2"])
@pytest.mark.parametrize("problem, what", [
    (AxoplasmProblem(MOTILE, l0=5.0, t_end=150.0), "velocity"),       # grows: regrids
    (AxoplasmProblem(STATIC, l0=2.0, t_end=400.0), "length"),
    (AxoplasmProblem(COLLAPSE, l0=1.0, t_end=200.0), "t_final"),       # collapse time
    (AxoplasmProblem(Dimensionless(w=0.1, a=0.1, eps=0.1, Qc=0.3, Qmu=0.0, vp=0.3), l0=5.0,
                     t_end=100.0, coupling=TipCoupling.growth_cone(
                         Dimensionless(w=0.1, a=0.1, eps=0.1, Qc=0.3, Qmu=0.0, vp=0.3))),
     "velocity"),
])
def test_compiled_loop_takes_the_reference_steps(problem, what, method):
    """The same steps and work, and the same states to well within the tolerances.

    The two differ by round-off: the Schur complement of the bordered LU is summed in another
    order, and the coloured finite differences of the Jacobian amplify a last-digit difference
    of the state by ``1 / delta ~ 1e8``.  Newton stops within ``0.05 rtol`` (rtol = 1e-6) of
    the stage solution, so its stopping test may go one iteration either way, and the stage
    values, the error estimates and the later steps then differ at that level.
    """
    ref, fast = _pair(problem, n_cells=40, method=method)
    assert fast.state is ref.state and fast.status is ref.status
    assert abs(fast.stats["steps"] - ref.stats["steps"]) <= 0.03 * ref.stats["steps"]
    assert fast.stats["regrids"] == ref.stats["regrids"]
    assert abs(fast.stats["newton_iterations"] - ref.stats["newton_iterations"]) <= \
        0.15 * ref.stats["newton_iterations"]
    # decided values are extrapolations (collapse time, static limit) with their own
    # tolerance 1e-6 (SolverOptions.static_tol)
    assert getattr(fast, what) == pytest.approx(getattr(ref, what), rel=1e-5, abs=1e-12)
    # the fields at the save times differ by less than the integration error of either
    tight = simulate(problem, SolverOptions(n_cells=40, method=method, rtol=1e-10, atol=1e-12),
                     n_saves=5).to_xarray()
    a, b = ref.to_xarray(), fast.to_xarray()
    for name in ("rho", "length"):
        if a[name].shape != tight[name].shape:
            continue                        # a decision at another time: no common saves
        error = float(np.max(np.abs(a[name].values - tight[name].values)))
        assert float(np.max(np.abs(b[name].values - a[name].values))) <= 2.0 * error + 1e-12


def test_compiled_loop_conserves_mass_to_round_off():
    res = simulate(AxoplasmProblem(MOTILE, l0=5.0, t_end=150.0), n_cells=60, decide=False)
    assert res.stats["regrids"] > 0
    assert res.mass_error < 1e-12


def test_compiled_failures_report_the_reference_status():
    prob = AxoplasmProblem(MOTILE, l0=5.0, t_end=150.0)
    ref, fast = _pair(prob, n_cells=24, max_steps=5)
    assert fast.status is ref.status and fast.status.name == "MAX_ITERATIONS"
    assert fast.message == ref.message and fast.state.value == "failed"


def test_stepper_choice():
    disc = Discretization(MOTILE, graded_mesh(16, 5.0, 1.0))
    assert isinstance(make_stepper(disc, SolverOptions()), CompiledStepper)
    assert isinstance(make_stepper(disc, SolverOptions(compiled=False)), ReferenceStepper)
    custom = TipCoupling(lambda Q, V, length: Q - 0.1 - V * V)          # not affine
    disc = Discretization(MOTILE, graded_mesh(16, 5.0, 1.0), custom)
    assert isinstance(make_stepper(disc, SolverOptions()), ReferenceStepper)
    with pytest.raises(ValueError, match="affine"):
        CompiledStepper(disc, 1e-6, 1e-8, ESDIRK3_TABLEAU)


def test_growth_cone_coupling_is_the_affine_velocity_law():
    p = Dimensionless(a=0.1, vp=0.14, gc_length_ratio=2.0)
    c = TipCoupling.growth_cone(p)
    assert c.affine is not None
    for Q, V in ((0.0, 0.07), (0.3, -0.2), (-1.0, 0.5)):
        assert c.residual(Q, V, 3.0) == pytest.approx(growth_cone.velocity(p, Q) - V,
                                                     rel=1e-14, abs=1e-15)


def test_affine_law_validates_its_coefficients():
    with pytest.raises(ParameterError, match="'cQ'"):
        TipCoupling.affine_law(1.0, 0.0, 1.0, 0.0)
    with pytest.raises(ParameterError, match="c0"):
        TipCoupling.affine_law(math.nan, -1.0, 0.0, 0.0)


def test_the_compiled_loops_note_of_its_frozen_constants_is_current():
    """The compiled functions freeze the Newton constants at compilation and numba keys their
    cache on compiled.py alone: its note must state integrator.py's values."""
    import inspect
    import re

    from neurogel.engine import compiled
    from neurogel.engine import stepper as integrator

    note = re.search(r"NEWTON_KAPPA = ([0-9.]+) and NEWTON_MAX_ITER = (\d+)",
                     inspect.getsource(compiled))
    assert note is not None
    assert float(note.group(1)) == integrator.NEWTON_KAPPA
    assert int(note.group(2)) == integrator.NEWTON_MAX_ITER


def _stored_jacobian(stepper: CompiledStepper, z: np.ndarray) -> np.ndarray:
    """The compiled Jacobian at ``z``, assembled dense from its band and border storage."""
    n, size = stepper.disc.N, z.size
    m = 2 * n
    f = np.zeros(size)
    kernels.residual(z, *stepper.data, f)
    Jb, JB, JC, JD = stepper.jac
    kernels.jacobian(z, f, *stepper.data, Jb, JB, JC, JD, np.zeros(size), np.zeros(size))
    dense = np.zeros((size, size))
    for r in range(m):
        for k in range(Jb.shape[1]):
            if 0 <= r + k - 2 < m:
                dense[r, r + k - 2] = Jb[r, k]
    dense[:m, m:], dense[m:, :m], dense[m:, m:] = JB, JC, JD
    return dense


@pytest.mark.parametrize("tip_frame", [False, True])
@pytest.mark.parametrize("coupled", [False, True])
@pytest.mark.parametrize("v_scale", [0.0, 0.03, 30.0])     # Peclet numbers ~0, < 1, >> 1
def test_the_axoplasms_compiled_jacobian_is_exact(tip_frame, coupled, v_scale, rng):
    """Every entry of the exact Jacobian (band, border columns and rows, corner) against
    central differences of the compiled residual, whose truncation and round-off it meets;
    the drift is zero, small or large on the faces (the three branches of the Bernoulli
    function), in the stretching mesh and the tip frame, under a fixed load and the growth
    cone's."""
    p = Dimensionless(eps=0.7, a=0.3, w=0.2, Qc=0.3, Qmu=0.05, Q=0.06, vp=0.3)
    n, length = 24, 4.0
    disc = Discretization(p, graded_mesh(n, length, p.velocity_layer_width),
                          TipCoupling.growth_cone(p) if coupled else None, tip_frame=tip_frame)
    stepper = CompiledStepper(disc, 1e-6, 1e-8, ESDIRK3_TABLEAU)
    V = 0.03
    speed = V if tip_frame else disc.y[1:] * V
    v = speed + v_scale * rng.standard_normal(n) if v_scale else speed   # drift v - speed
    z = disc.pack(length * (1.0 + 0.3 * rng.random(n)), v, length, V, 0.2, 0.07)
    exact = _stored_jacobian(stepper, z)
    central = np.empty_like(exact)
    for j in range(z.size):
        step = 1e-6 * max(abs(z[j]), 1.0)
        plus, minus = z.copy(), z.copy()
        plus[j] += step
        minus[j] -= step
        fp, fm = np.zeros(z.size), np.zeros(z.size)
        kernels.residual(plus, *stepper.data, fp)
        kernels.residual(minus, *stepper.data, fm)
        central[:, j] = (fp - fm) / (2.0 * step)
    scale = np.abs(central).max()
    np.testing.assert_allclose(exact, central, rtol=1e-6, atol=1e-9 * scale)


def test_the_bernoulli_slope_is_the_derivative_of_the_pair():
    for z in (-700.0, -40.0, -1.0, -1e-3, -1e-7, 0.0, 1e-7, 1e-3, 1.0, 40.0, 700.0):
        step = 1e-4 * max(abs(z), 1.0)
        central = (bernoulli_pair(z + step)[0] - bernoulli_pair(z - step)[0]) / (2 * step)
        assert bernoulli_slope(z) == pytest.approx(central, rel=1e-7, abs=1e-12)
        # B(-z) = B(z) + z
        assert bernoulli_slope(-z) == pytest.approx(-bernoulli_slope(z) - 1.0, abs=1e-15)
