"""Linear stability of static states: the linearised free-boundary problem.

In ``y = x / l(t)`` (Appendix B) the time-dependent problem, Eqs. eq:evol:matter and
eq:evol:momentum with Eq. eq:BC:evol:1:sigma, reads for ``u = log rho`` at fixed ``y``

    u_t = y (dl/dt) u_x + exp(-u) [eps (1 - exp(u)) - j_x],   j = rho (v - (1 - w) u_x),
    w v_xx - a v = (1 - w) u_x,   d(log l)/dt = (dl/dt) / l,   dl/dt = j(l) / rho(l),

with ``v(0) = 0``, ``u_x(0) = 0``, ``v_x(l) = Q - Qc`` and ``u(l) = Qmu - Q``.  On the
Chebyshev mesh of the static state the dynamic unknowns are ``u`` at the interior points and
``log l`` (the tip position perturbed with the fields); ``u(0)`` (Neumann condition),
``u(l)``, ``v`` and ``j`` are eliminated exactly (a linear solve for ``v``), which gives the
semi-discrete system ``d' = f(d)`` of :class:`FreeBoundarySystem`.  Its Jacobian at the
static state, computed to round-off by complex-step differentiation, has the eigenvalues of
the linearised problem; the leading one (largest real part) gives the relaxation rate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, Status, physical_kinds
from .collocation import Resolution, flux, momentum_velocity, single_threaded
from .mesh import ChebyshevMesh
from .static import StaticSolution, solve_static

__all__ = ["FreeBoundarySystem", "StabilityResult", "static_stability"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class FreeBoundarySystem:
    """Semi-discrete free-boundary problem ``d' = f(d)``, ``d = [u_1..u_{n-1}, log l]``.

    Parameters
    ----------
    p : Dimensionless
        Parameters (``p.Q`` is the tip load).
    mesh : ChebyshevMesh
        Collocation mesh in ``y = x / l``.
    """

    p: Dimensionless
    mesh: ChebyshevMesh

    def fields(self, d: Array) -> tuple[Array, Array, Array, complex]:
        """``(u, v, j, l)`` at all points from the dynamic unknowns (complex-safe)."""
        p, mesh = self.p, self.mesh
        m = mesh.n + 1
        length = np.exp(d[-1])
        u = np.empty(m, dtype=np.result_type(d, float))
        u[1:-1] = d[:-1]
        u[-1] = p.Qmu - p.Q
        u[0] = -(mesh.Dy[0, 1:] @ u[1:]) / mesh.Dy[0, 0]
        v = momentum_velocity(p, mesh, length, u, p.dQ)
        j = flux(p, mesh, length, u, v, 0.0)
        return u, v, j, length

    def rhs(self, d: Array) -> Array:
        """Time derivative ``f(d)`` of the dynamic unknowns (module docstring)."""
        mesh, eps = self.mesh, self.p.eps
        u, _, j, length = self.fields(d)
        ldot = j[-1] * np.exp(-u[-1])
        ux = mesh.Dy @ u / length
        ut = mesh.y * ldot * ux + np.exp(-u) * (eps * (1.0 - np.exp(u)) - mesh.Dy @ j / length)
        return np.concatenate([ut[1:-1], [ldot / length]])

    def jacobian(self, d: Array) -> Array:
        """``df/dd`` by complex-step differentiation (exact to round-off)."""
        h = 1e-30
        cols = []
        for k in range(d.size):
            dk = d.astype(complex)
            dk[k] += 1j * h
            cols.append(self.rhs(dk).imag / h)
        return np.column_stack(cols)

    def state_of(self, solution: StaticSolution) -> Array:
        """Dynamic unknowns of a static solution on this mesh."""
        return np.concatenate([np.log(solution.rho[1:-1]), [math.log(solution.length)]])


@dataclass(frozen=True)
class StabilityResult(SolverResult):
    """Eigenvalues of the linearised free-boundary problem at a static state.

    Attributes
    ----------
    eigenvalues : ndarray of complex
        All eigenvalues, sorted by decreasing real part.
    leading_rate : float
        ``-max Re(lambda)``: the relaxation rate of the slowest mode (positive when stable).
    stable : bool
        True when every eigenvalue has a negative real part.
    length : float
        Static length at the equilibrium of the semi-discrete system.
    status, message : Status, str
        Outcome (a failed static solve is passed on).
    leading_mode : ndarray
        Eigenvector of the leading eigenvalue, ``[u_1..u_{n-1}, log l]`` normalised to a unit
        ``log l`` component when it has one.
    """

    PHYSICAL = physical_kinds(lengths=("length",), times=("relaxation_time",))

    eigenvalues: NDArray[np.complex128] = field(repr=False)
    leading_rate: float
    stable: bool
    length: float
    status: Status
    message: str
    leading_mode: NDArray[np.complex128] = field(repr=False)

    @property
    def relaxation_time(self) -> float:
        """``1 / leading_rate``: the slowest mode's relaxation time (``inf`` when not stable,
        NaN when the solve failed)."""
        if not self.success:
            return math.nan
        return 1.0 / self.leading_rate if self.leading_rate > 0 else math.inf

    @property
    def n_unstable(self) -> int:
        """Number of eigenvalues with a non-negative real part."""
        return int(np.sum(self.eigenvalues.real >= 0))

    @property
    def leading_eigenvalue(self) -> complex:
        """The eigenvalue of largest real part (NaN when failed)."""
        return complex(self.eigenvalues[0]) if self.eigenvalues.size else complex(math.nan)


def _failed(status: Status, message: str) -> StabilityResult:
    e = np.empty(0, dtype=complex)
    return StabilityResult(e, math.nan, False, math.nan, status, message, e)


def static_stability(p: Dimensionless, solution: StaticSolution | None = None,
                     **opts: object) -> StabilityResult:
    """Linear stability of the static state at the load ``p.Q``.

    Parameters
    ----------
    p : Dimensionless
        Parameters; the static state exists for ``Qmu < Q < Q_s``.
    solution : StaticSolution, optional
        The static state (solved with ``opts`` when not given).
    **opts
        :class:`~neurogel.axoplasm.collocation.Resolution` options.

    Returns
    -------
    StabilityResult
        Eigenvalues, leading relaxation rate and stability.

    Notes
    -----
    The equilibrium of the semi-discrete system is refined by Newton's method from the static
    solution (they agree to the collocation error) before linearising.

    Examples
    --------
    >>> r = static_stability(Dimensionless(eps=1e-2, Q=0.04), n=32)
    >>> r.stable, r.leading_rate > 0
    (True, True)
    """
    res = Resolution.from_options(**opts)
    if solution is None:
        solution = solve_static(p, **opts)
    elif solution.params != p:
        raise ValueError("solution must be the static state of the parameters p")
    if not solution.success or solution.mesh is None:
        return _failed(solution.status, solution.message)
    system = FreeBoundarySystem(p, solution.mesh)
    d = system.state_of(solution)
    with single_threaded(), np.errstate(all="ignore"):
        size = previous = math.inf
        for _ in range(res.max_iter):
            J = system.jacobian(d)
            step = np.linalg.solve(J, -system.rhs(d))
            d = d + step
            if not np.all(np.isfinite(d)):
                return _failed(Status.NON_FINITE, MESSAGES[Status.NON_FINITE])
            previous, size = size, float(np.max(np.abs(step)) / (1.0 + np.max(np.abs(d))))
            if size < res.tol or (size < 1e-6 and size > 0.25 * previous):
                break  # converged, or at the round-off floor (as in collocation.newton)
        else:
            return _failed(Status.CONVERGENCE_FAILURE, MESSAGES[Status.CONVERGENCE_FAILURE]
                           + " The semi-discrete equilibrium was not reached.")
        J = system.jacobian(d)
        values, vectors = np.linalg.eig(J)
    order = np.argsort(-values.real)
    values, vectors = values[order], vectors[:, order]
    mode = vectors[:, 0]
    if abs(mode[-1]) > 1e-12 * np.max(np.abs(mode)):
        mode = mode / mode[-1]
    lead = float(values[0].real)
    return StabilityResult(values, -lead, lead < 0.0, math.exp(d[-1]), Status.SUCCESS,
                           MESSAGES[Status.SUCCESS], mode)
