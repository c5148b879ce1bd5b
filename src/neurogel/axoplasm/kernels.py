"""Compiled (numba) kernels of the engine's residuals, tested against the numpy references.

:func:`rhs_kernel` is :meth:`Discretization.rhs` (the axoplasm,
:mod:`neurogel.axoplasm.discretization`); :func:`motor_rows_kernel` adds the optional motor
field of :class:`neurogel.motors.discretization.MotorDiscretization` (its rows and its terms
in the momentum rows).  Same formulas as the numpy references, one loop over the cells.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = ["rhs_kernel", "motor_rows_kernel", "positive_finite", "bernoulli_pair"]


@numba.njit(cache=True, inline="always")
def bernoulli_pair(z: float) -> tuple[float, float]:
    """``(B(z), B(-z))`` from one exponential, ``B(-z) = B(z) + z``."""
    az = min(abs(z), 600.0)
    if az < 1e-5:
        b = 1.0 - 0.5 * az + az * az / 12.0
    else:
        b = az / math.expm1(az)
    return (b, b + abs(z)) if z >= 0.0 else (b + abs(z), b)


@numba.njit(cache=True)
def rhs_kernel(z: NDArray[np.float64], h: NDArray[np.float64], y: NDArray[np.float64],
               dc: NDArray[np.float64], dual: NDArray[np.float64], wa: float, wb: float,
               w: float, a: float, eps: float, Qc: float, Qmu: float, tip_frame: float,
               out: NDArray[np.float64]) -> float:
    """Fill ``out[:2N]`` (matter and momentum rows) and return the Stefan velocity.

    The mesh points move at ``y V`` (the mesh stretches with the neurite), or with
    ``tip_frame = 1`` at ``V`` (it translates with the tip: the travelling-wave form, where
    the material leaves through the base face at the upwind density,
    :attr:`Discretization.tip_frame`)."""
    n = h.size
    length = z[2 * n]
    V = z[2 * n + 1]
    Q = z[2 * n + 3]
    D = (1.0 - w) / length
    flux_left = -tip_frame * V * z[0] / length
    for i in range(n):
        r = z[2 * i]
        if i < n - 1:
            drift = z[2 * i + 1] - ((1.0 - tip_frame) * y[i + 1] + tip_frame) * V
            pe = drift * dc[i] / D
            b_plus, b_minus = bernoulli_pair(pe)
            flux_right = D / dc[i] * (b_minus * r - b_plus * z[2 * i + 2]) / length
        else:
            flux_right = 0.0
        out[2 * i] = -(flux_right - flux_left) / h[i] + eps * (length - r)
        flux_left = flux_right
    v_prev = 0.0
    dv_left = 0.0
    log_here = math.log(z[0])
    for k in range(n):
        vk = z[2 * k + 1]
        dv_left = (vk - v_prev) / (length * h[k])
        if k < n - 1:
            dv_right = (z[2 * k + 3] - vk) / (length * h[k + 1])
            log_next = math.log(z[2 * k + 2])
            grad_log = log_next - log_here
            log_here = log_next
        else:
            dv_right = Q - Qc
            grad_log = math.log(length) + Qmu - Q - log_here
        dual_x = length * dual[k]
        out[2 * k + 1] = (w * (dv_right - dv_left) - a * vk * dual_x
                          - (1.0 - w) * grad_log) / dual_x
        v_prev = vk
    r_tip = length * math.exp(Qmu - Q)
    dr = wa * (z[2 * n - 2] - r_tip) + wb * (z[2 * n - 4] - r_tip)
    return z[2 * n - 1] - (1.0 - w) * dr / (length * r_tip)


@numba.njit(cache=True)
def positive_finite(z: NDArray[np.float64], n: int) -> int:
    """0 if ``z`` is finite with ``rho_hat_i = z[2i] > 0`` (``i < n``) and ``l = z[2n] > 0``;
    1 if some entry is not finite; 2 if a density or the length is not positive."""
    bad = 0
    for i in range(z.size):
        if not math.isfinite(z[i]):
            return 1
    for i in range(n):
        if not z[2 * i] > 0.0:
            bad = 2
    if not z[2 * n] > 0.0:
        bad = 2
    return bad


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
