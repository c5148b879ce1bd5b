"""A conservative, L-stable, adaptive two-stage SDIRK integrator for the semi-discrete DAE.

Alexander's stiffly accurate SDIRK2 (``gamma = 1 - 1/sqrt 2``) for ``M z' = R(z)`` with a
diagonal 0/1 mass matrix ``M`` (index-1 algebraic rows, :mod:`.dae`):

    M (Y1 - z)                         = gamma dt R(Y1),
    M (Y2 - z - (1 - gamma) dt k1)     = gamma dt R(Y2),       z_new = Y2,

with ``k_i = R(Y_i)`` on the differential rows, solved by simplified Newton iterations on the
sparse matrix ``M - gamma dt J`` (one sparse LU per step size and Jacobian).  The differential
unknowns of the new state are assembled from the stage derivatives evaluated at the converged
stages, ``z_new = z + dt [(1 - gamma) k1 + gamma k2]``, so every linear balance of the
semi-discrete system (microtubule mass against its source, motors against turnover and tip
flux) holds to round-off whatever the Newton tolerance.  The local error is estimated by the
embedded first-order solution filtered through ``(M - gamma dt J)^{-1}`` (Shampine's filter).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.sparse.linalg import splu

from .discretisation import DensityOutOfRange

__all__ = ["GAMMA", "B_WEIGHTS", "StepStats", "Stepper"]

Array = NDArray[np.float64]

GAMMA = 1.0 - 1.0 / math.sqrt(2.0)
#: Quadrature weights of the two stages in the update.
B_WEIGHTS = (1.0 - GAMMA, GAMMA)


@dataclass
class StepStats:
    """Cost counters of an integration."""

    n_steps: int = 0
    n_rejected: int = 0
    n_rhs: int = 0
    n_jac: int = 0
    n_lu: int = 0
    n_newton: int = 0

    def to_dict(self) -> dict[str, int]:
        """Counters as a plain mapping."""
        return dict(self.__dict__)


@dataclass
class Stepper:
    """Adaptive SDIRK2 stepping of ``M z' = R(z)``.

    Parameters
    ----------
    residual, jac : callables
        ``R(z)`` and its sparse Jacobian ``jac(z, R(z))``.
    differential : array of bool
        Rows with unit mass (the others are algebraic).
    rtol, atol : float
        Local error tolerances; ignored when ``fixed_dt`` is given.
    fixed_dt : float, optional
        A constant step (for measuring the temporal order).
    newton_tol : float
        Newton stops when the scaled update is below this fraction of the tolerance; the
        balances do not depend on it (the update is assembled from the stage derivatives).
    """

    residual: Callable[[Array], Array]
    jac: Callable[[Array, Array], sp.spmatrix]
    differential: Array
    rtol: float = 1e-6
    atol: float = 1e-9
    fixed_dt: float | None = None
    dt_min: float = 1e-12
    newton_tol: float = 0.03
    stats: StepStats = field(default_factory=StepStats)
    _J: sp.spmatrix | None = None
    _lu: object | None = None
    _lu_dt: float = math.nan
    _J_fresh: bool = False
    _stale: bool = False

    def __post_init__(self) -> None:
        self._mass = sp.diags(self.differential.astype(float), format="csc")

    def _f(self, z: Array) -> Array:
        self.stats.n_rhs += 1
        return self.residual(z)

    def _refresh_jacobian(self, z: Array) -> None:
        self.stats.n_jac += 1
        self._J = self.jac(z, self._f(z))
        self._J_fresh = True
        self._lu = None

    def _factor(self, dt: float) -> None:
        if self._lu is None or self._lu_dt != dt:
            self.stats.n_lu += 1
            self._lu = splu((self._mass - GAMMA * dt * self._J).tocsc())
            self._lu_dt = dt

    def _scale(self, z: Array) -> Array:
        return self.atol + self.rtol * np.abs(z)

    def _newton(self, base: Array, guess: Array, dt: float, scale: Array) -> Array | None:
        """Solve ``M (Y - base) = gamma dt R(Y)``; ``None`` when the iteration fails."""
        y = guess.copy()
        dmask = self.differential
        prev = math.inf
        for it in range(10):
            if it == 4:
                self._stale = True  # slow convergence: a new Jacobian for the next step
            self.stats.n_newton += 1
            try:
                r = self._f(y)
            except DensityOutOfRange:
                return None
            res = -GAMMA * dt * r
            res[dmask] += y[dmask] - base[dmask]
            if not np.all(np.isfinite(res)):
                return None
            dy = self._lu.solve(-res)
            y = y + dy
            norm = float(np.sqrt(np.mean((dy / scale) ** 2)))
            rate = norm / prev if prev < math.inf else 0.5
            if rate >= 1.0 and it > 0:
                return None
            # remaining error of a linearly converging iteration: rate / (1 - rate) * norm
            if norm < self.newton_tol or (it > 0 and rate / (1.0 - rate) * norm
                                          < self.newton_tol):
                return y
            prev = norm
        return None

    def step(self, z: Array, dt: float) -> tuple[Array, Array, Array, float] | None:
        """Attempt one step; return ``(z_new, Y1, Y2, err)`` or ``None`` on Newton failure.

        ``err`` is the scaled RMS of the filtered local error estimate (0 with ``fixed_dt``).
        """
        if self._J is None or (self._stale and not self._J_fresh):
            self._refresh_jacobian(z)
        self._stale = False
        dmask = self.differential
        for attempt in range(2):
            self._factor(dt)
            scale = self._scale(z)
            y1 = self._newton(z, z, dt, scale)
            k1 = k2 = y2 = None
            if y1 is not None:
                k1 = self._f(y1)
                base = z + dt * (1.0 - GAMMA) * k1
                y2 = self._newton(base, y1 + dt * (1.0 - GAMMA) * np.where(dmask, k1, 0.0),
                                  dt, scale)
            if y2 is not None:
                k2 = self._f(y2)
                break
            if self._J_fresh or attempt == 1:
                return None
            self._refresh_jacobian(z)
        self._J_fresh = False
        z_new = y2.copy()
        z_new[dmask] = z[dmask] + dt * (B_WEIGHTS[0] * k1[dmask] + B_WEIGHTS[1] * k2[dmask])
        if self.fixed_dt is not None:
            return z_new, y1, y2, 0.0
        est = self._lu.solve(np.where(dmask, dt * GAMMA * (k2 - k1), 0.0))
        sc = self._scale(np.maximum(np.abs(z), np.abs(z_new)))
        err = float(np.sqrt(np.mean((est[dmask] / sc[dmask]) ** 2)))
        return z_new, y1, y2, err

    def next_dt(self, dt: float, err: float, accepted: bool) -> float:
        """Step size after a step with scaled error ``err``."""
        if self.fixed_dt is not None:
            return self.fixed_dt
        if err == 0.0:
            return 5.0 * dt
        factor = min(5.0, max(0.2, 0.9 * err ** -0.5))
        if accepted and 1.0 <= factor < 1.2:
            return dt  # keep the factorisation
        return dt * (factor if accepted else min(factor, 0.5))
