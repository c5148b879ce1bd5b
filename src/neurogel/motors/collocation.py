"""The steady three-field model on the axoplasm's collocation: the axoplasm plus the motor pair.

In the frame moving with the tip at ``V`` the steady fields are those of
:mod:`neurogel.axoplasm.collocation` (``u = log rho``, ``v``, the microtubule flux
``J = rho (v - V) - (1 - w) rho'``) and the motor concentration ``c`` with its flux relative to
the tip ``g = c (v - V) - D c'`` (Eq. mot_bal at steady state):

    D c' = c (v - V) - g,        g' = (1 - c) / tau_c,
    c(l) = c_tip,                g(0) = -V c(0)   (c'(0) = 0),

and the active stress adds ``w Qc c'`` to the momentum rows
(``w v'' - (1 + a) v + V + J exp(-u) + w Qc c' = 0``), whose tip condition becomes
``v'(l) = Q - Qc c_tip``.  :class:`MotorSteadySystem` evaluates the axoplasm's
:class:`~neurogel.axoplasm.collocation.SteadySystem` on ``(u, v, J, theta)`` and adds these
rows and terms, with the analytic Jacobian of both; the axoplasm's damped Newton
(:func:`neurogel.axoplasm.collocation.newton`) solves it on the same Chebyshev meshes.  At
``c = c_tip = 1`` the added terms vanish.  The unknowns are
``z = [u, v, J, c, g, theta]`` (``theta``: ``log l``, ``V`` or ``Q - Qmu`` as for the
axoplasm).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..axoplasm.collocation import Fields, SteadySystem, Unknown
from .parameters import MotorParameters

__all__ = ["MotorSteadySystem"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class MotorSteadySystem:
    """Residual and Jacobian of the steady three-field model (module docstring).

    Parameters
    ----------
    base : SteadySystem
        The axoplasm's system on the same mesh, with the same unknown scalar, length and
        velocity.
    motors : MotorParameters
        The motor groups (not homogeneous).

    Examples
    --------
    >>> from neurogel.axoplasm.mesh import ChebyshevMesh
    >>> from neurogel.parameters import Dimensionless
    >>> base = SteadySystem(Dimensionless(), ChebyshevMesh(8, 0.0), Unknown.LENGTH)
    >>> MotorSteadySystem(base, MotorParameters()).size
    46
    """

    base: SteadySystem
    motors: MotorParameters

    @property
    def points(self) -> int:
        """Collocation points ``n + 1``."""
        return self.base.mesh.n + 1

    @property
    def size(self) -> int:
        """Number of unknowns, ``5 (n + 1) + 1``."""
        return self.base.size + 2 * self.points

    def _base_z(self, z: Array) -> Array:
        m = self.points
        return np.concatenate([z[:3 * m], z[-1:]])

    def split(self, z: Array) -> tuple[Fields, Array, Array]:
        """The axoplasm's fields and scalars, ``c`` and ``g``."""
        m = self.points
        return self.base.split(self._base_z(z)), z[3 * m:4 * m], z[4 * m:5 * m]

    def pack(self, u: Array, v: Array, J: Array, c: Array, g: Array, length: float, V: float,
             dQ: float) -> Array:
        """Inverse of :meth:`split`."""
        zb = self.base.pack(u, v, J, length, V, dQ)
        return np.concatenate([zb[:-1], c, g, zb[-1:]])

    def residual(self, z: Array) -> Array:
        """Rows of ``u``, ``v`` (with the active stress), ``J``, ``c``, ``g``, then ``J(l)``."""
        m, p, mo = self.points, self.base.p, self.motors
        F0 = self.base.residual(self._base_z(z))
        f, c, g = self.split(z)
        D1 = self.base.mesh.Dy / f.length
        cx, gx = D1 @ c, D1 @ g
        Fv = F0[m:2 * m].copy()
        Fv[1:-1] += p.w * p.Qc * cx[1:-1]
        Fv[-1] += p.Qc * (mo.c_tip - 1.0)
        Fc = mo.D * cx - c * (f.v - f.V) + g
        Fc[-1] = c[-1] - mo.c_tip
        Fg = gx - (1.0 - c) / mo.tau_c
        Fg[0] = g[0] + f.V * c[0]
        return np.concatenate([F0[:m], Fv, F0[2 * m:3 * m], Fc, Fg, F0[-1:]])

    def jacobian(self, z: Array) -> Array:
        """Analytic Jacobian ``dF/dz``, shape ``(size, size)``."""
        m, p, mo = self.points, self.base.p, self.motors
        K0 = self.base.jacobian(self._base_z(z))
        f, c, g = self.split(z)
        D1 = self.base.mesh.Dy / f.length
        cx, gx = D1 @ c, D1 @ g
        K = np.zeros((self.size, self.size))
        b = 3 * m
        K[:b, :b], K[:b, -1], K[-1, :b], K[-1, -1] = K0[:b, :b], K0[:b, -1], K0[-1, :b], \
            K0[-1, -1]
        ic, ig, d = slice(b, b + m), slice(b + m, b + 2 * m), np.arange(m)
        inner = np.arange(1, m - 1)
        K[m + inner, b:b + m] = p.w * p.Qc * D1[1:-1]
        K[ic, ic] = mo.D * D1
        K[b + d, b + d] -= f.v - f.V
        K[b + d, m + d] = -c
        K[b + d, b + m + d] = 1.0
        K[ig, ig] = D1
        K[b + m + d, b + d] = 1.0 / mo.tau_c
        theta = np.zeros(self.size)
        if self.base.unknown is Unknown.LENGTH:      # d/d(log l) of D1 h is -D1 h
            theta[m + inner] = -p.w * p.Qc * cx[1:-1]
            theta[ic] = -mo.D * cx
            theta[ig] = -gx
        elif self.base.unknown is Unknown.VELOCITY:
            theta[ic] = c
        r_c, r_g = b + m - 1, b + m                  # the boundary rows of c and g
        K[[r_c, r_g], :] = 0.0
        K[r_c, b + m - 1] = 1.0
        K[r_g, b + m], K[r_g, b] = 1.0, f.V
        theta[[r_c, r_g]] = 0.0
        if self.base.unknown is Unknown.VELOCITY:
            theta[r_g] = c[0]
        K[:, -1] += theta
        return K
