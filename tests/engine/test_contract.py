"""The engine's contract, run over every registered model: the axoplasm, the three-field model
with motors, and a third model that lives here and plugs in with no edit of neurogel.engine.

The third model, :class:`MovingDiffusion`, is diffusion in the stretched coordinate of a domain
that grows (or shrinks) at a constant rate,

    u_t = (D / l^2) u_yy  on y in (0, 1),  u_y = 0 at both ends,  l' = V,  0 = V - V0,

on ``N`` uniform cells (the three-point Laplacian with mirrored ghosts): one unknown per cell,
a band of half-width 1, the border ``l, V`` (``V`` algebraic).  Its semi-discrete solution is
exact: with ``u_i(0) = 1 + A cos(pi y_i)``, ``l(t) = l0 + V0 t`` and
``int_0^t l^-2 = t / (l0 l(t))``,

    u_i(t) = 1 + A exp(-D lambda_1 t / (l0 l(t))) cos(pi y_i),
    lambda_1 = (4 / dy^2) sin^2(pi / (2 N)),

so the steppers are measured against it in time alone.  It brings its residual, its exact
Jacobian, its admissibility and error weights compiled (numba), as a model of the engine does
(:class:`neurogel.engine.protocol.CompiledKernels`).
"""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from neurogel.axoplasm import AxoplasmProblem, SolverOptions
from neurogel.axoplasm.timestep import _initial_state
from neurogel.engine.compiled import CompiledStepper, engine_stepper
from neurogel.engine.protocol import BorderedBandModel, CompiledKernels
from neurogel.engine.stepper import ADVANCE_COLLAPSE, ADVANCE_STEP, ReferenceStepper
from neurogel.engine.tableaus import TABLEAUS
from neurogel.motors import MotorParameters
from neurogel.motors.simulate import initial_state, motor_model
from neurogel.parameters import Dimensionless

# ---------------------------------------------------------------------- the third model


@numba.njit
def _residual(z, geo, dims, par, out):
    n = dims[0]
    dy, D, V0 = geo[0], par[0], par[1]
    length, V = z[n], z[n + 1]
    c = D / (length * length * dy * dy)
    for i in range(n):
        left = z[i - 1] if i > 0 else z[0]
        right = z[i + 1] if i < n - 1 else z[n - 1]
        out[i] = c * (left - 2.0 * z[i] + right)
    out[n] = V
    out[n + 1] = V0 - V


@numba.njit
def _jacobian(z, f0, geo, dims, par, Jb, JB, JC, JD, work, zp):
    n = dims[0]
    dy, D = geo[0], par[0]
    length = z[n]
    c = D / (length * length * dy * dy)
    Jb[:, :] = 0.0
    JB[:, :] = 0.0
    JC[:, :] = 0.0
    JD[:, :] = 0.0
    for i in range(n):
        left = z[i - 1] if i > 0 else z[0]
        right = z[i + 1] if i < n - 1 else z[n - 1]
        Jb[i, 1] = -2.0 * c + (c if i == 0 else 0.0) + (c if i == n - 1 else 0.0)
        if i > 0:
            Jb[i, 0] = c
        if i < n - 1:
            Jb[i, 2] = c
        JB[i, 0] = -2.0 * c * (left - 2.0 * z[i] + right) / length
    JD[0, 1] = 1.0
    JD[1, 1] = -1.0


@numba.njit
def _admissible(z, geo, dims, par):
    for k in range(z.size):
        if not math.isfinite(z[k]):
            return 1
    return 0 if z[dims[0]] > 0.0 else 2


@numba.njit
def _weights(y, geo, dims, par, rtol, atol, out):
    for k in range(y.size):
        out[k] = rtol * abs(y[k]) + atol


class MovingDiffusion(BorderedBandModel):
    """The third model (see the module docstring)."""

    per_cell = 1
    half_band = 1
    n_border = 2
    fd_border_columns = ("il", "iV")
    full_columns = ("il",)

    def __init__(self, n: int = 24, D: float = 0.5, V0: float = 0.2) -> None:
        self.N, self.D, self.V0 = n, D, V0
        self.size = n + 2
        self.il, self.iV = n, n + 1
        self.dy = 1.0 / n
        self.y = (np.arange(n) + 0.5) * self.dy
        self.mass = np.ones(self.size)
        self.mass[self.iV] = 0.0
        self.differential = self.mass > 0.0

    def state(self, t: float, l0: float = 1.0, amplitude: float = 0.5) -> np.ndarray:
        """The exact semi-discrete solution at ``t`` from ``l(0) = l0``."""
        length = l0 + self.V0 * t
        lam = 4.0 / self.dy**2 * math.sin(math.pi / (2 * self.N)) ** 2
        decay = math.exp(-self.D * lam * t / (l0 * length))
        u = 1.0 + amplitude * decay * np.cos(math.pi * self.y)
        return np.concatenate((u, [length, self.V0]))

    def rhs(self, z):
        out = np.empty(self.size)
        _residual(z, np.array([self.dy]), np.array([self.N]), np.array([self.D, self.V0]), out)
        return out

    def admissible(self, z):
        code = _admissible(z, np.zeros(1), np.array([self.N]), np.zeros(2))
        return ("", "non-finite", "density")[code]

    def remapped(self, z, mesh):
        return self, z.copy()                   # uniform in y: every length has this mesh

    def error_weights(self, y, rtol, atol):
        return rtol * np.abs(y) + atol

    def fd_steps(self, z):
        return 1.5e-8 * np.maximum(np.abs(z), 1.0)

    def border_entries(self):
        return np.array([self.il, self.il, self.iV]), np.array([self.iV, self.il, self.iV])

    def exact_rows(self):
        return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)

    def exact_values(self, fd_values):
        return np.zeros(0)

    def compiled_kernels(self):
        return CompiledKernels(_residual, _jacobian, _admissible, _weights,
                               np.array([self.dy]), np.array([self.N], dtype=np.int64),
                               np.array([self.D, self.V0]))


class UncompiledDiffusion(MovingDiffusion):
    """The same model without compiled kernels."""

    def compiled_kernels(self):
        return None


# ---------------------------------------------------------------------- the registry


def _axoplasm():
    p = Dimensionless(w=0.1, a=0.1, eps=0.1, Q=0.2, Qc=0.3, Qmu=0.03)
    return _initial_state(AxoplasmProblem(p, l0=5.0, t_end=1.0), SolverOptions(n_cells=24))


def _motors():
    p = Dimensionless(eps=1.0, Q=0.05)
    model = motor_model(p, MotorParameters(D=0.5, tau_c=2.0), 16)
    y = model.mesh.centers
    return model, initial_state(model, np.exp((p.Qmu - p.Q) * y**2),
                                1.0 + 0.05 * np.cos(np.pi * y), 1.0)


def _diffusion():
    model = MovingDiffusion()
    return model, model.state(0.0)


#: every model of the engine, with a start state and a time span for the runs below
MODELS = {"axoplasm": (_axoplasm, 2.0), "motors": (_motors, 1.0),
          "diffusion": (_diffusion, 1.0)}


def _start(name, compiled=True, method="esdirk3", rtol=1e-7, atol=1e-9):
    model, z0 = MODELS[name][0]()
    stepper = engine_stepper(model, rtol, atol, TABLEAUS[method], compiled)
    z, ok = stepper.consistent(z0)
    assert ok
    return model, stepper, z


def _run(stepper, model, z, t0, t_end, h, fixed=None, collapse=0.0, window=(0.0, math.inf)):
    """Advance from ``(t0, z)`` to ``t_end`` (or a window or collapse event); the code."""
    stepper.start(z, np.where(model.differential, model.rhs(z), 0.0), t0, h)
    while True:
        code = stepper.advance(t_end, t_end, collapse, *window, 1e-14, math.inf, fixed,
                               10**6)
        if code != ADVANCE_STEP or stepper.t >= t_end or \
                not window[0] <= stepper.z[model.il] <= window[1]:
            return code


def _dense(stepper, z):
    """The compiled Jacobian at ``z``, assembled from its band and border storage."""
    kern, (geo, dims, par) = stepper.kern, stepper.data
    f = np.zeros(z.size)
    kern[0](z, geo, dims, par, f)
    Jb, JB, JC, JD = (np.zeros_like(a) for a in stepper.jac)
    kern[1](z, f, geo, dims, par, Jb, JB, JC, JD, np.zeros(z.size), np.zeros(z.size))
    m, kl = Jb.shape[0], (Jb.shape[1] - 1) // 2
    dense = np.zeros((z.size, z.size))
    for r in range(m):
        for k in range(2 * kl + 1):
            if 0 <= r + k - kl < m:
                dense[r, r + k - kl] = Jb[r, k]
    dense[:m, m:], dense[m:, :m], dense[m:, m:] = JB, JC, JD
    return dense


# ---------------------------------------------------------------------- the contract

@pytest.mark.parametrize("name", MODELS)
def test_compiled_residual_is_the_models_residual(name):
    model, stepper, z = _start(name)
    f = np.zeros(z.size)
    stepper.kern[0](z, *stepper.data, f)
    np.testing.assert_allclose(f, model.rhs(z), rtol=1e-13, atol=1e-13 * np.abs(f).max())


@pytest.mark.parametrize("name", MODELS)
def test_compiled_jacobian_against_coloured_differences(name):
    """The model's compiled Jacobian (exact for the axoplasm and the diffusion, differences
    for the motors) against the engine's coloured forward differences of the model's
    residual, in the pattern the model declares: they agree to the differences' error
    (``~ sqrt(machine eps)`` of the entries' scale)."""
    model, stepper, z = _start(name)
    z = z + 1e-3 * np.where(model.differential, np.abs(z), 0.0)   # off the consistent state
    compiled = _dense(stepper, z)
    differences = model.jacobian(z).toarray()
    scale = np.abs(differences).max()
    np.testing.assert_allclose(compiled, differences, rtol=1e-4, atol=1e-6 * scale)


@pytest.mark.parametrize("method", ["esdirk3", "trbdf2"])
@pytest.mark.parametrize("name", MODELS)
def test_reference_and_compiled_steppers_take_the_same_steps(name, method):
    """Both steppers of the engine on the same model: the same accepted steps (to a few,
    from round-off in Newton's stopping test) and the same state to well within the
    tolerance."""
    runs = []
    for compiled in (False, True):
        model, stepper, z = _start(name, compiled, method)
        assert isinstance(stepper, CompiledStepper if compiled else ReferenceStepper)
        assert _run(stepper, model, z, 0.0, MODELS[name][1], 1e-4) == ADVANCE_STEP
        runs.append((stepper.stats.steps, stepper.z, model.error_weights(stepper.z, 1e-7,
                                                                         1e-9)))
    (n_ref, z_ref, w), (n_fast, z_fast, _) = runs
    assert abs(n_fast - n_ref) <= max(2, 0.03 * n_ref)
    finite = np.isfinite(w)
    assert np.max(np.abs(z_fast - z_ref)[finite] / w[finite]) < 1.0


@pytest.mark.parametrize("method, order", [("esdirk3", 3), ("trbdf2", 2)])
@pytest.mark.parametrize("name", MODELS)
def test_order_in_time_with_fixed_steps(name, method, order):
    """From a state past the initial layer (an adaptive run over the model's span),
    halving a fixed step divides the change of the differential unknowns by about
    ``2^order`` (self-convergence; Newton converged far below the differences; the
    diffusion against its exact solution below)."""
    span = MODELS[name][1]
    model, stepper, z = _start(name, method=method)
    _run(stepper, model, z, 0.0, span, 1e-4)
    later, ends = stepper.z.copy(), []
    for n_steps in (8, 16, 32):
        h = 0.25 * span / n_steps
        _, stepper, _ = _start(name, method=method, rtol=1e-11, atol=1e-13)
        _run(stepper, model, later, span, 1.25 * span, h, fixed=h)
        ends.append(stepper.z[model.differential])
    observed = math.log2(np.linalg.norm(ends[0] - ends[1]) / np.linalg.norm(ends[1] - ends[2]))
    assert observed == pytest.approx(order, abs=0.15)


@pytest.mark.parametrize("name", MODELS)
def test_restart_from_an_intermediate_state(name):
    """A fresh stepper started from the state the run reached at half time ends where the
    unbroken run ends, within the tolerance."""
    model, stepper, z = _start(name)
    t_end = MODELS[name][1]
    _run(stepper, model, z, 0.0, t_end, 1e-4)
    whole = stepper.z.copy()
    model, first, z = _start(name)
    _run(first, model, z, 0.0, t_end / 2, 1e-4)
    model, second, _ = _start(name)
    z_half, ok = second.consistent(first.z)
    assert ok
    _run(second, model, z_half, t_end / 2, t_end, first.h)
    w = model.error_weights(whole, 1e-7, 1e-9)
    finite = np.isfinite(w)
    assert second.t == pytest.approx(t_end, rel=1e-12)
    assert np.max(np.abs(second.z - whole)[finite] / w[finite]) < 10.0


@pytest.mark.parametrize("compiled", [False, True])
@pytest.mark.parametrize("name", MODELS)
def test_a_length_leaving_the_window_stops_the_loop(name, compiled):
    """The regrid event: the loop returns at the first accepted step whose length leaves
    ``[l_low, l_high]``, before the target."""
    model, stepper, z = _start(name, compiled)
    length = float(z[model.il])
    rate = float(model.rhs(z)[model.il])
    assert rate != 0.0
    window = (0.0, length * (1 + 1e-6)) if rate > 0 else (length * (1 - 1e-6), math.inf)
    code = _run(stepper, model, z, 0.0, MODELS[name][1], 1e-6, window=window)
    assert code == ADVANCE_STEP and stepper.t < MODELS[name][1]
    assert not window[0] <= stepper.z[model.il] <= window[1]
    assert stepper.stats.steps >= 1


# ---------------------------------------------------------------------- the third model

@pytest.mark.parametrize("compiled", [False, True])
@pytest.mark.parametrize("method", ["esdirk3", "trbdf2"])
def test_the_diffusion_meets_its_exact_solution(method, compiled):
    """Adaptive steps at rtol = 1e-7: the error against the exact semi-discrete solution is
    of the order of the tolerance."""
    model, stepper, z = _start("diffusion", compiled, method)
    _run(stepper, model, z, 0.0, 1.0, 1e-4)
    exact = model.state(1.0)
    assert np.max(np.abs(stepper.z - exact)) < 20 * 1e-7 * np.abs(exact).max()


@pytest.mark.parametrize("method, order", [("esdirk3", 3), ("trbdf2", 2)])
def test_the_diffusions_error_falls_with_the_order_of_the_tableau(method, order):
    """Fixed steps against the exact solution (Newton converged far below the error)."""
    errors = []
    for n_steps in (10, 20, 40, 80):
        model, stepper, z = _start("diffusion", method=method, rtol=1e-11, atol=1e-13)
        _run(stepper, model, z, 0.0, 1.0, 1.0 / n_steps, fixed=1.0 / n_steps)
        errors.append(np.max(np.abs(stepper.z - model.state(1.0))))
    for coarse, fine in zip(errors, errors[1:], strict=False):
        assert math.log2(coarse / fine) == pytest.approx(order, abs=0.2)


@pytest.mark.parametrize("compiled", [False, True])
def test_a_shrinking_domain_collapses_at_the_exact_time(compiled):
    """``l = 1 - 0.2 t`` falls below 0.5 at t = 2.5: the loop stops at the first step past
    it, and the crossing interpolated within that step is exact (``l`` is linear)."""
    model = MovingDiffusion(V0=-0.2)
    stepper = engine_stepper(model, 1e-7, 1e-9, TABLEAUS["esdirk3"], compiled)
    z, ok = stepper.consistent(model.state(0.0))
    assert ok
    code = _run(stepper, model, z, 0.0, 10.0, 1e-4, collapse=0.5)
    assert code == ADVANCE_COLLAPSE
    l_old, t_old, length, t = stepper.l_old, stepper.t_old, stepper.z[model.il], stepper.t
    crossing = t_old + (l_old - 0.5) / (l_old - length) * (t - t_old)
    assert t_old < 2.5 <= t and crossing == pytest.approx(2.5, rel=1e-10)


def test_a_model_without_compiled_kernels_runs_the_reference_stepper():
    """Never another model's equations: without kernels the engine picks the reference
    stepper, and a compiled one is refused by name."""
    model = UncompiledDiffusion()
    assert isinstance(engine_stepper(model, 1e-7, 1e-9, TABLEAUS["esdirk3"]), ReferenceStepper)
    with pytest.raises(ValueError, match="supplies no compiled kernels"):
        CompiledStepper(model, 1e-7, 1e-9, TABLEAUS["esdirk3"])
    stepper = engine_stepper(model, 1e-7, 1e-9, TABLEAUS["esdirk3"])
    z, _ = stepper.consistent(model.state(0.0))
    _run(stepper, model, z, 0.0, 1.0, 1e-4)
    assert np.max(np.abs(stepper.z - model.state(1.0))) < 20 * 1e-7 * 1.5
