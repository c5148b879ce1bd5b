"""LU factorisation of the bordered banded Newton matrix ``M - h d J`` (compiled, O(N)).

With the interleaved unknowns of a model on the engine (:mod:`neurogel.engine.protocol`) the
matrix is

    K = [[A, B],      A: m x m, banded with half-width kl (the cell unknowns)
         [C, D]]      B: m x k, C: k x m, D: k x k (the k border unknowns)

For the axoplasm (:mod:`neurogel.axoplasm.discretization`) ``m = 2N`` (``rho_hat_i, v_i``),
``kl = 2`` (pentadiagonal) and the border is ``l, V, S, Q`` (``k = 4``); the motor model
(:mod:`neurogel.motors.discretization`) has ``m = 3N``, ``kl = 3`` and ``k = 5``.  ``A`` is
factored by banded Gaussian elimination with partial pivoting (the upper bandwidth grows
from ``kl`` to ``2 kl`` by the row exchanges), then ``A^{-1} B`` and the ``k x k`` Schur
complement ``S = D - C A^{-1} B`` are formed.  The bandwidths are read from the shapes of
the factor arrays (``L`` is ``m x kl``, the row storage ``W`` is ``m x (3 kl + 1)``).  A
solve is one banded solve plus O(N) work: ``y = A^{-1} r_1``,
``x_2 = S^{-1} (r_2 - C y)``, ``x_1 = y - (A^{-1} B) x_2``.  Both run in numba; the general
sparse LU they replace costs several times more per step at N = 400.
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = ["BorderedLU", "BandLayout", "row_width"]

Array = NDArray[np.float64]
#: The axoplasm's band half-width, row-storage width and border size (the defaults).
KL = KU = 2
WIDTH = 2 * KL + KU + 1          # row storage: columns i - KL .. i + KL + KU
N_BORDER = 4


def row_width(kl: int) -> int:
    """Columns of the row storage of a band of half-width ``kl`` after pivoting."""
    return 3 * kl + 1


class BandLayout:
    """Where each stored entry of the CSC pattern goes in ``(A band, B, C, D)``.

    Parameters
    ----------
    indptr, indices : ndarray
        The CSC pattern of the Newton matrix (square, size ``m + n_border``).
    kl : int
        Half-width of the band of the leading block (2: pentadiagonal).
    n_border : int
        Number of border unknowns.
    """

    def __init__(self, indptr: NDArray[np.int64], indices: NDArray[np.int64], kl: int = KL,
                 n_border: int = N_BORDER) -> None:
        size = indptr.size - 1
        m = size - n_border
        self.m, self.kl, self.n_border = m, kl, n_border
        width = row_width(kl)
        cols = np.repeat(np.arange(size), np.diff(indptr))
        rows = np.asarray(indices)
        band = (rows < m) & (cols < m)
        if np.any(np.abs(rows[band] - cols[band]) > kl):
            raise ValueError(f"the leading block of the pattern is not banded with half-width "
                             f"{kl} ({'pentadiagonal' if kl == 2 else 'band'})")
        self.band_pos = np.nonzero(band)[0]
        self.band_flat = rows[band] * width + (cols[band] - rows[band] + kl)
        sel = (rows < m) & (cols >= m)
        self.b_pos, self.b_flat = np.nonzero(sel)[0], rows[sel] * n_border + (cols[sel] - m)
        sel = (rows >= m) & (cols < m)
        self.c_pos, self.c_flat = np.nonzero(sel)[0], (rows[sel] - m) * m + cols[sel]
        sel = (rows >= m) & (cols >= m)
        self.d_pos = np.nonzero(sel)[0]
        self.d_flat = (rows[sel] - m) * n_border + (cols[sel] - m)


@numba.njit(cache=True)
def _band_factor(W: Array, L: Array, piv: NDArray[np.int64]) -> int:
    """In-place banded LU with partial pivoting (``U`` in ``W`` with reciprocal pivots, the
    multipliers in ``L``); returns the first zero pivot + 1, or 0.  The half-width is
    ``kl = L.shape[1]``."""
    m = W.shape[0]
    kl = L.shape[1]
    for k in range(m):
        last = min(k + kl, m - 1)
        p, big = k, abs(W[k, kl])
        for r in range(k + 1, last + 1):
            val = abs(W[r, k - r + kl])
            if val > big:
                p, big = r, val
        piv[k] = p
        if big == 0.0:
            return k + 1
        top = min(k + 2 * kl, m - 1)
        if p != k:
            for c in range(k, top + 1):
                a, b = W[k, c - k + kl], W[p, c - p + kl]
                W[k, c - k + kl], W[p, c - p + kl] = b, a
        pivot = W[k, kl]
        for r in range(k + 1, last + 1):
            f = W[r, k - r + kl] / pivot
            L[k, r - k - 1] = f
            W[r, k - r + kl] = 0.0
            if f != 0.0:
                for c in range(k + 1, top + 1):
                    W[r, c - r + kl] -= f * W[k, c - k + kl]
        W[k, kl] = 1.0 / pivot
    return 0


@numba.njit(cache=True)
def _band_solve(W: Array, L: Array, piv: NDArray[np.int64], out: Array) -> None:
    """Overwrite ``out`` with ``A^{-1} out`` from the factors of :func:`_band_factor`:
    forward elimination with the row interchanges, then back substitution.

    Each row waits for the one solved just before it, so the time goes in that chain of
    dependent operations: for the half-widths of the engine's models (2 for the axoplasm,
    3 with the motor field) the rows away from the ends are written out, and the term of
    the row just solved is subtracted last (a third less time at ``N = 400`` than loops over
    the band, which remain for the last rows and for other half-widths)."""
    m = W.shape[0]
    kl = L.shape[1]
    top = m - 1 - kl if kl in (2, 3) else 0       # rows written out: r < top, i < m - 2 kl
    for r in range(top):
        pr = piv[r]
        b = out[pr]
        if pr != r:
            out[pr] = out[r]
            out[r] = b
        out[r + 1] -= L[r, 0] * b
        out[r + 2] -= L[r, 1] * b
        if kl == 3:
            out[r + 3] -= L[r, 2] * b
    for r in range(top, m):
        pr = piv[r]
        if pr != r:
            out[r], out[pr] = out[pr], out[r]
        b = out[r]
        for q in range(r + 1, min(r + kl, m - 1) + 1):
            out[q] -= L[r, q - r - 1] * b
    last = max(m - 2 * kl, 0) if kl in (2, 3) else 0
    for i in range(m - 1, last - 1, -1):
        acc = out[i]
        for c in range(i + 1, min(i + 2 * kl, m - 1) + 1):
            acc -= W[i, c - i + kl] * out[c]
        out[i] = acc * W[i, kl]
    if kl == 2:
        for i in range(last - 1, -1, -1):
            out[i] = ((((out[i] - W[i, 6] * out[i + 4]) - W[i, 5] * out[i + 3])
                       - W[i, 4] * out[i + 2]) - W[i, 3] * out[i + 1]) * W[i, 2]
    elif kl == 3:
        for i in range(last - 1, -1, -1):
            out[i] = ((((((out[i] - W[i, 9] * out[i + 6]) - W[i, 8] * out[i + 5])
                         - W[i, 7] * out[i + 4]) - W[i, 6] * out[i + 3])
                       - W[i, 5] * out[i + 2]) - W[i, 4] * out[i + 1]) * W[i, 3]


@numba.njit(cache=True)
def _bordered_solve(W: Array, L: Array, piv: NDArray[np.int64], C: Array, AinvB: Array,
                    Sinv: Array, rhs: Array) -> Array:
    m = W.shape[0]
    nb = Sinv.shape[0]
    out = np.empty(rhs.size)
    out[:m] = rhs[:m]
    _band_solve(W, L, piv, out[:m])
    r2 = np.empty(nb)
    for j in range(nb):
        s = rhs[m + j]
        for i in range(m):
            s -= C[j, i] * out[i]
        r2[j] = s
    for j in range(nb):
        s = 0.0
        for k in range(nb):
            s += Sinv[j, k] * r2[k]
        out[m + j] = s
    for i in range(m):
        s = out[i]
        for k in range(nb):
            s -= AinvB[i, k] * out[m + k]
        out[i] = s
    return out


class BorderedLU:
    """Factorisation of the matrix with stored entries ``data`` on ``layout``'s pattern.

    Raises
    ------
    numpy.linalg.LinAlgError
        When ``A`` or the Schur complement is singular or not finite.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> K = sp.random(14, 14, density=1.0, random_state=1).toarray() + 14 * np.eye(14)
    >>> K[:10, :10] = np.triu(np.tril(K[:10, :10], 2), -2)         # pentadiagonal block
    >>> Kc = sp.csc_matrix(K)
    >>> lu = BorderedLU(BandLayout(Kc.indptr, Kc.indices), Kc.data)
    >>> b = np.arange(14.0)
    >>> bool(np.allclose(K @ lu.solve(b), b))
    True
    """

    def __init__(self, layout: BandLayout, data: Array) -> None:
        m, kl, nb = layout.m, layout.kl, layout.n_border
        width = row_width(kl)
        W = np.zeros(m * width)
        W[layout.band_flat] = data[layout.band_pos]
        B = np.zeros(m * nb)
        B[layout.b_flat] = data[layout.b_pos]
        C = np.zeros(nb * m)
        C[layout.c_flat] = data[layout.c_pos]
        D = np.zeros(nb * nb)
        D[layout.d_flat] = data[layout.d_pos]
        self._W = W.reshape(m, width)
        self._L = np.zeros((m, kl))
        self._piv = np.zeros(m, dtype=np.int64)
        if not np.all(np.isfinite(data)):
            raise np.linalg.LinAlgError("non-finite matrix entries")
        info = _band_factor(self._W, self._L, self._piv)
        if info:
            raise np.linalg.LinAlgError(f"banded block singular at row {info - 1}")
        AinvB = B.reshape(m, nb).copy()
        for j in range(nb):
            col = np.ascontiguousarray(AinvB[:, j])
            _band_solve(self._W, self._L, self._piv, col)
            AinvB[:, j] = col
        self._C = C.reshape(nb, m)
        self._AinvB = AinvB
        schur = D.reshape(nb, nb) - self._C @ AinvB
        self._Sinv = np.linalg.inv(schur)
        if not np.all(np.isfinite(self._Sinv)):
            raise np.linalg.LinAlgError("singular Schur complement")

    def solve(self, rhs: Array) -> Array:
        """``K^{-1} rhs`` for one right-hand side (a new array)."""
        return _bordered_solve(self._W, self._L, self._piv, self._C, self._AinvB, self._Sinv,
                               np.ascontiguousarray(rhs, dtype=float))
