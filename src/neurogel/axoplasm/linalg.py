"""LU factorisation of the bordered banded Newton matrix ``M - h d J`` (compiled, O(N)).

With the interleaved unknowns of :mod:`neurogel.axoplasm.discretization` the matrix is

    K = [[A, B],      A: m x m (m = 2N), pentadiagonal (rho_hat_i, v_i rows and columns)
         [C, D]]      B: m x 4, C: 4 x m, D: 4 x 4 (l, V, S, Q)

``A`` is factored by banded Gaussian elimination with partial pivoting (the upper bandwidth
grows from 2 to 4 by the row exchanges), then ``A^{-1} B`` and the 4 x 4 Schur complement
``S = D - C A^{-1} B`` are formed.  A solve is one banded solve plus O(N) work:
``y = A^{-1} r_1``, ``x_2 = S^{-1} (r_2 - C y)``, ``x_1 = y - (A^{-1} B) x_2``.  Both run in
numba; the general sparse LU they replace costs several times more per step at N = 400.
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = ["BorderedLU", "BandLayout"]

Array = NDArray[np.float64]
KL = KU = 2
WIDTH = 2 * KL + KU + 1          # row storage: columns i - KL .. i + KL + KU
N_BORDER = 4


class BandLayout:
    """Where each stored entry of the CSC pattern goes in ``(A band, B, C, D)``.

    Parameters
    ----------
    indptr, indices : ndarray
        The CSC pattern of the Newton matrix (square, size ``m + 4``).
    """

    def __init__(self, indptr: NDArray[np.int64], indices: NDArray[np.int64]) -> None:
        size = indptr.size - 1
        m = size - N_BORDER
        self.m = m
        cols = np.repeat(np.arange(size), np.diff(indptr))
        rows = np.asarray(indices)
        band = (rows < m) & (cols < m)
        if np.any(np.abs(rows[band] - cols[band]) > KL):
            raise ValueError("the leading block of the pattern is not pentadiagonal")
        self.band_pos = np.nonzero(band)[0]
        self.band_flat = rows[band] * WIDTH + (cols[band] - rows[band] + KL)
        sel = (rows < m) & (cols >= m)
        self.b_pos, self.b_flat = np.nonzero(sel)[0], rows[sel] * N_BORDER + (cols[sel] - m)
        sel = (rows >= m) & (cols < m)
        self.c_pos, self.c_flat = np.nonzero(sel)[0], (rows[sel] - m) * m + cols[sel]
        sel = (rows >= m) & (cols >= m)
        self.d_pos = np.nonzero(sel)[0]
        self.d_flat = (rows[sel] - m) * N_BORDER + (cols[sel] - m)


@numba.njit(cache=True)
def _band_factor(W: Array, L: Array, piv: NDArray[np.int64]) -> int:
    """In-place banded LU with partial pivoting (``U`` in ``W`` with reciprocal pivots, the
    multipliers in ``L``); returns the first zero pivot + 1, or 0."""
    m = W.shape[0]
    for k in range(m):
        last = min(k + KL, m - 1)
        p, big = k, abs(W[k, KL])
        for r in range(k + 1, last + 1):
            val = abs(W[r, k - r + KL])
            if val > big:
                p, big = r, val
        piv[k] = p
        if big == 0.0:
            return k + 1
        top = min(k + KL + KU, m - 1)
        if p != k:
            for c in range(k, top + 1):
                a, b = W[k, c - k + KL], W[p, c - p + KL]
                W[k, c - k + KL], W[p, c - p + KL] = b, a
        pivot = W[k, KL]
        for r in range(k + 1, last + 1):
            f = W[r, k - r + KL] / pivot
            L[k, r - k - 1] = f
            W[r, k - r + KL] = 0.0
            if f != 0.0:
                for c in range(k + 1, top + 1):
                    W[r, c - r + KL] -= f * W[k, c - k + KL]
        W[k, KL] = 1.0 / pivot
    return 0


@numba.njit(cache=True)
def _band_solve(W: Array, L: Array, piv: NDArray[np.int64], b: Array) -> None:
    """Overwrite ``b`` with ``A^{-1} b`` from the factors of :func:`_band_factor`."""
    m = W.shape[0]
    for k in range(m):
        p = piv[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
        bk = b[k]
        for r in range(k + 1, min(k + KL, m - 1) + 1):
            b[r] -= L[k, r - k - 1] * bk
    for i in range(m - 1, -1, -1):
        s = b[i]
        for c in range(i + 1, min(i + KL + KU, m - 1) + 1):
            s -= W[i, c - i + KL] * b[c]
        b[i] = s * W[i, KL]                  # the factor stores reciprocal pivots


@numba.njit(cache=True)
def _bordered_solve(W: Array, L: Array, piv: NDArray[np.int64], C: Array, AinvB: Array,
                    Sinv: Array, rhs: Array) -> Array:
    m = W.shape[0]
    out = np.empty(rhs.size)
    out[:m] = rhs[:m]
    _band_solve(W, L, piv, out[:m])
    r2 = np.empty(N_BORDER)
    for j in range(N_BORDER):
        s = rhs[m + j]
        for i in range(m):
            s -= C[j, i] * out[i]
        r2[j] = s
    for j in range(N_BORDER):
        s = 0.0
        for k in range(N_BORDER):
            s += Sinv[j, k] * r2[k]
        out[m + j] = s
    for i in range(m):
        s = out[i]
        for k in range(N_BORDER):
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
        m = layout.m
        W = np.zeros(m * WIDTH)
        W[layout.band_flat] = data[layout.band_pos]
        B = np.zeros(m * N_BORDER)
        B[layout.b_flat] = data[layout.b_pos]
        C = np.zeros(N_BORDER * m)
        C[layout.c_flat] = data[layout.c_pos]
        D = np.zeros(N_BORDER * N_BORDER)
        D[layout.d_flat] = data[layout.d_pos]
        self._W = W.reshape(m, WIDTH)
        self._L = np.zeros((m, KL))
        self._piv = np.zeros(m, dtype=np.int64)
        if not np.all(np.isfinite(data)):
            raise np.linalg.LinAlgError("non-finite matrix entries")
        info = _band_factor(self._W, self._L, self._piv)
        if info:
            raise np.linalg.LinAlgError(f"banded block singular at row {info - 1}")
        AinvB = B.reshape(m, N_BORDER).copy()
        for j in range(N_BORDER):
            col = np.ascontiguousarray(AinvB[:, j])
            _band_solve(self._W, self._L, self._piv, col)
            AinvB[:, j] = col
        self._C = C.reshape(N_BORDER, m)
        self._AinvB = AinvB
        schur = D.reshape(N_BORDER, N_BORDER) - self._C @ AinvB
        self._Sinv = np.linalg.inv(schur)
        if not np.all(np.isfinite(self._Sinv)):
            raise np.linalg.LinAlgError("singular Schur complement")

    def solve(self, rhs: Array) -> Array:
        """``K^{-1} rhs`` for one right-hand side (a new array)."""
        return _bordered_solve(self._W, self._L, self._piv, self._C, self._AinvB, self._Sinv,
                               np.ascontiguousarray(rhs, dtype=float))
