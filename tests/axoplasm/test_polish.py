"""The static polish: a run decides a static state by the steady state it approaches.

Checked against an independent method (the collocation steady solver: the same length at
second order in the mesh, the same slowest relaxation rate), against waiting for the
transient to decay (the same discrete length on a common mesh), on both steppers, and on
small linear models that exercise each check of :func:`polish_static`.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.axoplasm import AxoplasmProblem, simulate, solve_static
from neurogel.axoplasm.polish import polish_static
from neurogel.axoplasm.stability import static_stability
from neurogel.parameters import Dimensionless
from neurogel.results import State

# the static point of the time-solver benchmark: eps = 1, a = w = 0.1, from rho = 1, l0 = 1
P = Dimensionless(eps=1.0, a=0.1, w=0.1, Qc=0.3, Qmu=0.0, Q=0.012)
PROBLEM = AxoplasmProblem(P, l0=1.0, t_end=2000.0)


def test_polished_length_converges_at_second_order_to_the_collocation_solver():
    exact = solve_static(P, tol=1e-12).length
    errors = []
    for n in (50, 100, 200):
        res = simulate(PROBLEM, n_cells=n, n_saves=2)
        assert res.state is State.STATIC and "polished" in res.message
        assert res.t_final < 10.0 and res.velocity == pytest.approx(0.0, abs=1e-15)
        assert res.residual < 1e-8
        errors.append(abs(res.length - exact) / exact)
    orders = [math.log2(a / b) for a, b in zip(errors[:-1], errors[1:], strict=True)]
    assert all(1.8 < q < 2.2 for q in orders), (errors, orders)
    assert errors[-1] < 5e-6


def test_polished_rate_is_the_slowest_rate_of_the_collocation_solver():
    res = simulate(PROBLEM, n_cells=200, n_saves=2)
    assert res.rate == pytest.approx(static_stability(P).leading_rate, rel=1e-4)


def test_polish_and_waiting_decide_the_same_discrete_length():
    """On a uniform mesh (the same discretisation whatever the length), the polished length
    and the length decided by waiting for the transient (static_tol = 1e-6) agree to a few
    static tolerances, the wait taking a hundred times longer."""
    fast = simulate(PROBLEM, n_cells=64, uniform=True, n_saves=2)
    slow = simulate(PROBLEM, n_cells=64, uniform=True, n_saves=2, polish=False)
    assert fast.state is slow.state is State.STATIC
    assert 100.0 * fast.t_final < slow.t_final
    assert fast.length == pytest.approx(slow.length, rel=3e-6)
    assert fast.error < 1e-12


def test_both_steppers_polish_to_the_same_length():
    runs = [simulate(PROBLEM, n_cells=64, n_saves=2, compiled=flag) for flag in (True, False)]
    assert all(r.state is State.STATIC for r in runs)
    assert runs[0].length == pytest.approx(runs[1].length, rel=1e-12)


def test_the_polished_length_does_not_depend_on_the_start():
    """From rho = 1 on l0 = 1 and from a state 2.5 times longer: the same length to round-off,
    each the steady state on the mesh graded for its own length."""
    other = simulate(AxoplasmProblem(P, l0=1.2, t_end=2000.0,
                                     rho0=lambda x: 1.0 + 0.3 * np.cos(np.pi * x / 1.2)),
                     n_cells=64, n_saves=2)
    plain = simulate(PROBLEM, n_cells=64, n_saves=2)
    assert other.length == pytest.approx(plain.length, rel=1e-10)


# ---------------------------------------------------------------------- the checks alone
class _LinearModel:
    """``z' = A (z - z_star)``: every row differential, unit error weights."""

    il = 0

    def __init__(self, size: int) -> None:
        self.differential = np.ones(size, dtype=bool)

    def error_weights(self, z: np.ndarray, rtol: float, atol: float) -> np.ndarray:
        return np.full(z.size, 1e-6)

    def admissible(self, z: np.ndarray) -> str:
        return ""


class _LinearStepper:
    def __init__(self, A: np.ndarray, z_star: np.ndarray) -> None:
        self.A, self.z_star = A, z_star
        self.K = np.eye(A.shape[0])

    def steady_step(self, z: np.ndarray, H: float) -> tuple[np.ndarray, bool]:
        f = self.A @ (z - self.z_star)
        self.K = np.eye(z.size) - H * self.A
        return z + np.linalg.solve(self.K, H * f), True

    def shift_invert(self, x: np.ndarray) -> np.ndarray:
        return np.linalg.solve(self.K, x)


def _polish(eigenvalues: list[float], deviation: list[float]):  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(3)
    Q, _ = np.linalg.qr(rng.normal(size=(len(eigenvalues),) * 2))
    A = Q @ np.diag(eigenvalues) @ Q.T
    z_star = np.linspace(1.0, 2.0, len(eigenvalues))
    z = z_star + Q @ np.asarray(deviation)
    model, stepper = _LinearModel(z.size), _LinearStepper(A, z_star)
    return polish_static(stepper, model, z, A @ (z - z_star), 1.0, 1e-6, 1e-8), z_star


def test_a_run_along_a_decaying_mode_is_polished():
    out, z_star = _polish([-0.01, -1.0, -5.0], [1e-2, 1e-7, 1e-8])
    assert out.accepted and np.allclose(out.z, z_star, rtol=0.0, atol=1e-12)
    assert out.rate == pytest.approx(0.01, rel=0.05)
    assert out.smallest == pytest.approx(-0.01, rel=1e-6)


def test_a_saddle_is_refused():
    """Approached along its stable manifold (the unstable component tiny): the deviation
    decays, but the eigenvalue nearest zero is positive."""
    out, _ = _polish([-0.01, 0.002, -5.0], [1e-2, 1e-9, 1e-8])
    assert not out.accepted and "unstable" in out.reason
    assert out.smallest == pytest.approx(0.002, rel=1e-6)


def test_a_run_outside_the_linear_neighbourhood_is_refused():
    """Two modes of comparable size: the derivative is not parallel to the deviation."""
    out, _ = _polish([-0.01, -1.0, -5.0], [1e-2, 1e-2, 0.0])
    assert not out.accepted and "linear neighbourhood" in out.reason


def test_warm_up_runs_the_compiled_kernels_to_a_polished_static_state():
    from neurogel.axoplasm.timestep import warm_up

    res = warm_up()
    assert res.state is State.STATIC and "polished" in res.message


def test_saved_runs_end_at_the_decision_and_carry_the_decided_length():
    """The saves of a polished run end at the decision (the state it was decided from), and
    the file carries the decided length, which the run approaches, with its unit."""
    res = simulate(PROBLEM, n_cells=64, saves_over_run=True)
    ds = res.to_xarray()
    assert ds.time.values[-1] == res.t_final == res.decision_time
    assert float(ds.length[-1]) == res.final_length
    assert float(ds.decided_length) == res.length
    physical = res.to_xarray(physical=True).decided_length
    assert physical.attrs["units"] == "um" and physical.attrs["long_name"]
    gap = [abs(float(ds.length[k]) - float(ds.decided_length)) for k in (0, -1)]
    assert gap[-1] < gap[0]
    assert "decided_length" not in simulate(PROBLEM.replace(t_end=1.0), n_cells=16,
                                            n_saves=2, decide=False).to_xarray()
