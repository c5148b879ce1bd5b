"""The compiled step loop against the Python reference stepper: same steps, same answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.analytic import growth_cone
from neurogel.axoplasm import AxoplasmProblem, SolverOptions, TipCoupling, simulate
from neurogel.axoplasm.compiled import CompiledTRBDF2
from neurogel.axoplasm.discretization import Discretization
from neurogel.axoplasm.grid import graded_mesh
from neurogel.axoplasm.integrator import TRBDF2
from neurogel.axoplasm.timestep import make_stepper
from neurogel.parameters import Dimensionless, ParameterError

MOTILE = Dimensionless(w=0.1, a=0.1, eps=0.1, Q=0.2, Qc=0.3, Qmu=0.03)
STATIC = Dimensionless(w=0.5, a=1.0, eps=0.1, Q=0.08, Qc=0.3, Qmu=0.03)
COLLAPSE = Dimensionless(w=0.5, a=1.0, eps=1.0, Q=-0.5)


def _pair(problem: AxoplasmProblem, **options: object) -> tuple:
    runs = [simulate(problem, SolverOptions(compiled=flag, **options), n_saves=5)
            for flag in (False, True)]
    return runs[0], runs[1]


@pytest.mark.parametrize("problem, what", [
    (AxoplasmProblem(MOTILE, l0=5.0, t_end=150.0), "velocity"),       # grows: regrids
    (AxoplasmProblem(STATIC, l0=2.0, t_end=400.0), "length"),
    (AxoplasmProblem(COLLAPSE, l0=1.0, t_end=200.0), "length"),
    (AxoplasmProblem(Dimensionless(w=0.1, a=0.1, eps=0.1, Qc=0.3, Qmu=0.0, vp=0.3), l0=5.0,
                     t_end=100.0, coupling=TipCoupling.growth_cone(
                         Dimensionless(w=0.1, a=0.1, eps=0.1, Qc=0.3, Qmu=0.0, vp=0.3))),
     "velocity"),
])
def test_compiled_loop_takes_the_reference_steps(problem, what):
    """Same accepted and rejected steps, Newton iterations and factorisations; the states
    differ by round-off amplified within the Newton tolerance (``0.05 rtol``, rtol = 1e-6):
    the two build the Jacobian and solve the linear systems in a different order."""
    ref, fast = _pair(problem, n_cells=40)
    assert fast.state is ref.state and fast.status is ref.status
    assert fast.stats == ref.stats
    # decided values are extrapolations (collapse time, static limit): 1e-6 is their own
    # tolerance (SolverOptions.static_tol)
    assert getattr(fast, what) == pytest.approx(getattr(ref, what), rel=1e-6, abs=1e-12)
    assert fast.t_final == pytest.approx(ref.t_final, rel=1e-6)
    a, b = ref.to_xarray(), fast.to_xarray()
    np.testing.assert_allclose(b["rho"].values, a["rho"].values, rtol=5e-8)
    np.testing.assert_allclose(b["length"].values, a["length"].values, rtol=5e-8)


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
    assert isinstance(make_stepper(disc, SolverOptions()), CompiledTRBDF2)
    assert isinstance(make_stepper(disc, SolverOptions(compiled=False)), TRBDF2)
    custom = TipCoupling(lambda Q, V, length: Q - 0.1 - V * V)          # not affine
    disc = Discretization(MOTILE, graded_mesh(16, 5.0, 1.0), custom)
    assert isinstance(make_stepper(disc, SolverOptions()), TRBDF2)
    with pytest.raises(ValueError, match="affine"):
        CompiledTRBDF2(disc, 1e-6, 1e-8)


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
