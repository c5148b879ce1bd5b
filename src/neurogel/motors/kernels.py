"""Compiled (numba) kernels of the three-field model, tested against the numpy references.

:func:`motor_rows_kernel` fills the motor rows of
:meth:`neurogel.motors.discretization.MotorDiscretization.rhs` (the ``c_hat`` rows and the
motor exchange ``M``) and adds the motor terms to the momentum rows; :func:`residual` is the
whole residual: the axoplasm's rows (:func:`neurogel.axoplasm.kernels.tip_rows`) on the
``(rho_hat, v)`` unknowns plus the motor rows.  :func:`jacobian` takes coloured forward
differences of it (the increments of :meth:`MotorDiscretization.fd_steps`), the source row
exact and the motor-exchange row the ``h``-weighted sum of the ``c_hat`` rows.  With the
axoplasm's :func:`~neurogel.axoplasm.kernels.admissible` and
:func:`~neurogel.axoplasm.kernels.error_weights` (they read the unknowns per cell from
``dims``) these are the model's :class:`neurogel.engine.protocol.CompiledKernels`.

``geo`` and ``dims`` are the axoplasm's; ``par`` is the axoplasm's followed by the motor groups
``D, tau_c, c_tip`` (slots :data:`D`, :data:`TAU_C`, :data:`C_TIP`).
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import NDArray

from ..axoplasm.kernels import bernoulli_pair, source_row, tip_rows

__all__ = ["motor_rows_kernel", "residual", "jacobian", "jacobian_residuals", "D", "TAU_C",
           "C_TIP"]

Array = NDArray[np.float64]
#: slots of the motor groups in ``par``
D, TAU_C, C_TIP = 11, 12, 13


def jacobian_residuals(half_band: int) -> int:
    """Residual evaluations of one :func:`jacobian`: one per colour of the band, the three
    border columns ``l, V, Q`` and the unperturbed one."""
    return 2 * half_band + 1 + 4


@numba.njit(cache=True)
def motor_rows_kernel(z: NDArray[np.float64], h: NDArray[np.float64],
                      y: NDArray[np.float64], dc: NDArray[np.float64],
                      dual: NDArray[np.float64], tip_gap: float, w: float, Qc: float,
                      D: float, tau_c: float, c_tip: float, out: NDArray[np.float64]) -> None:
    """Fill the ``c_hat`` rows and the ``M`` row of ``out`` and add the motor terms to its
    momentum rows (``out`` already holds the axoplasm's rows)."""
    n = h.size
    m = 3 * n
    length = z[m]
    V = z[m + 1]
    diff = D / length
    flux_left = 0.0
    exchange = 0.0
    for i in range(n):
        q = z[3 * i + 1]
        if i < n - 1:
            right, dist, drift = z[3 * i + 4], dc[i], z[3 * i + 2] - y[i + 1] * V
        else:
            right, dist, drift = length * c_tip, tip_gap, z[3 * i + 2] - V
        b_plus, b_minus = bernoulli_pair(drift * dist / diff)
        flux_right = diff / dist * (b_minus * q - b_plus * right) / length
        turnover = (length - q) / tau_c
        out[3 * i + 1] = -(flux_right - flux_left) / h[i] + turnover
        exchange += h[i] * turnover
        flux_left = flux_right
        c_here = q / length
        jump = (z[3 * i + 4] / length - c_here) if i < n - 1 else (1.0 - c_here)
        out[3 * i + 2] += w * Qc * jump / (length * dual[i])
    out[m + 4] = exchange - flux_left


@numba.njit(cache=True)
def residual(z: Array, geo: Array, dims: NDArray[np.int64], par: Array, out: Array) -> None:
    """``f(z)`` of :meth:`neurogel.motors.discretization.MotorDiscretization.rhs`: the
    axoplasm's rows on ``(rho_hat, v)`` plus the motor field."""
    n = dims[0]
    m = 3 * n
    za = np.empty(2 * n + 4)
    fa = np.empty(2 * n + 4)
    for i in range(n):
        za[2 * i] = z[3 * i]
        za[2 * i + 1] = z[3 * i + 2]
    for k in range(4):
        za[2 * n + k] = z[m + k]
    tip_rows(za, geo, n, par, fa)
    for i in range(n):
        out[3 * i] = fa[2 * i]
        out[3 * i + 2] = fa[2 * i + 1]
    for k in range(4):
        out[m + k] = fa[2 * n + k]
    motor_rows_kernel(z, geo[0:n], geo[n:2 * n + 1], geo[2 * n + 1:3 * n], geo[3 * n:4 * n],
                      geo[4 * n + 2], par[0], par[3], par[D], par[TAU_C], par[C_TIP], out)


@numba.njit(cache=True)
def jacobian(z: Array, f0: Array, geo: Array, dims: NDArray[np.int64], par: Array, Jb: Array,
             JB: Array, JC: Array, JD: Array, work: Array, zp: Array) -> None:
    """Coloured forward differences of :func:`residual` at ``z`` (residual ``f0``) in the
    bordered banded storage of :class:`neurogel.engine.protocol.CompiledKernels` (those of
    :meth:`neurogel.engine.protocol.BorderedBandModel.jacobian`), the source row exact and
    the motor-exchange row ``h``-weighted sums of the ``c_hat`` rows."""
    n, p = dims[0], dims[1]
    m = p * n
    h = geo[0:n]
    source_row(geo, n, p, par, JC, JD)
    size = z.size
    kl = (Jb.shape[1] - 1) // 2
    colours = 2 * kl + 1
    r_typ = 1e-300
    q_typ = 1e-300
    v_typ = max(abs(z[m + 1]), 1e-2)
    for i in range(n):
        r_typ = max(r_typ, abs(z[p * i]))
        v_typ = max(v_typ, abs(z[p * i + p - 1]))
        q_typ = max(q_typ, abs(z[3 * i + 1]))
    delta = np.empty(size)
    for j in range(size):
        if j < m:
            kind = j % p
            typ = v_typ if kind == p - 1 else 1e-3 * (r_typ if kind == 0 else q_typ)
        elif j == m:
            typ = z[m]
        elif j == m + 1:
            typ = v_typ
        else:
            typ = 1.0
        delta[j] = 1.5e-8 * max(abs(z[j]), typ)
        if (j < m and j % p == p - 1) or j == m + 1:
            delta[j] *= 100.0
    Jb[:, :] = 0.0
    JB[:, :] = 0.0
    for color in range(colours):                 # the band columns
        for k in range(size):
            zp[k] = z[k]
        for j in range(color, m, colours):
            zp[j] += delta[j]
        residual(zp, geo, dims, par, work)
        for j in range(color, m, colours):
            for r in range(max(0, j - kl), min(m, j + kl + 1)):
                Jb[r, j - r + kl] = (work[r] - f0[r]) / delta[j]
        for j in (m - 2 * p, m - p, m - 1):     # the Stefan row
            if j % colours == color:
                JC[1, j] = (work[m + 1] - f0[m + 1]) / delta[j]
    for col in (m, m + 1, m + 3):               # l, V and Q, one column each
        for k in range(size):
            zp[k] = z[k]
        zp[col] += delta[col]
        residual(zp, geo, dims, par, work)
        bc = col - m
        if col == m + 3:
            JB[m - 1, bc] = (work[m - 1] - f0[m - 1]) / delta[col]
        else:
            for r in range(m):
                JB[r, bc] = (work[r] - f0[r]) / delta[col]
        for r in range(4):
            if r == 2:
                continue                         # the source row is exact, above
            JD[r, bc] = (work[m + r] - f0[m + r]) / delta[col]
    for i in range(n):                           # motor exchange: sum of the c_hat rows
        r = 3 * i + 1
        for k in range(colours):
            c = r + k - kl
            if 0 <= c < m:
                JC[4, c] += h[i] * Jb[r, k]
        for bc in range(4):
            JD[4, bc] += h[i] * JB[r, bc]
