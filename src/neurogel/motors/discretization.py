"""The three-field model as a model of the axoplasm's engine: the axoplasm plus a motor field.

The motor concentration ``c`` (Eq. mot_bal, scaled by ``c_bar``) obeys, in ``y = x / l``,

    d(l c)/dt + d/dy [c (v - y l') - (D/l) d(c)/dy] = l (1 - c) / tau_c,
    c'(0) = 0,   c(l) = c_tip,

and enters the momentum balance through the active stress ``w Qc c`` (Eq. Model_final_1):
``w v'' - a v = (1 - w)(log rho)' - w Qc c'`` with ``v'(l) = Q - Qc c_tip``
(Eq. Model_final_BC).  Everything else is the axoplasm of
:mod:`neurogel.axoplasm.discretization`: the same mesh, the same Scharfetter-Gummel fluxes,
the same dual cells, the same Stefan condition.  The unknowns are interleaved per cell,

    z[3i] = rho_hat_i = l rho_i,   z[3i + 1] = c_hat_i = l c_i,   z[3i + 2] = v_{i+1},

followed by the border ``l, V, S, Q`` of the axoplasm and ``M``, the time integral of the
motor exchange (turnover minus the flux through the tip), a diagnostic like ``S``:
``sum h_i c_hat_i - M`` is a linear invariant, as ``sum h_i rho_hat_i - S`` is.

The residual is the axoplasm's (its compiled kernel) on the ``(rho_hat, v)`` unknowns plus
the motor rows (compiled in :mod:`neurogel.motors.kernels`, with :meth:`rhs_reference`
the plain numpy reference) and the motor terms of the momentum rows, ``w Qc [c]`` over each
dual cell (the jump of ``c`` between cell centres, ``c_tip - c_N`` at the tip) and
``w Qc (1 - c_tip)`` from the tip condition; at ``c = c_tip = 1`` they vanish and the
axoplasm's rows are recovered exactly.  The motor flux through the tip is the
Scharfetter-Gummel flux over the half cell between the last centre and the tip value
``c_tip``.  The Jacobian has a band of half-width 3 (7 colours) and the bordered banded LU
of the engine factors it; the row of ``M`` is ``sum h_i`` times the rows of ``c_hat_i``, so
the invariant holds to round-off.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..axoplasm import kernels as axoplasm_kernels
from ..axoplasm.discretization import Discretization, TipBorder, bernoulli
from ..axoplasm.grid import Mesh, remap
from ..engine.protocol import CompiledKernels
from ..parameters import Dimensionless
from . import kernels
from .kernels import motor_rows_kernel
from .parameters import MotorParameters

__all__ = ["MotorDiscretization", "sg_flux"]

Array = NDArray[np.float64]
Entries = tuple[NDArray[np.int64], NDArray[np.int64]]


def sg_flux(left: Array, right: Array, drift: Array, diffusivity: float,
            distance: Array) -> Array:
    """Scharfetter-Gummel flux of ``u drift - diffusivity u'`` between two values.

    Exact for a constant drift; ``(diffusivity / distance) (B(-P) left - B(P) right)`` with
    the cell Peclet number ``P = drift distance / diffusivity`` and ``B`` of
    :func:`neurogel.axoplasm.discretization.bernoulli`.

    Examples
    --------
    >>> round(float(sg_flux(np.array(2.0), np.array(2.0), np.array(0.5), 1.0, np.array(0.1))), 12)
    1.0
    """
    pe = drift * distance / diffusivity
    return diffusivity / distance * (bernoulli(-pe) * left - bernoulli(pe) * right)


class MotorDiscretization(TipBorder):
    """Residual ``f(z)`` and Jacobian of ``M z' = f(z)`` for the three-field model.

    Parameters
    ----------
    params : Dimensionless
        Model groups; ``Q`` is the fixed tip load.
    motors : MotorParameters
        Motor groups; they must not be homogeneous (then the model is the axoplasm's
        :class:`~neurogel.axoplasm.discretization.Discretization`).
    mesh : Mesh
        Cells in ``y``.

    Examples
    --------
    >>> from neurogel.axoplasm.grid import uniform_mesh
    >>> d = MotorDiscretization(Dimensionless(Q=0.05), MotorParameters(), uniform_mesh(8))
    >>> z = d.pack(2.0 * np.linspace(1.2, 0.9, 8), 2.0 * np.ones(8), np.zeros(8), 2.0,
    ...            0.0, 0.0, 0.0)
    >>> f = d.rhs(z)   # no microtubule flux through either end: only the source is left
    >>> bool(abs(d.h @ f[0:24:3] - f[d.iS]) < 1e-14)
    True
    """

    per_cell = 3
    half_band = 3
    n_border = 5

    def __init__(self, params: Dimensionless, motors: MotorParameters, mesh: Mesh) -> None:
        if motors.homogeneous:
            raise ValueError("homogeneous motors (c = c_bar) are the axoplasm's model: use "
                             "neurogel.axoplasm.discretization.Discretization")
        self.p, self.motors, self.mesh = params, motors, mesh
        self.axoplasm = Discretization(params, mesh)
        n = mesh.n
        self.N = n
        m = 3 * n
        self.size = m + 5
        self.il, self.iV, self.iS, self.iQ, self.iM = m, m + 1, m + 2, m + 3, m + 4
        self.h, self.c, self.y = mesh.widths, mesh.centers, mesh.faces
        self.dc, self.dual = self.axoplasm.dc, self.axoplasm.dual
        self.tip_weights = self.axoplasm.tip_weights
        self.tip_gap = 1.0 - self.c[-1]                       # last centre to the tip
        self.mass = np.zeros(self.size)
        self.mass[0:m:3] = 1.0
        self.mass[1:m:3] = 1.0
        self.mass[[self.il, self.iS, self.iM]] = 1.0
        self.differential = self.mass > 0.0
        # the axoplasm's unknowns inside z, in the axoplasm's order
        self._axo_index = np.empty(self.axoplasm.size, dtype=np.int64)
        self._axo_index[0:2 * n:2] = np.arange(0, m, 3)
        self._axo_index[1:2 * n:2] = np.arange(2, m, 3)
        self._axo_index[2 * n:] = [self.il, self.iV, self.iS, self.iQ]

    def compiled_kernels(self) -> CompiledKernels:
        """The compiled residual and difference Jacobian of :mod:`neurogel.motors.kernels`,
        with the axoplasm's admissibility and error weights (the tip border's)."""
        data = self.tip_data()
        assert data is not None                               # the load is fixed
        geo, dims, par = data
        m = self.motors
        return CompiledKernels(kernels.residual, kernels.jacobian, axoplasm_kernels.admissible,
                               axoplasm_kernels.error_weights, geo, dims,
                               np.concatenate((par, [m.D, m.tau_c, m.c_tip])),
                               kernels.jacobian_residuals(self.half_band))

    @property
    def balance_integrals(self) -> tuple[int, ...]:
        """``S`` (microtubule source) and ``M`` (motor exchange)."""
        return (self.iS, self.iM)

    # ------------------------------------------------------------------ unknowns
    def split(self, z: Array) -> tuple[Array, Array, Array, float, float, float]:
        """``(rho_hat, c_hat, v_faces (N+1, with v_0 = 0), l, V, Q)`` from ``z``."""
        m = 3 * self.N
        vf = np.empty(self.N + 1)
        vf[0] = 0.0
        vf[1:] = z[2:m:3]
        return z[0:m:3], z[1:m:3], vf, z[self.il], z[self.iV], z[self.iQ]

    def pack(self, rho_hat: Array, c_hat: Array, v: Array, length: float, V: float, S: float,
             M: float, Q: float | None = None) -> Array:
        """Inverse of :meth:`split` (``v`` on faces 1..N); ``Q`` defaults to ``params.Q``."""
        m = 3 * self.N
        z = np.empty(self.size)
        z[0:m:3], z[1:m:3], z[2:m:3] = rho_hat, c_hat, v
        z[[self.il, self.iV, self.iS, self.iQ, self.iM]] = (
            length, V, S, self.p.Q if Q is None else Q, M)
        return z

    def remapped(self, z: Array, mesh: Mesh) -> tuple[MotorDiscretization, Array]:
        """The model on ``mesh`` and ``z`` carried onto it: ``rho_hat`` and ``c_hat`` by the
        conservative remap with their tip values ``l exp(Qmu - Q)`` and ``l c_tip``, ``v``
        interpolated, the border unknowns kept."""
        r, q, vf, length, V, Q = self.split(z)
        new = MotorDiscretization(self.p, self.motors, mesh)
        zn = new.pack(remap(r, self.mesh, mesh, length * math.exp(self.p.Qmu - Q)),
                      remap(q, self.mesh, mesh, length * self.motors.c_tip),
                      np.interp(mesh.faces[1:], self.y, vf), length, V, z[self.iS],
                      z[self.iM], Q)
        return new, zn

    def admissible(self, z: Array) -> str:
        """``""`` if ``z`` can be evaluated, else the reason (``"non-finite"``/``"density"``)."""
        reason = self.axoplasm.admissible(z[self._axo_index])
        if reason:
            return reason
        return "" if np.all(np.isfinite(z)) else "non-finite"

    # ------------------------------------------------------------------ residual
    def rhs(self, z: Array) -> Array:
        """``f(z)``: the axoplasm's compiled rows plus the compiled motor terms
        (:func:`neurogel.motors.kernels.motor_rows_kernel`); ``z`` must be :meth:`admissible`."""
        p, m = self.p, self.motors
        f = np.empty(self.size)
        f[self._axo_index] = self.axoplasm.rhs(z[self._axo_index])
        motor_rows_kernel(z, self.h, self.y, self.dc, self.dual, self.tip_gap, p.w, p.Qc,
                          m.D, m.tau_c, m.c_tip, f)
        return f

    def rhs_reference(self, z: Array) -> Array:
        """``f(z)`` with the axoplasm's numpy reference rows (plain numpy throughout)."""
        return self._assemble(z, self.axoplasm.rhs_reference(z[self._axo_index]))

    def motor_flux(self, z: Array) -> Array:
        """Motor flux ``G_c`` on the faces 0..N in the ``c_hat`` rows' convention (0 at
        ``y = 0``; the last entry leaves through the tip)."""
        m = self.motors
        _, q, vf, length, V, _ = self.split(z)
        diffusivity = m.D / length
        flux = np.zeros(self.N + 1)
        flux[1:-1] = sg_flux(q[:-1], q[1:], vf[1:-1] - self.y[1:-1] * V, diffusivity,
                             self.dc) / length
        flux[-1] = sg_flux(q[-1], length * m.c_tip, vf[-1] - V, diffusivity,
                           self.tip_gap) / length
        return flux

    def _assemble(self, z: Array, f_axo: Array) -> Array:
        p, m, n = self.p, self.motors, self.N
        f = np.empty(self.size)
        f[self._axo_index] = f_axo
        length = z[self.il]
        q = z[1:3 * n:3]
        flux = self.motor_flux(z)
        turnover = (length - q) / m.tau_c
        f[1:3 * n:3] = -np.diff(flux) / self.h + turnover
        c = q / length
        jump = np.append(np.diff(c), m.c_tip - c[-1])
        jump[-1] += 1.0 - m.c_tip                   # v'(l) = Q - Qc c_tip, not Q - Qc
        f[2:3 * n:3] += p.w * p.Qc * jump / (length * self.dual)
        f[self.iM] = float(self.h @ turnover) - flux[-1]
        return f

    # ------------------------------------------------------------------ Jacobian
    def error_weights(self, y: Array, rtol: float, atol: float) -> Array:
        """The axoplasm's weights, ``c_hat`` like ``rho_hat``, ``M`` uncontrolled."""
        wgt = np.empty(self.size)
        wgt[self._axo_index] = self.axoplasm.error_weights(y[self._axo_index], rtol, atol)
        wgt[1:3 * self.N:3] = rtol * np.abs(y[1:3 * self.N:3]) + atol * abs(y[self.il])
        wgt[self.iM] = math.inf
        return wgt

    def fd_steps(self, z: Array) -> Array:
        """The axoplasm's increments, ``c_hat`` like ``rho_hat``."""
        delta = np.empty(self.size)
        delta[self._axo_index] = self.axoplasm.fd_steps(z[self._axo_index])
        q = z[1:3 * self.N:3]
        q_typ = max(float(np.max(np.abs(q))), 1e-300)
        delta[1:3 * self.N:3] = 1.5e-8 * np.maximum(np.abs(q), 1e-3 * q_typ)
        delta[self.iM] = 1.5e-8 * max(abs(z[self.iM]), 1.0)
        return delta

    def exact_rows(self) -> Entries:
        """The ``S`` row (as the axoplasm's) and the ``M`` row (``sum h_i`` times the
        ``c_hat_i`` rows: every band column, ``l``, ``V``; and its diagonal)."""
        m = 3 * self.N
        s_cols = np.concatenate((np.arange(0, m, 3), [self.il, self.iS]))
        m_cols = np.concatenate((np.arange(m), [self.il, self.iV, self.iM]))
        rows = np.concatenate((np.full(s_cols.size, self.iS), np.full(m_cols.size, self.iM)))
        return rows, np.concatenate((s_cols, m_cols))

    def exact_values(self, fd_values: Array) -> Array:
        """``-eps h_i``, ``eps``, 0 for ``S``; for ``M`` the ``h``-weighted column sums of the
        differenced ``c_hat`` rows (0 on its diagonal)."""
        m = 3 * self.N
        rows, cols = self._fd_rows, self._fd_cols
        in_c = (rows < m) & (rows % 3 == 1)
        slot = np.where(cols[in_c] < m, cols[in_c], np.where(cols[in_c] == self.il, m, m + 1))
        m_row = np.bincount(slot, weights=self.h[rows[in_c] // 3] * fd_values[in_c],
                            minlength=m + 2)
        return np.concatenate((-self.p.eps * self.h, [self.p.eps, 0.0], m_row, [0.0]))
