"""Compiled (numba) motor rows of :meth:`.discretization.MotorDiscretization.rhs`, tested
against the numpy reference :meth:`~.discretization.MotorDiscretization.rhs_reference`.

Same formulas, one loop over the cells; see :mod:`neurogel.motors.discretization`.
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import NDArray

from ..axoplasm.kernels import bernoulli_pair

__all__ = ["motor_rows_kernel"]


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
