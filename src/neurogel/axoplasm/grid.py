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


def remap(values: NDArray[np.float64], old: Mesh, new: Mesh,
          right_value: float | None = None) -> NDArray[np.float64]:
    """Conservative remap of cell averages from ``old`` to ``new`` (same interval [0, 1]).

    A piecewise-quadratic reconstruction on ``old`` is integrated exactly over the cells of
    ``new``: in each cell the parabola with that cell's average that also has the averages
    of the two neighbouring cells (third order for smooth data).  At ``y = 0`` the
    neighbour is the mirror image of the first cell (the symmetry ``rho'(0) = 0``); at
    ``y = 1`` the point value ``right_value`` (the known tip density ``l exp(Qmu - Q)``) is
    used when given, else the two cells to the left.  If that would give a non-positive
    average, a limited piecewise-linear reconstruction is used instead (positive averages
    stay positive).  The integral over [0, 1] is preserved to round-off either way.

    Examples
    --------
    >>> old, new = uniform_mesh(4), graded_mesh(6, 10.0, 1.0)
    >>> u = np.array([1.0, 2.0, 3.0, 2.0])
    >>> bool(abs((remap(u, old, new) * new.widths).sum() - (u * old.widths).sum()) < 1e-14)
    True
    """
    u = np.asarray(values, dtype=float)
    slope, curv = _quadratic(u, old, right_value)
    out = _integrate(u, slope, curv, old, new)
    if not np.all(out > 0.0) and np.all(u > 0.0):
        out = _integrate(u, _limited_slopes(u, old), np.zeros_like(u), old, new)
    return out


def _quadratic(u: NDArray[np.float64], mesh: Mesh, right_value: float | None
               ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Coefficients ``(s_i, k_i)`` of ``p_i(y) = u_i + s_i d + k_i (d^2 - h_i^2/12)``,
    ``d = y - c_i``, matching the averages of the neighbouring cells."""
    c, h = mesh.centers, mesh.widths
    # neighbours left (L) and right (R) of every cell: centres, widths, averages
    cL = np.concatenate(([-c[0]], c[:-1]))
    hL = np.concatenate(([h[0]], h[:-1]))
    uL = np.concatenate(([u[0]], u[:-1]))
    cR = np.concatenate((c[1:], [np.nan]))
    hR = np.concatenate((h[1:], [np.nan]))
    uR = np.concatenate((u[1:], [np.nan]))
    a1, b1, r1 = cL - c, (cL - c) ** 2 + (hL ** 2 - h ** 2) / 12.0, uL - u
    a2, b2, r2 = cR - c, (cR - c) ** 2 + (hR ** 2 - h ** 2) / 12.0, uR - u
    if right_value is not None:
        # last cell: the point value at y = 1 instead of a right neighbour
        d = 1.0 - c[-1]
        a2[-1], b2[-1], r2[-1] = d, d * d - h[-1] ** 2 / 12.0, right_value - u[-1]
    else:
        # last cell: the averages of the two cells to its left
        j = u.size - 3
        a2[-1] = c[j] - c[-1]
        b2[-1] = (c[j] - c[-1]) ** 2 + (h[j] ** 2 - h[-1] ** 2) / 12.0
        r2[-1] = u[j] - u[-1]
    det = a1 * b2 - a2 * b1
    return (r1 * b2 - r2 * b1) / det, (a1 * r2 - a2 * r1) / det


def _limited_slopes(u: NDArray[np.float64], mesh: Mesh) -> NDArray[np.float64]:
    """Monotonised-central slopes (zero at extrema and in the end cells)."""
    c = mesh.centers
    slope = np.zeros_like(u)
    dl = (u[1:-1] - u[:-2]) / (c[1:-1] - c[:-2])
    dr = (u[2:] - u[1:-1]) / (c[2:] - c[1:-1])
    mc = np.minimum(np.minimum(2.0 * np.abs(dl), 2.0 * np.abs(dr)), 0.5 * np.abs(dl + dr))
    slope[1:-1] = np.where(dl * dr > 0.0, np.sign(dl) * mc, 0.0)
    return slope


def _integrate(u: NDArray[np.float64], slope: NDArray[np.float64], curv: NDArray[np.float64],
               old: Mesh, new: Mesh) -> NDArray[np.float64]:
    """Averages over the cells of ``new`` of the piecewise reconstruction on ``old``."""
    c, h = old.centers, old.widths
    cum = np.concatenate(([0.0], np.cumsum(u * h)))
    y = new.faces
    k = np.clip(np.searchsorted(old.faces, y, side="right") - 1, 0, old.n - 1)
    left = old.faces[k]
    d1, d0 = y - c[k], left - c[k]
    total = (cum[k] + u[k] * (y - left) + 0.5 * slope[k] * (d1 ** 2 - d0 ** 2)
             + curv[k] * ((d1 * d1 * d1 - d0 * d0 * d0) / 3.0 - h[k] ** 2 / 12.0 * (y - left)))
    total[0], total[-1] = 0.0, cum[-1]
    return np.diff(total) / new.widths
