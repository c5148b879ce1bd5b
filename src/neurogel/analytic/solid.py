"""The no-cortex ("solid") limit w -> 0 of Sec. II.E: a travelling wave of the density.

With ``w = 0`` the momentum balance gives ``v = -rho'/(a rho)`` and the density obeys the
linear equation ``rho_t - (1 + 1/a) rho'' = eps (1 - rho)``.  In the frame ``y = x - V t`` of
the tip the wave solves ``-V rho' - D rho'' = eps (1 - rho)`` with ``D = 1 + 1/a``,
``rho(0) = exp(Qmu - Q)`` and the Stefan condition ``V = -D rho'(0) / rho(0)``.

The general form :func:`tip_velocity_effective` with an effective diffusivity ``D`` also
serves the large-eps limit (see :mod:`neurogel.analytic.large_eps`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "driving_force",
    "layer_length",
    "density",
    "tip_velocity",
    "tip_velocity_effective",
    "microtubule_velocity",
]


def driving_force(Q: float, Qmu: float) -> float:
    """``p(Q) = exp(Q - Qmu) - 1 > -1``."""
    return math.expm1(Q - Qmu)


def layer_length(a: float, eps: float, Q: float, Qmu: float) -> float:
    """Boundary-layer size ``l(Q) = sqrt((1 + 1/a)(1 + p) / eps)``."""
    return math.sqrt((1.0 + 1.0 / a) * (1.0 + driving_force(Q, Qmu)) / eps)


def density(y: ArrayLike, a: float, eps: float, Q: float, Qmu: float) -> NDArray[np.float64]:
    """Travelling-wave density ``rho(y) = 1 - p/(1+p) exp(y / l(Q))`` for ``y <= 0``.

    Examples
    --------
    >>> round(float(density(0.0, 0.1, 1e-3, 0.05, 0.03)), 12) == round(math.exp(0.03 - 0.05), 12)
    True
    """
    p = driving_force(Q, Qmu)
    return 1.0 - p / (1.0 + p) * np.exp(np.asarray(y, dtype=float) / layer_length(a, eps, Q, Qmu))


def tip_velocity_effective(D: float, eps: float, Q: float, Qmu: float) -> float:
    """``V = p sqrt(eps D / (1 + p))`` for a linear diffusivity ``D``."""
    p = driving_force(Q, Qmu)
    return p * math.sqrt(eps * D / (1.0 + p))


def tip_velocity(a: float, eps: float, Q: float, Qmu: float) -> float:
    """Tip velocity ``V_n = p sqrt(eps (1 + 1/a)) / sqrt(1 + p)`` of the w -> 0 wave.

    Examples
    --------
    >>> tip_velocity(0.1, 1e-3, 0.03, 0.03)
    0.0
    """
    return tip_velocity_effective(1.0 + 1.0 / a, eps, Q, Qmu)


def microtubule_velocity(
    y: ArrayLike, a: float, eps: float, Q: float, Qmu: float
) -> NDArray[np.float64]:
    """``v_mu = -(1 + 1/a) rho'/rho = p (1+1/a) e^{y/l} / (l (1 + p - p e^{y/l}))``.

    The printed intermediate expression has the opposite sign; see docs/errata.md.
    """
    p = driving_force(Q, Qmu)
    ell = layer_length(a, eps, Q, Qmu)
    e = np.exp(np.asarray(y, dtype=float) / ell)
    return p * (1.0 + 1.0 / a) * e / (ell * (1.0 + p - p * e))
