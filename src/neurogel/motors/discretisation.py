"""Finite-volume semi-discretisation of the three-field model in the scaled coordinate y = x/l.

The unknowns are the cell averages ``U_i = l rho_i`` and ``C_i = l c_i`` on ``N`` cells of
``[0, 1]`` (the rho-hat of Eq. eq:def:y, and its motor analogue) and the length ``l``.  They
obey the conservative form of Eqs. eq:evol:matter and Model_final_3,

    d(l rho)/dt + d/dy [rho (v - y l') - (1 - w)/l d(rho)/dy] = l eps (1 - rho),
    d(l c)/dt   + d/dy [c   (v - y l') - D/l       d(c)/dy]   = l (1 - c) / tau_c,

and the cortex is slaved to them through the total stress ``sigma`` (Eq. Model_final_1):

    w/(a l^2) sigma_yy - sigma = -w Qc c + (1 - w)(log rho - Qmu),  sigma_y(0) = 0, sigma(1) = Q,

with ``v = sigma_y / (a l)``.  This is ``w v'' - a v = (1 - w) rho'/rho - w Qc c'`` with
``v(0) = 0`` and ``v'(l) = Q - Qc c_tip`` (Eq. Model_final_BC).  The length moves by the
Stefan condition Eq. Stefan_condition_nd, ``l' = v(l) - (1 - w)(log rho)'(l)``, which makes the
microtubule flux through the tip vanish identically: the only change of the microtubule mass
is its source.  Motors cross the tip, where ``c = c_tip``.

Fluxes use the exponentially fitted (Scharfetter-Gummel) form, exact for a constant drift and
second order when the cell Peclet number is small; the stress is centred and second order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import solve_banded

from ..parameters import Dimensionless
from .parameters import MotorParameters

__all__ = ["Discretisation", "bernoulli", "DensityOutOfRange"]

Array = NDArray[np.float64]


class DensityOutOfRange(ArithmeticError):
    """Raised inside a right-hand side evaluation when a density is not positive."""


def bernoulli(z: Array) -> Array:
    """``B(z) = z / (exp(z) - 1)`` with ``B(0) = 1``, safe for all real ``z``.

    Examples
    --------
    >>> bernoulli(np.array([0.0, 1e-12, 1.0])).round(6).tolist()
    [1.0, 1.0, 0.581977]
    """
    z = np.clip(z, -500.0, 500.0)
    small = np.abs(z) < 1e-6
    zs = np.where(small, 1.0, z)
    return np.where(small, 1.0 - 0.5 * z + z * z / 12.0, zs / np.expm1(zs))


@dataclass(frozen=True)
class Discretisation:
    """Semi-discrete three-field model on ``n_cells`` uniform cells of ``y in [0, 1]``.

    The state vector is ``[U_0..U_{N-1}, C_0..C_{N-1}, l]``; when the motors are homogeneous
    (``motors.homogeneous``) the ``C`` block is absent and ``c = 1``.

    Examples
    --------
    >>> d = Discretisation(Dimensionless(Q=0.05), MotorParameters(), 8)
    >>> u = d.pack(np.linspace(1.2, 0.9, 8), np.ones(8), 2.0)
    >>> du = d.rhs(u)   # no microtubule flux through either end: only the source is left
    >>> bool(abs(d.h * du[:8].sum() - d.balance_rates(u)[0]) < 1e-14)
    True
    """

    params: Dimensionless
    motors: MotorParameters
    n_cells: int

    # ------------------------------------------------------------------ geometry
    @property
    def h(self) -> float:
        """Cell width in y."""
        return 1.0 / self.n_cells

    @property
    def centres(self) -> Array:
        """Cell centres ``y_i = (i + 1/2) h``."""
        return (np.arange(self.n_cells) + 0.5) * self.h

    @property
    def faces(self) -> Array:
        """Faces ``y_j = j h``, ``j = 0..N``."""
        return np.arange(self.n_cells + 1) * self.h

    @property
    def size(self) -> int:
        """Length of the state vector."""
        n = self.n_cells
        return n + 1 if self.motors.homogeneous else 2 * n + 1

    # ------------------------------------------------------------------ state packing
    def pack(self, rho: Array, c: Array | None, length: float) -> Array:
        """State vector from cell densities ``rho``, concentrations ``c`` and length ``l``."""
        parts = [length * np.asarray(rho, float)]
        if not self.motors.homogeneous:
            parts.append(length * np.asarray(c, float))
        return np.concatenate([*parts, [float(length)]])

    def unpack(self, u: Array) -> tuple[Array, Array, Array]:
        """``(rho, c, l)`` from a state vector or a batch of them (columns)."""
        n = self.n_cells
        length = u[-1]
        rho = u[:n] / length
        c = np.ones_like(rho) if self.motors.homogeneous else u[n:2 * n] / length
        return rho, c, length

    # ------------------------------------------------------------------ cortex
    def _stress_matrix(self, length: float) -> Array:
        n, h, p = self.n_cells, self.h, self.params
        beta = p.w / (p.a * length * length * h * h)
        ab = np.empty((3, n))
        ab[0, :] = beta
        ab[2, :] = beta
        ab[1, :] = -2.0 * beta - 1.0
        ab[1, 0] = -beta - 1.0            # sigma_y(0) = 0: ghost sigma_{-1} = sigma_0
        ab[1, -1] = -3.0 * beta - 1.0     # sigma(1) = Q: ghost sigma_N = 2 Q - sigma_{N-1}
        return ab

    def stress(self, rho: Array, c: Array, length: float) -> Array:
        """Total stress at the cell centres (Eq. Model_final_1); batches share ``length``."""
        p = self.params
        if np.any(rho <= 0.0) or not np.all(np.isfinite(rho)):
            raise DensityOutOfRange("microtubule density left (0, inf)")
        F = -p.w * p.Qc * c + (1.0 - p.w) * (np.log(rho) - p.Qmu)
        beta = p.w / (p.a * length * length * self.h * self.h)
        F = np.array(F, dtype=float)
        F[-1] -= 2.0 * beta * p.Q
        return solve_banded((1, 1), self._stress_matrix(length), F)

    def face_velocity(self, sigma: Array, length: float) -> Array:
        """Cortical velocity ``v = sigma_y / (a l)`` on the faces; ``v_0 = 0``.

        The tip value uses the second-order one-sided difference through ``sigma(1) = Q``.
        """
        p, h = self.params, self.h
        v = np.zeros((self.n_cells + 1,) + sigma.shape[1:])
        v[1:-1] = (sigma[1:] - sigma[:-1]) / (p.a * length * h)
        v[-1] = (8.0 * p.Q - 9.0 * sigma[-1] + sigma[-2]) / (3.0 * p.a * length * h)
        return v

    def tip_speed(self, rho: Array, v_tip: Array, length: float) -> Array:
        """Stefan condition, Eq. Stefan_condition_nd: ``l' = v(l) - (1-w)(log rho)'(l)``."""
        p, h = self.params, self.h
        lt = p.Qmu - p.Q
        dlog = (8.0 * lt - 9.0 * np.log(rho[-1]) + np.log(rho[-2])) / (3.0 * h)
        return v_tip - (1.0 - p.w) * dlog / length

    # ------------------------------------------------------------------ fluxes
    def _sg_flux(self, left: Array, right: Array, drift: Array, diff: float, dist: float) -> Array:
        P = drift * dist / diff
        return (diff / dist) * (bernoulli(-P) * left - bernoulli(P) * right)

    def fields(self, u: Array) -> dict[str, Array]:
        """All derived fields of a state (or batch with a common length)."""
        rho, c, length = self.unpack(u)
        ell = float(np.ravel(length)[0])
        sigma = self.stress(rho, c, ell)
        v = self.face_velocity(sigma, ell)
        ldot = self.tip_speed(rho, v[-1], ell)
        return dict(rho=rho, c=c, length=ell, sigma=sigma, v=v, ldot=ldot)

    def _rates(self, f: dict[str, Array]) -> tuple[Array, Array | None, Array, Array]:
        p, m, h = self.params, self.motors, self.h
        rho, c, ell, v, ldot = f["rho"], f["c"], f["length"], f["v"], f["ldot"]
        yf = self.faces[1:-1].reshape((-1,) + (1,) * (rho.ndim - 1))
        drift = v[1:-1] - yf * ldot
        J = np.zeros_like(v)
        J[1:-1] = self._sg_flux(rho[:-1], rho[1:], drift, (1.0 - p.w) / ell, h)
        dU = -(J[1:] - J[:-1]) / h + ell * p.eps * (1.0 - rho)
        if m.homogeneous:
            return dU, None, ldot, np.zeros_like(ldot)
        K = np.zeros_like(v)
        dm = m.D / ell
        K[1:-1] = self._sg_flux(c[:-1], c[1:], drift, dm, h)
        K[-1] = self._sg_flux(c[-1], m.c_tip, v[-1] - ldot, dm, 0.5 * h)
        dC = -(K[1:] - K[:-1]) / h + ell * (1.0 - c) / m.tau_c
        return dU, dC, ldot, K[-1]

    def rhs(self, u: Array) -> Array:
        """Time derivative of the state vector (or of a batch of columns sharing ``l``)."""
        dU, dC, ldot, _ = self._rates(self.fields(u))
        parts = [dU] if dC is None else [dU, dC]
        return np.concatenate([*parts, np.atleast_1d(ldot)[None, ...]
                               if dU.ndim > 1 else np.atleast_1d(ldot)])

    def jacobian(self, u: Array, f0: Array | None = None) -> Array:
        """Dense finite-difference Jacobian; the cell columns are evaluated as one batch."""
        f0 = self.rhs(u) if f0 is None else f0
        n = u.size
        scale = np.maximum(np.abs(u), 1e-8 * max(abs(u[-1]), 1.0))
        step = np.sqrt(np.finfo(float).eps) * scale
        cols = np.repeat(u[:-1, None], n - 1, axis=1)
        idx = np.arange(n - 1)
        cols[idx, idx] += step[:-1]
        batch = np.vstack([cols, np.full((1, n - 1), u[-1])])
        jac = np.empty((n, n))
        jac[:, :-1] = (self.rhs(batch) - f0[:, None]) / step[:-1]
        ul = u.copy()
        ul[-1] += step[-1]
        jac[:, -1] = (self.rhs(ul) - f0) / step[-1]
        return jac

    # ------------------------------------------------------------------ balances
    def microtubule_mass(self, u: Array) -> float:
        """``int_0^l rho dx = h sum U_i``."""
        return float(self.h * np.sum(u[:self.n_cells]))

    def motor_mass(self, u: Array) -> float:
        """``int_0^l c dx`` (``l`` when the motors are homogeneous)."""
        if self.motors.homogeneous:
            return float(u[-1])
        return float(self.h * np.sum(u[self.n_cells:2 * self.n_cells]))

    def balance_rates(self, u: Array) -> tuple[float, float]:
        """Source terms of the two balances, evaluated independently of :meth:`rhs`.

        Returns ``(eps int (1 - rho), int (1 - c)/tau_c - K_tip)``: the right-hand sides of
        ``d/dt int rho = eps int (1 - rho)`` and of the motor balance (``K_tip`` is the motor
        flux leaving through the tip).
        """
        f = self.fields(u)
        ell, h = f["length"], self.h
        mt = self.params.eps * ell * h * float(np.sum(1.0 - f["rho"]))
        if self.motors.homogeneous:
            return mt, 0.0
        _, _, _, k_tip = self._rates(f)
        mot = ell * h * float(np.sum(1.0 - f["c"])) / self.motors.tau_c - float(k_tip)
        return mt, mot
