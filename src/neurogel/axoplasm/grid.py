"""Finite-volume mesh on the scaled coordinate ``y = x / l(t)`` of Appendix B (Eq. eq:def:y).

The mesh is graded towards the tip ``y = 1`` so that both boundary layers stay resolved: the
cortical velocity layer of width ``sqrt(w/a)`` and the density layer of width
``sqrt((1-w)(1+1/a)/eps)``.  With ``s`` uniform on [0, 1] and ``xi = l (1 - y)`` the distance
to the tip, the faces are

    xi(s) = l sinh(beta (1 - s)) / sinh(beta),   sinh(beta) = l / ell,

so cells are uniform (size ``~ ell beta / N``) within ``ell`` of the tip and grow
geometrically (ratio ``exp(beta/N)``) towards the soma; ``ell`` is the narrower layer.  The
mapping is smooth and fixed for given ``(l, ell)``, so refining ``N`` gives the design order.

When ``l`` has changed by a set factor the solver builds a new mesh for the current length
and moves the cell averages with :func:`remap` (exactly conservative).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["Mesh", "graded_mesh", "uniform_mesh", "remap"]


@dataclass(frozen=True, eq=False)
class Mesh:
    """Faces ``0 = y_0 < ... < y_N = 1`` of ``N`` cells in the scaled coordinate.

    Attributes
    ----------
    faces : ndarray, shape (N + 1,)
        Cell faces; the cortical velocity ``v`` lives on them (nodes).
    designed_for : float
        The length ``l`` the grading was designed for (``nan`` for a uniform mesh).
    """

    faces: NDArray[np.float64]
    designed_for: float = math.nan

    def __post_init__(self) -> None:
        f = np.asarray(self.faces, dtype=float)
        if f.ndim != 1 or f.size < 3 or f[0] != 0.0 or f[-1] != 1.0 or np.any(np.diff(f) <= 0):
            raise ValueError("mesh faces must increase strictly from 0 to 1 (at least 2 cells)")
        object.__setattr__(self, "faces", f)

    @property
    def n(self) -> int:
        """Number of cells."""
        return self.faces.size - 1

    @property
    def widths(self) -> NDArray[np.float64]:
        """Cell widths ``h_i = y_{i+1/2} - y_{i-1/2}``, shape (N,)."""
        return np.diff(self.faces)

    @property
    def centers(self) -> NDArray[np.float64]:
        """Cell midpoints, shape (N,)."""
        return 0.5 * (self.faces[1:] + self.faces[:-1])


def _grading(length: float, layer: float) -> float:
    """``beta`` with ``sinh(beta) = l / layer`` (0 for a uniform mesh when l << layer)."""
    return math.asinh(max(length / layer, 0.0))


def graded_mesh(n: int, length: float, layer: float) -> Mesh:
    """Mesh of ``n`` cells graded towards the tip for a neurite of length ``length``.

    Parameters
    ----------
    n : int
        Number of cells, >= 2.
    length : float
        Current length ``l > 0`` (x-units).
    layer : float
        Width ``ell > 0`` (x-units) to be resolved at the tip.

    Examples
    --------
    >>> m = graded_mesh(8, 100.0, 1.0)
    >>> m.n, bool(m.widths[-1] < m.widths[0])
    (8, True)
    """
    if n < 2:
        raise ValueError(f"number of cells 'n' must be >= 2, got {n!r}")
    if not (length > 0.0 and layer > 0.0):
        raise ValueError("mesh 'length' and 'layer' must be positive")
    beta = _grading(length, layer)
    s = np.linspace(0.0, 1.0, n + 1)
    if beta < 1e-8:
        faces = s
    else:
        faces = 1.0 - np.sinh(beta * (1.0 - s)) / math.sinh(beta)
    faces[0], faces[-1] = 0.0, 1.0
    return Mesh(faces, designed_for=float(length))


def uniform_mesh(n: int) -> Mesh:
    """Uniform mesh of ``n`` cells (the grid of the paper's explicit scheme)."""
    if n < 2:
        raise ValueError(f"number of cells 'n' must be >= 2, got {n!r}")
    return Mesh(np.linspace(0.0, 1.0, n + 1))


def remap(values: NDArray[np.float64], old: Mesh, new: Mesh) -> NDArray[np.float64]:
    """Conservative remap of cell averages from ``old`` to ``new`` (same interval [0, 1]).

    A limited piecewise-linear reconstruction on ``old`` is integrated exactly over the cells
    of ``new``; the integral over [0, 1] is preserved to round-off and positive averages stay
    positive.

    Examples
    --------
    >>> old, new = uniform_mesh(4), graded_mesh(6, 10.0, 1.0)
    >>> u = np.array([1.0, 2.0, 3.0, 2.0])
    >>> bool(abs((remap(u, old, new) * new.widths).sum() - (u * old.widths).sum()) < 1e-14)
    True
    """
    u = np.asarray(values, dtype=float)
    c, h = old.centers, old.widths
    slope = np.zeros_like(u)
    dl = (u[1:-1] - u[:-2]) / (c[1:-1] - c[:-2])
    dr = (u[2:] - u[1:-1]) / (c[2:] - c[1:-1])
    # monotonised-central limiter keeps the reconstruction within neighbouring averages
    mc = np.minimum(np.minimum(2.0 * np.abs(dl), 2.0 * np.abs(dr)), 0.5 * np.abs(dl + dr))
    slope[1:-1] = np.where(dl * dr > 0.0, np.sign(dl) * mc, 0.0)

    def primitive(y: NDArray[np.float64]) -> NDArray[np.float64]:
        """Integral of the reconstruction from 0 to y."""
        k = np.clip(np.searchsorted(old.faces, y, side="right") - 1, 0, old.n - 1)
        left = old.faces[k]
        cum = np.concatenate(([0.0], np.cumsum(u * h)))
        d = y - left
        return cum[k] + u[k] * d + 0.5 * slope[k] * ((y - c[k]) ** 2 - (left - c[k]) ** 2)

    total = primitive(new.faces)
    total[0], total[-1] = 0.0, float(np.sum(u * h))
    return np.diff(total) / new.widths
