"""The no-microtubule ("fluid") limit w -> 1 of Sec. II.E.

With ``w = 1`` Eq. Model_final_sim_nd_1 reads ``v'' - a v = 0`` with ``v(0) = 0`` and
``v'(l) = Q - Qc``, and the Stefan condition Eq. Stefan_condition_nd reduces to
``dl/dt = v(l)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["velocity", "tip_velocity", "length", "limiting_velocity"]


def velocity(x: ArrayLike, length_: float, a: float, Q: float, Qc: float) -> NDArray[np.float64]:
    """Cortical velocity ``v(x) = (Q - Qc) sinh(sqrt(a) x) / (sqrt(a) cosh(sqrt(a) l))``.

    Examples
    --------
    >>> float(velocity(0.0, 1.0, 0.1, 0.5, 0.3))
    0.0
    """
    s = np.sqrt(a)
    x = np.asarray(x, dtype=float)
    # sinh(s x)/cosh(s l) written with exponentials of non-positive arguments
    return (Q - Qc) / s * (np.exp(s * (x - length_)) - np.exp(-s * (x + length_))) / (
        1.0 + np.exp(-2.0 * s * length_)
    )


def tip_velocity(length_: ArrayLike, a: float, Q: float, Qc: float) -> NDArray[np.float64]:
    """Tip ODE right-hand side ``dl/dt = (Q - Qc) tanh(sqrt(a) l) / sqrt(a)``."""
    s = np.sqrt(a)
    return (Q - Qc) / s * np.tanh(s * np.asarray(length_, dtype=float))


def length(t: ArrayLike, l0: float, a: float, Q: float, Qc: float) -> NDArray[np.float64]:
    """Closed-form solution of the tip ODE: ``sinh(sqrt(a) l) = sinh(sqrt(a) l0) e^{(Q-Qc) t}``.

    Examples
    --------
    >>> float(length(0.0, 2.0, 0.1, 0.5, 0.3))
    2.0
    """
    s = np.sqrt(a)
    t = np.asarray(t, dtype=float)
    z = np.log(np.sinh(s * l0)) + (Q - Qc) * t
    # arcsinh(e^z) = z + log(1 + sqrt(1 + e^{-2z})) for z >= 0, without overflow
    zp = np.maximum(z, 0.0)
    out = np.where(z >= 0.0, zp + np.log1p(np.sqrt(1.0 + np.exp(-2.0 * zp))),
                   np.arcsinh(np.exp(np.minimum(z, 0.0))))
    return out / s


def limiting_velocity(a: float, Q: float, Qc: float) -> float:
    """Long-time tip velocity ``(Q - Qc)/sqrt(a)`` for ``Q >= Qc`` (0 below: collapse)."""
    return max(Q - Qc, 0.0) / float(np.sqrt(a))
