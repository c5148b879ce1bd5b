"""The semi-discrete model as a sparse index-1 DAE: the stress and the tip speed are unknowns.

Eliminating the cortex (:meth:`Discretisation.rhs`) makes every cell depend on every other
through the stress, hence a dense Jacobian.  Keeping the cell stresses ``sigma_i`` and the tip
speed ``lam = dl/dt`` as algebraic unknowns,

    z = [U_0..U_{N-1}, C_0..C_{N-1}, sigma_0..sigma_{N-1}, l, lam],

with the residuals

    dU/dt = rates of Eq. eq:evol:matter,        dC/dt = motor rates (Eq. mot_bal),
    0     = w/(a l^2) sigma_yy - sigma - F(rho, c)   (Eq. Model_final_1, discrete),
    dl/dt = lam,                                 0 = v(l) - (1-w)(log rho)'(l) - lam,

every residual depends on the unknowns of its own and neighbouring cells, on ``l`` and on
``lam`` only: the Jacobian is banded plus two dense columns, built by finite differences with
17 grouped perturbations (a column colouring of period 5) and factorised by a sparse LU.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from .discretisation import DensityOutOfRange, Discretisation

__all__ = ["DAEForm"]

Array = NDArray[np.float64]

_PERIOD = 5


@dataclass(frozen=True)
class DAEForm:
    """Sparse DAE view of a :class:`Discretisation` (see the module docstring).

    Examples
    --------
    >>> from neurogel.parameters import Dimensionless
    >>> from neurogel.motors import MotorParameters
    >>> d = Discretisation(Dimensionless(Q=0.05), MotorParameters(), 12)
    >>> dae = DAEForm(d)
    >>> u = d.pack(np.linspace(1.1, 0.9, 12), np.linspace(0.8, 1.0, 12), 3.0)
    >>> z = dae.from_state(u)
    >>> bool(np.allclose(dae.residual(z)[dae.differential], d.rhs(u), rtol=1e-12))
    True
    """

    disc: Discretisation

    @property
    def n_blocks(self) -> int:
        """Number of cell blocks (U, C, sigma; C absent for homogeneous motors)."""
        return 2 if self.disc.motors.homogeneous else 3

    @property
    def size(self) -> int:
        """Length of ``z``."""
        return self.n_blocks * self.disc.n_cells + 2

    @property
    def differential(self) -> Array:
        """Boolean mask of the differential unknowns (U, C, l)."""
        n = self.disc.n_cells
        mask = np.ones(self.size, dtype=bool)
        mask[(self.n_blocks - 1) * n:self.n_blocks * n] = False
        mask[-1] = False
        return mask

    # ------------------------------------------------------------------ conversions
    def from_state(self, u: Array) -> Array:
        """Consistent ``z`` from a reduced state ``u = [U, C, l]``."""
        f = self.disc.fields(u)
        return np.concatenate([u[:-1], f["sigma"], [u[-1]], [float(f["ldot"])]])

    def to_state(self, z: Array) -> Array:
        """Reduced state ``[U, C, l]`` of ``z``."""
        return z[self.differential]

    def _split(self, z: Array) -> tuple[Array, Array, Array, Array, Array]:
        n, nb = self.disc.n_cells, self.n_blocks
        length, lam = z[-2], z[-1]
        rho = z[:n] / length
        c = np.ones_like(rho) if nb == 2 else z[n:2 * n] / length
        sigma = z[(nb - 1) * n:nb * n]
        return rho, c, sigma, length, lam

    # ------------------------------------------------------------------ residual
    def residual(self, z: Array) -> Array:
        """DAE right-hand side (time derivatives for differential rows, 0 = ... otherwise)."""
        d, p = self.disc, self.disc.params
        rho, c, sigma, length, lam = self._split(z)
        if np.any(rho <= 0.0) or not np.all(np.isfinite(rho)) or np.any(length <= 0.0):
            raise DensityOutOfRange("microtubule density or length left (0, inf)")
        v = d.face_velocity(sigma, length)
        dU, dC, _, _ = d._rates(dict(rho=rho, c=c, length=length, v=v, ldot=lam))
        beta = p.w / (p.a * length * length * d.h * d.h)
        lap = np.empty_like(sigma)
        lap[1:-1] = sigma[2:] - 2.0 * sigma[1:-1] + sigma[:-2]
        lap[0] = sigma[1] - sigma[0]
        lap[-1] = 2.0 * p.Q - 3.0 * sigma[-1] + sigma[-2]
        F = -p.w * p.Qc * c + (1.0 - p.w) * (np.log(rho) - p.Qmu)
        r_sigma = beta * lap - sigma - F
        r_lam = d.tip_speed(rho, v[-1], length) - lam
        blocks = [dU] if dC is None else [dU, dC]
        tail = [np.reshape(lam, (1,) + sigma.shape[1:]), np.reshape(r_lam, (1,) + sigma.shape[1:])]
        return np.concatenate([*blocks, r_sigma, *tail])

    def balance_rates(self, z: Array) -> tuple[float, float]:
        """``(eps int (1 - rho), int (1 - c)/tau_c - K_tip)`` from the unknowns of ``z``,
        consistent with :meth:`residual` (used to accumulate the balances)."""
        d = self.disc
        rho, c, sigma, length, lam = self._split(z)
        mt = d.params.eps * length * d.h * float(np.sum(1.0 - rho))
        if d.motors.homogeneous:
            return float(mt), 0.0
        v = d.face_velocity(sigma, length)
        _, _, _, k_tip = d._rates(dict(rho=rho, c=c, length=length, v=v, ldot=lam))
        turnover = length * d.h * float(np.sum(1.0 - c)) / d.motors.tau_c
        return float(mt), float(turnover - k_tip)

    # ------------------------------------------------------------------ Jacobian
    def jacobian(self, z: Array, r0: Array) -> sp.csc_matrix:
        """Sparse finite-difference Jacobian of :meth:`residual` at ``z``."""
        n, nb, size = self.disc.n_cells, self.n_blocks, self.size
        scale = np.maximum(np.abs(z), 1e-6)
        step = np.sqrt(np.finfo(float).eps) * scale
        cells = np.arange(n)
        groups = [(b, r) for b in range(nb) for r in range(_PERIOD)]
        batch = np.repeat(z[:, None], len(groups) + 2, axis=1)
        for g, (b, r) in enumerate(groups):
            idx = b * n + cells[r::_PERIOD]
            batch[idx, g] += step[idx]
        batch[-2, -2] += step[-2]
        batch[-1, -1] += step[-1]
        dR = self.residual(batch) - r0[:, None]
        rows_l, cols_l, vals_l = [], [], []
        # cell index of every residual row (the two scalar rows sit at the tip)
        row_cell = np.concatenate([np.tile(cells, nb), [n - 1, n - 1]])
        all_rows = np.arange(size)
        for g, (b, r) in enumerate(groups):
            # the unique perturbed cell of this group within distance 2 of each row's cell
            j = row_cell - ((row_cell - r) % _PERIOD)
            j = np.where(row_cell - j > 2, j + _PERIOD, j)
            ok = (j >= 0) & (j < n) & (np.abs(j - row_cell) <= 2)
            col = b * n + j[ok]
            rows_l.append(all_rows[ok])
            cols_l.append(col)
            vals_l.append(dR[ok, g] / step[col])
        for k in (-2, -1):
            rows_l.append(all_rows)
            cols_l.append(np.full(size, size + k))
            vals_l.append(dR[:, k] / step[k])
        rows, cols, vals = (np.concatenate(a) for a in (rows_l, cols_l, vals_l))
        keep = vals != 0.0
        return sp.csc_matrix((vals[keep], (rows[keep], cols[keep])), shape=(size, size))
