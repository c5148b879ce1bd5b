"""Graded Chebyshev collocation mesh on the scaled coordinate ``y = x / l`` (Appendix B).

The fields of the steady problems vary on three scales at once: the cortical velocity layer
``sqrt(w / a)`` (about 1), the density layer ``sqrt((1 - w)(1 + 1/a) / eps)`` (about 100 at
``eps = 1e-3``) and the length ``l`` of the neurite or of the truncated semi-infinite domain
(thousands).  All the structure sits at the tip ``y = 1``.  The mesh composes Chebyshev-Gauss-
Lobatto points in ``s in [0, 1]`` with the exponential grading

    1 - y = expm1(beta (1 - s)) / expm1(beta),

so that the distance to the tip, ``l (1 - y)``, grows geometrically from ``l / expm1(beta)``;
``beta = log1p(l / tip_scale)`` puts the first geometric scale at ``tip_scale``.  The map is
analytic, so collocation keeps its spectral (exponential) convergence for every ``l``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

__all__ = ["KEPT_MESHES", "ChebyshevMesh", "chebyshev_matrix", "grading_for"]


@functools.lru_cache(maxsize=64)
def chebyshev_matrix(n: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Chebyshev-Gauss-Lobatto points on ``[0, 1]`` (increasing) and their derivative matrix.

    Parameters
    ----------
    n : int
        Polynomial degree (``n + 1`` points), ``n >= 2``.

    Returns
    -------
    s : ndarray, shape (n + 1,)
        Points ``(1 - cos(pi j / n)) / 2`` (read-only: cached per degree).
    D : ndarray, shape (n + 1, n + 1)
        ``(D f)_i = p'(s_i)`` for the interpolant ``p`` of ``f``.

    Examples
    --------
    >>> s, D = chebyshev_matrix(8)
    >>> bool(np.allclose(D @ s**3, 3 * s**2))
    True
    """
    if n < 2:
        raise ValueError(f"chebyshev degree n must be >= 2, got {n!r}")
    j = np.arange(n + 1)
    xi = -np.cos(np.pi * j / n)  # increasing on [-1, 1]
    c = np.ones(n + 1)
    c[0] = c[-1] = 2.0
    c *= (-1.0) ** j
    dx = xi[:, None] - xi[None, :]
    D = np.outer(c, 1.0 / c) / (dx + np.eye(n + 1))
    D -= np.diag(D.sum(axis=1))  # negative-sum trick for the diagonal
    s, D = (xi + 1.0) / 2.0, 2.0 * D
    s.flags.writeable = False  # cached: shared by every mesh of degree n
    D.flags.writeable = False
    return s, D


def grading_for(length: float, tip_scale: float) -> float:
    """Grading exponent ``beta = log1p(length / tip_scale)`` (0 for a uniform map)."""
    if not (length > 0 and tip_scale > 0):
        raise ValueError(f"length and tip_scale must be positive, got {length!r}, {tip_scale!r}")
    return math.log1p(length / tip_scale)


@dataclass(frozen=True)
class ChebyshevMesh:
    """Collocation points ``y`` in ``[0, 1]`` (``y = 0`` base, ``y = 1`` tip) and operators.

    Parameters
    ----------
    n : int
        Polynomial degree; the mesh has ``n + 1`` points.
    beta : float
        Grading exponent, ``>= 0`` (0: plain Chebyshev points in ``y``).

    Attributes
    ----------
    y : ndarray, shape (n + 1,)
        Points in the scaled coordinate.
    Dy, Dyy : ndarray, shape (n + 1, n + 1)
        First and second derivative matrices with respect to ``y``.
    weights : ndarray, shape (n + 1,)
        Clenshaw-Curtis quadrature weights for integrals over ``y in [0, 1]``.
    """

    n: int
    beta: float
    y: NDArray[np.float64] = field(init=False, repr=False)
    Dy: NDArray[np.float64] = field(init=False, repr=False)
    Dyy: NDArray[np.float64] = field(init=False, repr=False)
    weights: NDArray[np.float64] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        if not (isinstance(self.n, int | np.integer) and self.n >= 4):
            raise ValueError(f"mesh degree n must be an integer >= 4, got {self.n!r}")
        if not (math.isfinite(self.beta) and self.beta >= 0):
            raise ValueError(f"mesh grading beta must be finite and >= 0, got {self.beta!r}")
        s, Ds = chebyshev_matrix(int(self.n))
        t = 1.0 - s
        if self.beta < 1e-8:
            y, ys = s.copy(), np.ones_like(s)
        else:
            scale = math.expm1(self.beta)
            y = 1.0 - np.expm1(self.beta * t) / scale
            ys = self.beta * np.exp(self.beta * t) / scale
        y[0], y[-1] = 0.0, 1.0
        Dy = Ds / ys[:, None]
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "Dy", Dy)
        object.__setattr__(self, "Dyy", Dy @ Dy)
        object.__setattr__(self, "weights", _clenshaw_curtis(int(self.n)) * ys)

    @classmethod
    def for_length(cls, n: int, length: float, tip_scale: float) -> ChebyshevMesh:
        """Mesh for a domain of ``length`` whose finest structure at the tip is ``tip_scale``.

        One object per degree and grading among the last :data:`KEPT_MESHES` (its arrays
        read-only): the systems of equal axoplasms (the thresholds down a column of a
        whole-neurite plane) share their mesh instead of building it again.
        """
        return _graded(cls, int(n), grading_for(length, tip_scale))

    def chebyshev_variable(self, y: NDArray[np.float64]) -> NDArray[np.float64]:
        """Inverse of the grading: the Chebyshev variable ``s`` of points ``y`` in [0, 1]."""
        y = np.clip(np.asarray(y, dtype=float), 0.0, 1.0)
        if self.beta < 1e-8:
            return y
        return 1.0 - np.log1p((1.0 - y) * math.expm1(self.beta)) / self.beta

    def interpolate(self, f: NDArray[np.float64], y: NDArray[np.float64]) -> NDArray[np.float64]:
        """Values at ``y`` of the interpolant of nodal values ``f`` (shape ``(n + 1,)``, or
        ``(n + 1, k)`` for ``k`` fields at once): ``interpolation_matrix(y) @ f``."""
        return self.interpolation_matrix(y) @ np.asarray(f)

    def interpolation_matrix(self, y: NDArray[np.float64]) -> NDArray[np.float64]:
        """The matrix, shape ``(len(y), n + 1)``, that maps nodal values to the values of
        their interpolant at ``y``.

        Barycentric formula of the second kind with the Chebyshev-Lobatto weights
        ``(-1)^j``, halved at both ends; a point on a node takes that node's value.
        """
        nodes, _ = chebyshev_matrix(int(self.n))
        weights = (-1.0) ** np.arange(self.n + 1)
        weights[[0, -1]] *= 0.5
        s = self.chebyshev_variable(np.atleast_1d(y))
        diff = s[:, None] - nodes[None, :]
        exact = diff == 0.0
        diff[exact] = 1.0
        kernel = weights / diff
        kernel /= kernel.sum(axis=1)[:, None]
        rows, cols = np.nonzero(exact)
        kernel[rows] = 0.0
        kernel[rows, cols] = 1.0
        return kernel

    def integrate(self, f: NDArray[np.float64]) -> float:
        """``int_0^1 f dy`` by Clenshaw-Curtis quadrature in the Chebyshev variable."""
        return float(self.weights @ f)


#: Graded meshes that :meth:`ChebyshevMesh.for_length` keeps (about 70 kB each at degree 64).
KEPT_MESHES = 256


@functools.lru_cache(maxsize=KEPT_MESHES)
def _graded(cls: type[ChebyshevMesh], n: int, beta: float) -> ChebyshevMesh:
    """The mesh of :meth:`ChebyshevMesh.for_length`, its arrays read-only (it is shared)."""
    mesh = cls(n, beta)
    for name in ("y", "Dy", "Dyy", "weights"):
        getattr(mesh, name).flags.writeable = False
    return mesh


@functools.lru_cache(maxsize=64)
def _clenshaw_curtis(n: int) -> NDArray[np.float64]:
    """Clenshaw-Curtis weights on the points of :func:`chebyshev_matrix` (interval [0, 1])."""
    theta = np.pi * np.arange(n + 1) / n
    w = np.zeros(n + 1)
    v = np.ones(n - 1)
    if n % 2 == 0:
        w[0] = w[n] = 1.0 / (n**2 - 1)
        for k in range(1, n // 2):
            v -= 2.0 * np.cos(2 * k * theta[1:-1]) / (4 * k**2 - 1)
        v -= np.cos(n * theta[1:-1]) / (n**2 - 1)
    else:
        w[0] = w[n] = 1.0 / n**2
        for k in range(1, (n - 1) // 2 + 1):
            v -= 2.0 * np.cos(2 * k * theta[1:-1]) / (4 * k**2 - 1)
    w[1:-1] = 2.0 * v / n
    w /= 2.0
    w.flags.writeable = False
    return w
