"""Butcher tableaus of the stiffly accurate ESDIRK pairs of the time-dependent solver.

Both methods have an explicit first stage (the derivative at the start of the step, reused
from the end of the previous one), equal diagonal entries ``gamma`` (one LU of
``M - h gamma J`` per step size), and a last stage equal to the new solution (stiff accuracy:
the algebraic rows hold at the end of every step).  Both are L-stable, and both embedded
estimates are of a second-order solution, so the step-size factor is ``error^(-1/3)``.

``trbdf2`` (Bank et al. 1985; Hosea & Shampine 1996): second order, two implicit stages,
``gamma = 2 - sqrt(2)``, ``d = gamma / 2``, ``w = sqrt(2) / 4``::

    c = (0, gamma, 1),  A = [[0, 0, 0], [d, d, 0], [w, w, d]],
    embedded (third order) weights ((1 - w)/3, (3 w + 1)/3, d/3).

``esdirk3``: third order with stage order two, three implicit stages, derived here from
the order conditions: ``gamma`` is the root near 0.4359 of ``6 g^3 - 18 g^2 + 9 g - 1 = 0``
(the stability function's numerator then has degree 2, so ``R(-inf) = 0``),
``c = (0, 2 gamma, 3/5, 1)``; the stage-order conditions ``sum_j a_ij c_j = c_i^2 / 2`` fix
the third row, and ``sum b = 1``, ``sum b c = 1/2``, ``sum b c^2 = 1/3`` the weights (the
fourth condition ``sum b A c = 1/6`` then holds by the stage order).  The embedded
second-order weights are ``b_hat = alpha a_2 + beta a_3 + delta a_4`` (a combination of the
implicit rows, which keeps ``R_hat`` bounded at infinity) with ``alpha = -1/2`` and
``beta, delta`` from ``sum b_hat = 1``, ``sum b_hat c = 1/2``: ``R_hat`` is A-stable with
``|R_hat(-inf)| = 0.28``.  The solution advances with the third-order weights.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Tableau", "TRBDF2_TABLEAU", "ESDIRK3_TABLEAU", "TABLEAUS", "stability_function"]

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Tableau:
    """A stiffly accurate ESDIRK pair.

    Attributes
    ----------
    name : str
        Its name in :class:`neurogel.axoplasm.SolverOptions` (``method``).
    A : ndarray (s, s)
        Lower triangular, first row zero, diagonal ``gamma`` from the second row, last row
        the weights ``b``.
    c : ndarray (s,)
        Stage times ``sum_j a_ij``.
    E : ndarray (s,)
        ``b - b_hat``: the error estimate is ``h sum_j E_j F_j``.
    order : int
        Order of the advancing solution.
    """

    name: str
    A: Array
    c: Array
    E: Array
    order: int

    @property
    def stages(self) -> int:
        """Number of stages ``s`` (the first explicit)."""
        return self.c.size

    @property
    def gamma(self) -> float:
        """The diagonal entry."""
        return float(self.A[1, 1])

    @property
    def b_hat(self) -> Array:
        """Embedded weights."""
        return self.A[-1] - self.E


def _trbdf2() -> Tableau:
    g = 2.0 - math.sqrt(2.0)
    d, w = g / 2.0, math.sqrt(2.0) / 4.0
    A = np.array([[0.0, 0.0, 0.0], [d, d, 0.0], [w, w, d]])
    b_hat = np.array([(1.0 - w) / 3.0, (3.0 * w + 1.0) / 3.0, d / 3.0])
    return Tableau("trbdf2", A, A.sum(axis=1), A[-1] - b_hat, 2)


def _esdirk3() -> Tableau:
    roots = np.roots([6.0, -18.0, 9.0, -1.0])
    g = float(min(roots.real, key=lambda r: abs(r - 0.4359)))
    g = g - (6 * g**3 - 18 * g**2 + 9 * g - 1) / (18 * g**2 - 36 * g + 9)   # one polish
    c2, c3 = 2.0 * g, 0.6
    a32 = (0.5 * c3 * c3 - g * c3) / c2
    a31 = c3 - a32 - g
    b2, b3 = np.linalg.solve(np.array([[c2, c3], [c2 * c2, c3 * c3]]),
                             np.array([0.5 - g, 1.0 / 3.0 - g]))
    b1 = 1.0 - g - b2 - b3
    A = np.array([[0.0, 0.0, 0.0, 0.0], [g, g, 0.0, 0.0], [a31, a32, g, 0.0],
                  [b1, b2, b3, g]])
    c = np.array([0.0, c2, c3, 1.0])
    rows = A[1:]
    alpha = -0.5
    beta, delta = np.linalg.solve(
        np.array([[rows[1].sum(), rows[2].sum()], [rows[1] @ c, rows[2] @ c]]),
        np.array([1.0 - alpha * rows[0].sum(), 0.5 - alpha * rows[0] @ c]))
    b_hat = alpha * rows[0] + beta * rows[1] + delta * rows[2]
    return Tableau("esdirk3", A, c, A[-1] - b_hat, 3)


TRBDF2_TABLEAU = _trbdf2()
ESDIRK3_TABLEAU = _esdirk3()
TABLEAUS = {t.name: t for t in (TRBDF2_TABLEAU, ESDIRK3_TABLEAU)}


def stability_function(weights: Array, A: Array, z: complex | Array) -> complex | Array:
    """``R(z) = 1 + z weights^T (I - z A)^{-1} 1`` of the method ``(A, weights)``.

    Examples
    --------
    >>> abs(stability_function(ESDIRK3_TABLEAU.A[-1], ESDIRK3_TABLEAU.A, -1e9)) < 1e-6
    True
    """
    zs = np.atleast_1d(np.asarray(z, dtype=complex))
    s = A.shape[0]
    out = np.array([1.0 + zk * weights @ np.linalg.solve(np.eye(s) - zk * A, np.ones(s))
                    for zk in zs])
    return out if np.ndim(z) else complex(out[0])
