"""Semi-discretisation of the axoplasm problem: kernel vs reference, Jacobian, invariants."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.axoplasm.discretization import Discretization, bernoulli
from neurogel.axoplasm.grid import graded_mesh, remap, uniform_mesh
from neurogel.parameters import Dimensionless


def _state(disc: Discretization, rng: np.random.Generator, length: float = 20.0) -> np.ndarray:
    n = disc.N
    r = length * (1.0 + 0.2 * rng.random(n))
    v = 0.05 * rng.standard_normal(n)
    return disc.pack(r, v, length, 0.01, 0.3, disc.p.Q)


@pytest.fixture
def disc() -> Discretization:
    return Discretization(Dimensionless(Q=0.05), graded_mesh(40, 20.0, 1.0))


def test_kernel_matches_numpy_reference(disc, rng):
    z = _state(disc, rng)
    np.testing.assert_allclose(disc.rhs(z), disc.rhs_reference(z), rtol=1e-12, atol=1e-14)


def test_coloured_jacobian_matches_central_differences(disc, rng):
    z = _state(disc, rng)
    jac = disc.jacobian(z).toarray()
    ref = np.empty_like(jac)
    for j in range(disc.size):
        dz = 1e-6 * max(abs(z[j]), 0.1)
        e = np.zeros(disc.size)
        e[j] = dz
        ref[:, j] = (disc.rhs(z + e) - disc.rhs(z - e)) / (2 * dz)
    scale = np.abs(ref).max(axis=1, keepdims=True) + 1e-12
    assert np.max(np.abs(jac - ref) / scale) < 1e-4
    # the pattern holds every non-zero entry
    assert not np.any((jac == 0.0) & (np.abs(ref) > 1e-9 * scale))


def test_discrete_mass_balance_is_an_identity(disc, rng):
    """sum h_i d(rho_hat_i)/dt equals the source row: the tip flux vanishes exactly."""
    z = _state(disc, rng)
    f = disc.rhs(z)
    assert abs(np.dot(disc.h, f[0:2 * disc.N:2]) - f[disc.iS]) < 1e-13 * np.abs(f).max()


def test_constant_density_is_stationary_without_flow():
    """rho = exp(Qmu - Q) = 1 with Q = Qc = Qmu: no stress, no flow, no source."""
    p = Dimensionless(Q=0.03, Qc=0.03, Qmu=0.03)
    disc = Discretization(p, graded_mesh(16, 5.0, 1.0))
    z = disc.pack(5.0 * np.ones(16), np.zeros(16), 5.0, 0.0, 0.0, p.Q)
    assert np.max(np.abs(disc.rhs(z))) < 1e-13


def test_bernoulli_limits():
    z = np.array([-1e3, -1.0, -1e-7, 0.0, 1e-7, 1.0, 1e3])
    b = bernoulli(z)
    np.testing.assert_allclose(b[1], 1.0 / (1.0 - np.exp(-1.0)), rtol=1e-14)
    np.testing.assert_allclose(b[5], 1.0 / (np.e - 1.0), rtol=1e-14)
    assert b[0] == 1e3 and b[-1] < 1e-200 and abs(b[3] - 1.0) == 0.0
    np.testing.assert_allclose(b - bernoulli(-z), -z, rtol=1e-13, atol=1e-15)


def test_remap_conserves_and_keeps_positivity(rng):
    old, new = graded_mesh(30, 50.0, 1.0), graded_mesh(30, 70.0, 1.0)
    u = 1.0 + rng.random(30)
    out = remap(u, old, new)
    assert abs(np.dot(out, new.widths) - np.dot(u, old.widths)) < 1e-14
    assert np.all(out > 0)
    lin = 2.0 + uniform_mesh(10).centers
    np.testing.assert_allclose(remap(lin, uniform_mesh(10), uniform_mesh(10)), lin, rtol=1e-14)


def test_graded_mesh_resolves_the_tip():
    m = graded_mesh(100, 1000.0, 1.0)
    assert m.widths[-1] * 1000.0 < 0.2 and np.all(np.diff(m.widths) < 0)
    with pytest.raises(ValueError, match="'n'"):
        graded_mesh(1, 1.0, 1.0)


def _averages(mesh, f, F):
    """Exact cell averages of ``f`` with primitive ``F``."""
    return np.diff(F(mesh.faces)) / mesh.widths


def test_remap_is_third_order_with_the_tip_value():
    def f(y):
        return 1.0 + np.exp(3.0 * (y - 1.0))

    def F(y):
        return y + np.exp(3.0 * (y - 1.0)) / 3.0

    errors = []
    for n in (20, 40, 80):
        old, new = graded_mesh(n, 50.0, 5.0), graded_mesh(n, 55.0, 5.0)
        out = remap(_averages(old, f, F), old, new, right_value=float(f(1.0)))
        errors.append(np.max(np.abs(out - _averages(new, f, F))))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders > 2.5), orders


def test_remap_falls_back_to_positive_linear_reconstruction():
    old, new = uniform_mesh(8), graded_mesh(9, 20.0, 1.0)
    u = np.array([1.0, 1.0, 1.0, 1e-9, 1.0, 1e-9, 1.0, 1.0])
    out = remap(u, old, new, right_value=1.0)
    assert np.all(out > 0.0)
    assert abs(np.dot(out, new.widths) - np.dot(u, old.widths)) < 1e-14
