"""Collocation of the steady axoplasm problem and its Newton solver.

In the frame moving with the tip at constant velocity ``V``, the steady fields on
``0 < x < l`` solve Eqs. Model_final_sim_nd with ``u = log rho`` and the microtubule flux
relative to the tip, ``J = rho (v - V) - (1 - w) rho'``, as a third field:

    (1 - w) u' = v - V - J exp(-u)                  (definition of J)
    J' = eps (1 - exp(u))                           (Eq. Model_final_sim_nd_2, steady)
    w v'' - (1 + a) v + V + J exp(-u) = 0           (Eq. Model_final_sim_nd_1 with u')

with Eq. Model_final_BC_sim_nd, ``v(0) = 0``, ``u'(0) = 0`` (that is ``J(0) = -V rho(0)``),
``v'(l) = Q - Qc``, ``u(l) = Qmu - Q``, and the Stefan condition Eq. Stefan_condition_nd,
which in the tip frame reads ``J(l) = 0``.  Only first derivatives of ``u`` and ``J`` appear,
so the round-off floor of the collocation grows like ``n^2``, not ``n^4``; and
``J(l) - J(0) = eps int (1 - rho)`` is the mass balance, which fixes the static length.

* ``V = 0`` and ``l`` unknown: a static state (Eq. static_syst).
* ``l`` very large and ``V`` unknown: the travelling wave; the truncated end carries the
  base conditions, which the decaying far field meets up to ``exp(-k l)``.
* ``V = 0``, ``l`` fixed and ``Q`` unknown: a point ``Q(l)`` of the static branch; with ``l``
  very large it is the stalling threshold, the root of the wave velocity.

The unknown vector is ``z = [u_0..u_n, v_0..v_n, J_0..J_n, theta]`` with ``theta`` one of
``log l``, ``V`` or ``Q - Qmu`` (only ``Q - Qmu`` and ``Qc - Qmu`` matter).  Lengths are
handled in ``y = x / l`` (Appendix B, Eqs. eq:evol:matter and eq:evol:momentum) on a
:class:`~neurogel.axoplasm.mesh.ChebyshevMesh`.
"""

from __future__ import annotations

import contextlib
import enum
import functools
import math
from collections.abc import Iterator
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import lapack
from threadpoolctl import LibController, ThreadpoolController

from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, Status
from .mesh import ChebyshevMesh, chebyshev_matrix

__all__ = ["Unknown", "Fields", "SteadySystem", "NewtonResult", "newton", "decay_rates",
           "far_field_decay_rate", "tip_scale", "Resolution", "momentum_velocity",
           "flux", "layer_guess", "stress", "single_threaded"]

Array = NDArray[np.float64]


class Unknown(enum.Enum):
    """Which scalar closes the steady system."""

    LENGTH = "length"
    VELOCITY = "velocity"
    LOAD = "load"


@dataclass(frozen=True)
class Fields:
    """The fields and scalars held by an unknown vector (see :meth:`SteadySystem.split`)."""

    u: Array
    v: Array
    J: Array
    length: float
    V: float
    dQ: float


@dataclass(frozen=True)
class SteadySystem:
    """Discrete residual and Jacobian of the steady problem (module docstring).

    Parameters
    ----------
    p : Dimensionless
        Parameters; ``p.Q`` is used unless the load is the unknown.
    mesh : ChebyshevMesh
        Collocation mesh in ``y = x / l``.
    unknown : Unknown
        The scalar unknown ``theta``.
    length : float
        Domain length, used unless the length is the unknown.
    velocity : float
        Frame velocity ``V``, used unless the velocity is the unknown.
    load_slope : float
        With the velocity the unknown, the tip load follows it: ``Q = p.Q + load_slope V``
        (``p.Q`` is then the load at ``V = 0``).  The growth cone's law (Eq. velocity_cone)
        is ``Q = Q_gc - C V``, so the coupled wave of the whole neurite is one system
        (:func:`neurogel.axoplasm.waves.solve_travelling_wave` with ``load_slope``).  0 (a
        fixed load) for the other unknowns.
    """

    p: Dimensionless
    mesh: ChebyshevMesh
    unknown: Unknown
    length: float = math.nan
    velocity: float = 0.0
    load_slope: float = 0.0

    def __post_init__(self) -> None:
        if self.load_slope != 0.0 and self.unknown is not Unknown.VELOCITY:
            raise ValueError("a load that follows the velocity needs the velocity unknown, "
                             f"not the {self.unknown.value}")

    @property
    def size(self) -> int:
        """Number of unknowns, ``3 (n + 1) + 1``."""
        return 3 * (self.mesh.n + 1) + 1

    def split(self, z: Array) -> Fields:
        """The fields and scalars of the unknown vector ``z``."""
        m = self.mesh.n + 1
        length, V, dQ = self._scalars(float(z[-1]))
        return Fields(z[:m], z[m:2 * m], z[2 * m:3 * m], length, V, dQ)

    def _scalars(self, theta: float) -> tuple[float, float, float]:
        """``(length, V, Q - Qmu)`` when the scalar unknown is ``theta``."""
        if self.unknown is Unknown.LENGTH:
            return math.exp(theta), self.velocity, self.p.dQ
        if self.unknown is Unknown.VELOCITY:
            return self.length, theta, self.dQ_at(theta)
        return self.length, self.velocity, theta

    def dQ_at(self, V: float) -> float:
        """``Q - Qmu`` when the frame moves at ``V``: ``p.dQ``, plus ``load_slope V`` for a
        load that follows the velocity."""
        return self.p.dQ + self.load_slope * V

    def pack(self, u: Array, v: Array, J: Array, length: float, V: float, dQ: float) -> Array:
        """Inverse of :meth:`split`."""
        theta = {Unknown.LENGTH: math.log(length), Unknown.VELOCITY: V, Unknown.LOAD: dQ}
        return np.concatenate([u, v, J, [theta[self.unknown]]])

    def residual(self, z: Array) -> Array:
        """Residual ``F(z)``, shape ``(size,)``: rows of ``u``, ``v``, ``J``, then ``J(l)``."""
        p, mesh = self.p, self.mesh
        m = mesh.n + 1
        length, V, dQ = self._scalars(float(z[-1]))
        u, v, J = z[:m], z[m:2 * m], z[2 * m:3 * m]
        derivatives = z[:3 * m].reshape(3, m) @ mesh.Dy.T  # u_y, v_y, J_y in one product
        Je = J * np.exp(-u)
        F = np.empty(3 * m + 1)
        F[:m] = ((1 - p.w) / length) * derivatives[0] - (v - V) + Je
        F[m:2 * m] = (p.w / length**2) * (mesh.Dyy @ v) - (1 + p.a) * v + V + Je
        F[2 * m:3 * m] = derivatives[2] / length - p.eps * (1.0 - np.exp(u))
        F[m - 1] = u[-1] + dQ
        F[m] = v[0]
        F[2 * m - 1] = derivatives[1, -1] / length - (dQ - p.dQc)
        F[2 * m] = J[0] + V * np.exp(u[0])
        F[-1] = J[-1]
        return F

    def jacobian(self, z: Array) -> Array:
        """Analytic Jacobian ``dF/dz``, shape ``(size, size)``."""
        p, mesh = self.p, self.mesh
        f = self.split(z)
        u, v, J, V = f.u, f.v, f.J, f.V
        w, m = p.w, mesh.n + 1
        D1, D2 = mesh.Dy / f.length, mesh.Dyy / f.length**2
        eu = np.exp(-u)
        Je = J * eu
        iu, iv, iJ = slice(0, m), slice(m, 2 * m), slice(2 * m, 3 * m)
        K = np.zeros((self.size, self.size))
        d = np.arange(m)
        K[iu, iu] = (1 - w) * D1
        K[d, d] -= Je
        K[d, m + d] = -1.0
        K[d, 2 * m + d] = eu
        K[m + d, d] = -Je
        K[iv, iv] = w * D2
        K[m + d, m + d] -= 1 + p.a
        K[m + d, 2 * m + d] = eu
        K[2 * m + d, d] = p.eps / eu
        K[iJ, iJ] = D1
        # boundary rows
        ru, rv0, rv1, rJ = m - 1, m, 2 * m - 1, 2 * m
        for r in (ru, rv0, rv1, rJ):
            K[r, :] = 0.0
        K[ru, m - 1] = 1.0
        K[rv0, m] = 1.0
        K[rv1, iv] = D1[-1]
        K[rJ, 2 * m] = 1.0
        K[rJ, 0] = V * np.exp(u[0])
        K[-1, 3 * m - 1] = 1.0
        col = np.zeros(self.size)
        if self.unknown is Unknown.LENGTH:  # theta = log l: d/dtheta of D1 f is -D1 f
            col[iu] = -(1 - w) * (D1 @ u)
            col[iv] = -2.0 * w * (D2 @ v)
            col[iJ] = -(D1 @ J)
            col[[ru, rv0, rJ]] = 0.0
            col[rv1] = -(D1 @ v)[-1]
        elif self.unknown is Unknown.VELOCITY:
            col[iu] = 1.0
            col[iv] = 1.0
            col[rv0] = 0.0
            col[ru], col[rv1] = self.load_slope, -self.load_slope  # the rows of dQ
            col[rJ] = np.exp(u[0])
        else:
            col[ru] = 1.0
            col[rv1] = -1.0
        K[:, -1] = col
        return K

    @functools.cached_property
    def _flux_operator_inverse(self) -> Array:
        """Inverse of ``M0``: ``Dy`` with its first row replaced by ``e_0`` (the flux rows of
        the Jacobian are ``diag(1, 1/l, ..., 1/l) M0``, whatever the unknown).

        ``Dy = diag(1 / y_s) Ds`` with the Chebyshev matrix ``Ds`` of the degree, so
        ``M0^-1 = M0s^-1 diag(1, y_s[1:])`` with the degree's cached :func:`_integration`.
        """
        Ds = chebyshev_matrix(self.mesh.n)[1]
        stretch = Ds[:, 0] / self.mesh.Dy[:, 0]  # y_s: no entry of this column of Ds is 0
        stretch[0] = 1.0
        return _integration(self.mesh.n) * stretch[None, :]

    @functools.cached_property
    def _fixed_length_operators(self) -> _Operators:
        """The :class:`_Operators` of a system whose length is not the unknown."""
        return self._operators(self.length)

    def _operators(self, length: float) -> _Operators:
        """Length-dependent blocks of the Jacobian shared by :meth:`factorise` and its solve."""
        m = self.mesh.n + 1
        D1 = self.mesh.Dy / length
        scale = np.full(m, length)
        scale[0] = 1.0
        velocity_rows = (self.p.w / length**2) * self.mesh.Dyy
        velocity_rows.flat[::m + 1] -= 1.0 + self.p.a
        velocity_rows[0] = 0.0
        velocity_rows[0, 0] = 1.0
        velocity_rows[-1] = D1[-1]
        lu, piv, info = lapack.dgetrf(velocity_rows, overwrite_a=True)
        green = None
        if info == 0:
            inverse, info = lapack.dgetri(lu, piv, overwrite_lu=True)
            green = inverse if info == 0 else None
        return _Operators(D1, self._flux_operator_inverse * scale[None, :], green)

    def factorise(self, z: Array) -> ReducedFactors | None:
        """LU factorisation of :meth:`jacobian` at ``z`` after eliminating ``J`` and ``v``.

        Two block eliminations, each through a bounded inverse, leave a dense system of the
        ``n + 2`` unknowns ``(du, dtheta)`` instead of ``3 (n + 1) + 1``:

        * the flux rows couple ``J`` to ``u`` through a diagonal and to ``theta`` only, and
          their operator is ``diag(1, 1/l, ..., 1/l) M0`` with the constant inverse of ``M0``
          (:attr:`_flux_operator_inverse`, an indefinite integral), so
          ``dJ = y - X_u du - X_theta dtheta``;
        * ``v`` enters the ``v`` rows through ``w D2 - (1 + a)`` with its two boundary rows,
          the same at every iterate of a given length; with its inverse ``G`` (the Green's
          operator of Eq. Model_final_sim_nd_1, kept in :class:`_Operators`)
          ``dv = G (r_v - S_vu du - S_vtheta dtheta)``.

        What remains are the ``u`` rows and the Stefan row; their matrix costs one product of
        ``G`` with the ``n + 2`` columns of ``(S_vu, S_vtheta)``.  Returns None when it is
        singular.
        """
        p, m = self.p, self.mesh.n + 1
        f = self.split(z)
        u, J, length = f.u, f.J, f.length
        ops = (self._operators(length) if self.unknown is Unknown.LENGTH
               else self._fixed_length_operators)
        if ops.green is None:
            return None
        e_minus = np.exp(-u)
        e_plus = np.exp(u)
        Je = J * e_minus
        source = p.eps * e_plus  # d(flux row)/du, a diagonal; its row 0 is J(0) + V rho(0)
        source[0] = f.V * e_plus[0]
        # back: the blocks G S_vu (rows :m, filled below) and X_u (rows m:) giving dv and dJ
        # from du; back_theta their coefficients of dtheta
        back, back_theta = np.empty((2 * m, m)), np.empty(2 * m)
        X_u = back[m:]
        np.multiply(ops.flux_inverse, source, out=X_u)
        u_theta, v_theta, J_theta = self._theta_column(f, ops, e_plus[0])
        X_theta = back_theta[m:]
        np.matmul(ops.flux_inverse, J_theta, out=X_theta)
        flux_in_u = e_minus.copy()  # coefficient of J_i in the u rows (none in the tip row)
        flux_in_u[-1] = 0.0
        flux_in_v = e_minus.copy()  # and in the v rows (none in the two boundary rows)
        flux_in_v[0] = flux_in_v[-1] = 0.0
        S_v = np.empty((m, m + 1))  # the v rows' blocks of (du, dtheta)
        np.multiply(X_u, -flux_in_v[:, None], out=S_v[:, :m])
        S_v.reshape(-1)[m + 2::m + 2][:m - 2] -= Je[1:-1]  # the diagonal of the du block
        np.subtract(v_theta, flux_in_v * X_theta, out=S_v[:, m])
        GS = ops.green @ S_v
        back[:m] = GS[:, :m]
        back_theta[:m] = GS[:, m]
        M = np.empty((m + 1, m + 1))
        rows = M[:m - 1, :m]
        np.multiply(ops.D1[:-1], 1 - p.w, out=rows)
        rows -= flux_in_u[:-1, None] * X_u[:-1]
        rows += GS[:-1, :m]
        M.reshape(-1)[:(m - 1) * (m + 2):m + 2] -= Je[:-1]  # the diagonal of those rows
        M[:m - 1, m] = u_theta[:-1] - flux_in_u[:-1] * X_theta[:-1] + GS[:-1, m]
        M[m - 1] = 0.0
        M[m - 1, m - 1], M[m - 1, m] = 1.0, u_theta[-1]
        M[m, :m], M[m, m] = -X_u[-1], -X_theta[-1]
        lu, piv, info = lapack.dgetrf(M, overwrite_a=True)
        if info != 0:
            return None
        return ReducedFactors(lu, piv, ops, back, back_theta, flux_in_u, flux_in_v, m)

    def _theta_column(self, f: Fields, ops: _Operators, rho_base: float
                      ) -> tuple[Array, Array, Array]:
        """Column ``dF/dtheta`` of :meth:`jacobian` split into its ``u``, ``v`` and ``J`` rows."""
        m, w = self.mesh.n + 1, self.p.w
        if self.unknown is Unknown.LENGTH:  # theta = log l: d/dtheta of D1 f is -D1 f
            u_theta = -(1 - w) * (ops.D1 @ f.u)
            u_theta[-1] = 0.0
            v_theta = -2.0 * w * (self.mesh.Dyy @ f.v) / f.length**2
            v_theta[0], v_theta[-1] = 0.0, -(ops.D1[-1] @ f.v)
            J_theta = -(ops.D1 @ f.J)
            J_theta[0] = 0.0
        elif self.unknown is Unknown.VELOCITY:
            u_theta, v_theta, J_theta = np.ones(m), np.ones(m), np.zeros(m)
            v_theta[0] = 0.0
            u_theta[-1], v_theta[-1] = self.load_slope, -self.load_slope  # the rows of dQ
            J_theta[0] = rho_base
        else:
            u_theta, v_theta, J_theta = np.zeros(m), np.zeros(m), np.zeros(m)
            u_theta[-1], v_theta[-1] = 1.0, -1.0
        return u_theta, v_theta, J_theta


@dataclass(frozen=True)
class _Operators:
    """Blocks of the Jacobian that depend on the length only.

    ``D1 = Dy / l``; ``flux_inverse`` is the inverse of the flux rows' operator on ``J``;
    ``green`` the inverse of the ``v`` rows' operator on ``v``, ``w D2 - (1 + a)`` with its
    boundary rows ``v(0)`` and ``v'(l)`` (None when that operator is singular).
    """

    D1: Array
    flux_inverse: Array
    green: Array | None


@dataclass(frozen=True)
class ReducedFactors:
    """Solver for ``K dz = r`` from :meth:`SteadySystem.factorise` (block elimination).

    ``back`` stacks ``G S_vu`` and ``X_u``, the blocks giving ``dv`` and ``dJ`` from ``du``;
    ``back_theta`` their coefficients of ``dtheta``.
    """

    lu: Array
    piv: Array
    ops: _Operators
    back: Array
    back_theta: Array
    flux_in_u: Array
    flux_in_v: Array
    m: int

    def solve(self, r: Array) -> Array:
        """``dz`` with ``K dz = r``."""
        m, ops = self.m, self.ops
        y = ops.flux_inverse @ r[2 * m:3 * m]
        ru = r[:m] - self.flux_in_u * y
        g = ops.green @ (r[m:2 * m] - self.flux_in_v * y)
        b = np.empty(m + 1)
        b[:m - 1] = ru[:-1] + g[:-1]
        b[m - 1], b[m] = ru[-1], r[-1] - y[-1]
        s, _ = lapack.dgetrs(self.lu, self.piv, b)
        du, dtheta = s[:m], s[m]
        t = self.back @ du + self.back_theta * dtheta
        dz = np.empty_like(r)
        dz[:m] = du
        dz[m:2 * m] = g - t[:m]
        dz[2 * m:3 * m] = y - t[m:]
        dz[-1] = dtheta
        return dz


@functools.lru_cache(maxsize=64)
def _integration(n: int) -> Array:
    """Inverse of the Chebyshev matrix of degree ``n`` with its first row replaced by
    ``e_0``: the indefinite integral from ``s = 0`` (read-only: cached per degree)."""
    M = np.array(chebyshev_matrix(n)[1])
    M[0] = 0.0
    M[0, 0] = 1.0
    inverse = np.linalg.inv(M)
    inverse.flags.writeable = False
    return inverse


@dataclass(frozen=True)
class DenseLU:
    """LU factors of a dense Jacobian (systems without a structured :meth:`factorise`)."""

    lu: Array
    piv: Array

    @classmethod
    def of(cls, K: Array) -> DenseLU | None:
        """Factorise ``K``; None when it is singular."""
        lu, piv, info = lapack.dgetrf(K, overwrite_a=True)
        return None if info != 0 else cls(lu, piv)

    def solve(self, r: Array) -> Array:
        """``dz`` with ``K dz = r``."""
        return lapack.dgetrs(self.lu, self.piv, r)[0]


@functools.cache
def _blas_libraries() -> tuple[LibController, ...]:
    """The BLAS libraries loaded in this process (looked up once)."""
    return tuple(ThreadpoolController().select(user_api="blas").lib_controllers)


@contextlib.contextmanager
def single_threaded() -> Iterator[None]:
    """Context in which BLAS runs on one thread.

    The dense systems here have a few hundred unknowns: a threaded LU is slower on them, and
    much slower when the cores are shared.  Only libraries not already on one thread are
    changed, and they get their thread count back on exit.
    """
    changed = [(lib, count) for lib in _blas_libraries()
               if (count := lib.get_num_threads()) != 1]
    for lib, _ in changed:
        lib.set_num_threads(1)
    try:
        yield
    finally:
        for lib, count in changed:
            lib.set_num_threads(count)


@dataclass(frozen=True)
class NewtonResult(SolverResult):
    """Outcome of :func:`newton`: the iterate, status, message, counts and final norms."""

    z: Array
    status: Status
    message: str
    iterations: int
    residual: float
    step: float
    #: the factorisation of the last Jacobian used (to start a neighbouring solve from)
    factors: object | None = field(default=None, repr=False, compare=False)


#: A reused factorisation is kept while each step shrinks the previous one by this factor.
_CHORD_CONTRACTION = 0.1
#: A chord iteration converges only far below ``tol``: its error is linear, not quadratic, in
#: the step, so the iteration continues until the error it leaves is this fraction of ``tol``.
_CHORD_MARGIN = 1e-3


def newton(system: SteadySystem, z0: Array, tol: float = 1e-9, max_iter: int = 40,
           max_theta_step: float = math.inf, factors: object | None = None,
           final_residual: bool = True) -> NewtonResult:
    """Damped simplified Newton iteration on ``system`` from ``z0``.

    The LU factorisation of the Jacobian (:meth:`SteadySystem.factorise`, a dense LU for
    other systems) is reused across iterations (chord steps) while each step is at most
    :data:`_CHORD_CONTRACTION` of the previous one and lowers the residual; otherwise the
    Jacobian is refactorised at the current iterate and a full Newton step is taken.
    ``max_iter`` bounds the number of factorisations (``iterations`` counts every step).

    Converged when a full Newton step, relative to ``1 + max|z|``, falls below ``tol``; after
    a chord step of size ``s`` that contracted by ``c`` (the ratio to the step before it,
    at most :data:`_CHORD_CONTRACTION`) when the error it leaves, ``c s / (1 - c)``, is below
    ``_CHORD_MARGIN * tol`` (the stopping rule of simplified Newton in Hairer & Wanner,
    *Solving Ordinary Differential Equations II*, Sec. IV.8), or when the step is below
    ``tol`` once the chord steps no longer contract; or when a full Newton step has reached
    the round-off floor of the collocation operators: below ``1e-6`` and no longer shrinking
    (the fast-converging steps before it have settled the solution; the floor grows like
    ``n^4 / l^2``).  A full Newton step is halved until the residual norm decreases (at most
    30 times).  ``max_theta_step`` bounds the change of the scalar unknown per step.

    ``factors`` (the :attr:`NewtonResult.factors` of a solve of a neighbouring system on the
    same mesh, e.g. the previous point of a continuation) starts the iteration with chord
    steps on that factorisation: they are kept only while they contract and lower the
    residual, as above, and never declare convergence before two of them have measured the
    contraction.

    ``final_residual=False`` skips the residual evaluated only to report its norm at the
    converged iterate (``residual`` is then NaN), for a caller that keeps the solution alone:
    the iterates, and so the solution, are the same.
    """
    with single_threaded():
        return _newton(system, z0, tol, max_iter, max_theta_step, factors, final_residual)


def _newton(system: SteadySystem, z0: Array, tol: float, max_iter: int,
            max_theta_step: float, start: object | None = None,
            final_residual: bool = True) -> NewtonResult:
    z = np.array(z0, dtype=float)
    with np.errstate(all="ignore"):
        F, fnorm = _evaluate(system, z)
    step, previous = math.inf, math.inf
    if not math.isfinite(fnorm):
        return NewtonResult(z, Status.NON_FINITE, MESSAGES[Status.NON_FINITE]
                            + " The residual at the initial iterate is not finite.", 0, fnorm, step)
    factors = start
    factorisations = steps = 0
    with np.errstate(all="ignore"):
        while factorisations < max_iter or factors is not None:
            steps += 1
            fresh = factors is None
            if fresh:
                factorisations += 1
                factors = (system.factorise(z) if isinstance(system, SteadySystem)
                           else DenseLU.of(system.jacobian(z)))
                if factors is None:
                    return NewtonResult(z, Status.CONVERGENCE_FAILURE,
                                        MESSAGES[Status.CONVERGENCE_FAILURE]
                                        + " The Jacobian is singular.", steps, fnorm, step)
            dz = factors.solve(-F)
            size = _largest(dz)
            if not math.isfinite(size):
                if not fresh:
                    factors = None
                    continue
                return NewtonResult(z, Status.NON_FINITE, MESSAGES[Status.NON_FINITE], steps,
                                    fnorm, step)
            if abs(dz[-1]) > max_theta_step:
                size *= max_theta_step / abs(dz[-1])
                dz *= max_theta_step / abs(dz[-1])
            size /= 1.0 + _largest(z)
            if not fresh and size > _CHORD_CONTRACTION * step:
                if step < tol:  # the round-off floor of the chord steps
                    return NewtonResult(z, Status.SUCCESS, MESSAGES[Status.SUCCESS], steps,
                                        fnorm, step, factors)
                factors = None  # the chord contracts too slowly: refactorise here
                continue
            previous, step = step, size
            if fresh:
                converged = step < tol
            elif math.isfinite(previous):  # a chord step contracting by c leaves c / (1 - c)
                ratio = step / previous
                converged = step * ratio / (1.0 - ratio) < _CHORD_MARGIN * tol
            else:  # the first step on a factorisation given by the caller: no contraction yet
                converged = False
            if converged or (fresh and step < 1e-6 and step > 0.25 * previous):
                z = z + dz
                return NewtonResult(z, Status.SUCCESS, MESSAGES[Status.SUCCESS], steps,
                                    _norm(system.residual(z)) if final_residual else math.nan,
                                    step, factors)
            if not fresh:
                trial = z + dz
                Ft, ftn = _evaluate(system, trial)
                if math.isfinite(ftn) and ftn < fnorm:
                    z, F, fnorm = trial, Ft, ftn
                else:
                    step, factors = previous, None
                continue
            lam = 1.0
            for _ in range(30):
                trial = z + lam * dz
                Ft, ftn = _evaluate(system, trial)
                if math.isfinite(ftn) and ftn < fnorm:
                    break
                lam /= 2.0
            else:
                if step < 1e-6:
                    return NewtonResult(z, Status.SUCCESS, MESSAGES[Status.SUCCESS], steps,
                                        fnorm, step)
                return NewtonResult(z, Status.CONVERGENCE_FAILURE,
                                    MESSAGES[Status.CONVERGENCE_FAILURE]
                                    + " No descent along the Newton direction.", steps, fnorm,
                                    step)
            if lam < 1.0:
                factors = None  # a damped step: the next Jacobian differs too much
            z, F, fnorm = trial, Ft, ftn
    return NewtonResult(z, Status.MAX_ITERATIONS, MESSAGES[Status.MAX_ITERATIONS], steps,
                        fnorm, step)


def _evaluate(system: SteadySystem, z: Array) -> tuple[Array, float]:
    """The residual at ``z`` and its norm; an iterate whose residual cannot be computed in
    floating point (a length that under- or overflows: ``ZeroDivisionError``,
    ``OverflowError``) has an infinite norm, so that Newton halves its step or reports a
    NON_FINITE status instead of raising."""
    try:
        F = system.residual(z)
    except ArithmeticError:
        return np.full(z.size, np.inf), math.inf
    return F, _norm(F)  # inf, not a warning, when an entry overflows


def _norm(F: Array) -> float:
    """``numpy.linalg.norm`` of a real vector, as it computes it (the square root of
    ``F . F``) without its dispatch: the same bits, a third of the time on a residual."""
    return math.sqrt(F.dot(F))


def _largest(x: Array) -> float:
    """``max |x|`` of a real vector."""
    return float(np.abs(x).max())


def decay_rates(p: Dimensionless, V: float) -> Array:
    """Decay rates ``k > 0`` (ascending) of the linearised far field behind the tip.

    Perturbations ``exp(k x)`` of ``rho = 1, v = 0`` solve
    ``[eps - V k - (1 - w) k^2] (w k^2 - a) + (1 - w) k^2 = 0``: two roots have a positive
    real part (a density mode and a cortical-velocity mode).  Their real parts are returned.
    """
    return _decay_rates(p.w, p.a, p.eps, float(V)).copy()


@functools.lru_cache(maxsize=1024)
def _decay_rates(w: float, a: float, eps: float, V: float) -> Array:
    # the roots as numpy.roots finds them (the eigenvalues of the companion matrix of the
    # quartic, whose first and last coefficients never vanish), without its checks
    lead = -(1 - w) * w
    companion = np.eye(4, k=-1)
    companion[0] = [V * w / lead, -(eps * w + (1 - w) * (a + 1)) / lead, -V * a / lead,
                    eps * a / lead]
    roots = np.linalg.eigvals(companion)
    return np.sort(roots.real[roots.real > 0])


def far_field_decay_rate(p: Dimensionless, V: float) -> float:
    """Slowest decay rate of :func:`decay_rates`; the truncated domain must be many ``1/k``.

    For ``V = 0`` and small ``eps``, ``1/k`` is the density layer width.

    Examples
    --------
    >>> p = Dimensionless(w=0.1, a=0.1, eps=1e-3)
    >>> round(1 / far_field_decay_rate(p, 0.0) / p.density_layer_width, 3)
    1.0
    """
    return float(decay_rates(p, V)[0])


def tip_scale(p: Dimensionless, V: float) -> float:
    """Finest length scale at the tip: the inverse of the fastest far-field decay rate."""
    return 1.0 / float(decay_rates(p, V)[-1])


@dataclass(frozen=True)
class Resolution:
    """Discretisation options shared by the steady solvers.

    Parameters
    ----------
    n : int
        Chebyshev degree (``n + 1`` collocation points), >= 8.
    n_widths : float
        Length of a truncated semi-infinite domain in units of the slowest far-field decay
        length ``1 / k`` (:func:`far_field_decay_rate`), >= 5.
    tol : float
        Relative Newton step at convergence, in (0, 1e-3].
    max_iter : int
        Newton iteration limit, >= 1.
    """

    n: int = 64
    n_widths: float = 30.0
    tol: float = 1e-9
    max_iter: int = 40

    def __post_init__(self) -> None:
        checks = {
            "n": (isinstance(self.n, int | np.integer) and self.n >= 8, "an integer >= 8"),
            "n_widths": (math.isfinite(self.n_widths) and self.n_widths >= 5, ">= 5"),
            "tol": (0 < self.tol <= 1e-3, "in (0, 1e-3]"),
            "max_iter": (isinstance(self.max_iter, int | np.integer) and self.max_iter >= 1,
                         "an integer >= 1"),
        }
        for name, (ok, allowed) in checks.items():
            if not ok:
                raise ValueError(f"option {name!r} given an invalid value: "
                                 f"{getattr(self, name)!r}; allowed: {allowed}")

    @classmethod
    def from_options(cls, **opts: object) -> Resolution:
        """Build from keyword options; unknown names raise ``ValueError`` listing valid ones."""
        valid = ("n", "n_widths", "tol", "max_iter")
        unknown = sorted(set(opts) - set(valid))
        if unknown:
            raise ValueError(f"unknown solver option(s) {unknown}; valid options are {valid}")
        return cls(**opts)  # type: ignore[arg-type]


def momentum_velocity(p: Dimensionless, mesh: ChebyshevMesh, length: float, u: Array,
                      dQ: float) -> Array:
    """Cortex velocity solving Eq. Model_final_sim_nd_1 for a given ``u = log rho``.

    ``w v'' - a v = (1 - w) u'`` with ``v(0) = 0`` and ``v'(l) = Q - Qc``; a linear solve.
    """
    m = mesh.n + 1
    A = (p.w / length**2) * mesh.Dyy
    A.flat[::m + 1] -= p.a
    rhs = (1 - p.w) * (mesh.Dy @ u) / length
    A[0] = 0.0
    A[0, 0], rhs[0] = 1.0, 0.0
    A[-1] = mesh.Dy[-1] / length
    rhs[-1] = dQ - p.dQc
    return np.linalg.solve(A, rhs)  # complex too: the stability Jacobian uses complex steps


def flux(p: Dimensionless, mesh: ChebyshevMesh, length: float, u: Array, v: Array,
         V: float) -> Array:
    """Microtubule flux relative to the tip, ``J = rho (v - V - (1 - w) u')``."""
    return np.exp(u) * (v - V - (1 - p.w) * (mesh.Dy @ u) / length)


def layer_guess(system: SteadySystem, length: float, V: float, dQ: float) -> Array:
    """Initial iterate: ``u = -(Q - Qmu) exp(-k (l - x))`` with the far-field rate ``k``, the
    cortex velocity of :func:`momentum_velocity` and the flux of :func:`flux` for them."""
    mesh, p = system.mesh, system.p
    k = far_field_decay_rate(p, V)
    u = -dQ * np.exp(-k * length * (1.0 - mesh.y))
    v = momentum_velocity(p, mesh, length, u, dQ)
    return system.pack(u, v, flux(p, mesh, length, u, v, V), length, V, dQ)


def stress(p: Dimensionless, u: Array, vx: Array) -> Array:
    """Total stress ``sigma = w (v' + Qc) + (1 - w)(Qmu - log rho)``.

    This is the first integral of ``sigma' = a v`` with Eq. Model_final_sim_nd_1; it meets
    ``sigma(l) = Q`` by the tip conditions.
    """
    return p.w * (vx + p.Qc) + (1 - p.w) * (p.Qmu - u)
