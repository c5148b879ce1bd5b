"""Bordered banded LU of the Newton matrix (neurogel.engine.linalg) against dense solves."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import sparse

from neurogel.axoplasm.discretization import Discretization
from neurogel.axoplasm.grid import graded_mesh
from neurogel.engine.linalg import (
    BandLayout,
    BorderedLU,
    _band_factor,
    _band_solve,
    row_width,
)
from neurogel.parameters import Dimensionless


def _bordered(rng, m: int, zero_diagonal: bool) -> np.ndarray:
    K = np.zeros((m + 4, m + 4))
    for off in range(-2, 3):
        K += np.diag(rng.standard_normal(m + 4 - abs(off)), off)
    K[:m, m:] = rng.standard_normal((m, 4))
    K[m:, :] = rng.standard_normal((4, m + 4))
    K[:m, :m] = np.triu(np.tril(K[:m, :m], 2), -2)
    if zero_diagonal:
        K[np.arange(0, m, 2), np.arange(0, m, 2)] = 0.0       # only pivoting can factor it
    return K


@pytest.mark.parametrize("zero_diagonal", [False, True])
def test_solves_random_bordered_pentadiagonal_systems(rng, zero_diagonal):
    m = 60
    K = _bordered(rng, m, zero_diagonal)
    Kc = sparse.csc_matrix(K)
    lu = BorderedLU(BandLayout(Kc.indptr, Kc.indices), Kc.data)
    b = rng.standard_normal(m + 4)
    x = lu.solve(b)
    np.testing.assert_allclose(x, np.linalg.solve(K, b), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("kl", [2, 3, 4])
@pytest.mark.parametrize("m", [4, 5, 6, 7, 8, 61])
@pytest.mark.parametrize("zero_diagonal", [False, True])
def test_band_substitution_solves_banded_systems(rng, kl, m, zero_diagonal):
    """The forward and back substitution of the engine's band solves (rows written out for the
    half-widths 2 and 3, loops at the ends of the band and for other half-widths) on the
    factors of random banded matrices, with row interchanges where the diagonal is zero."""
    A = sum(np.diag(rng.standard_normal(m - abs(off)), off) for off in range(-kl, kl + 1))
    if zero_diagonal:
        A[np.arange(0, m, 2), np.arange(0, m, 2)] = 0.0
    W = np.zeros((m, row_width(kl)))
    for r in range(m):
        for c in range(max(0, r - kl), min(m, r + kl + 1)):
            W[r, c - r + kl] = A[r, c]
    L, piv = np.zeros((m, kl)), np.zeros(m, dtype=np.int64)
    assert _band_factor(W, L, piv) == 0
    b = rng.standard_normal(m)
    x = b.copy()
    _band_solve(W, L, piv, x)
    np.testing.assert_allclose(A @ x, b, rtol=1e-10, atol=1e-10)


def test_newton_matrix_of_the_discretisation():
    p = Dimensionless(eps=0.01, Q=0.1)
    n = 50
    disc = Discretization(p, graded_mesh(n, 30.0, 1.0))
    rho = 1.0 + 0.3 * np.exp((disc.c - 1.0) * 10.0)
    z = disc.pack(30.0 * rho, 0.01 * disc.y[1:], 30.0, 0.01, 0.0, p.Q)
    jac = disc.jacobian(z)
    for hd in (1e-3, 10.0, 1e4):
        K = disc.newton_matrix(jac, hd).toarray()
        b = np.sin(np.arange(disc.size))
        x = disc.newton_factor(jac, hd).solve(b)
        assert np.max(np.abs(K @ x - b)) < 1e-9 * np.max(np.abs(K)) * np.max(np.abs(x))


def test_singular_matrix_is_reported():
    K = np.eye(14)
    K[3, 3] = 0.0                   # a zero column of the banded block
    Kc = sparse.csc_matrix(K)
    with pytest.raises(np.linalg.LinAlgError):
        BorderedLU(BandLayout(Kc.indptr, Kc.indices), Kc.data)


def test_pattern_must_be_pentadiagonal():
    K = sparse.csc_matrix(np.eye(14) + np.eye(14, k=3))
    with pytest.raises(ValueError, match="pentadiagonal"):
        BandLayout(K.indptr, K.indices)
