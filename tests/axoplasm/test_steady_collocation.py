"""The collocation machinery of the steady solvers: mesh, operators, Jacobian, options."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from neurogel.axoplasm.collocation import (
    Resolution,
    SteadySystem,
    Unknown,
    decay_rates,
    far_field_decay_rate,
    newton,
)
from neurogel.axoplasm.mesh import ChebyshevMesh, chebyshev_matrix
from neurogel.parameters import Dimensionless
from neurogel.results import Status


@pytest.mark.parametrize("beta", [0.0, 3.0, 9.0])
def test_graded_mesh_operators_are_spectrally_accurate(beta):
    m = ChebyshevMesh(48, beta)
    f = np.exp(-3.0 * (1.0 - m.y)) * np.cos(2.0 * m.y)
    fy = np.exp(-3.0 * (1.0 - m.y)) * (3.0 * np.cos(2.0 * m.y) - 2.0 * np.sin(2.0 * m.y))
    assert np.max(np.abs(m.Dy @ f - fy)) < 1e-8 * np.max(np.abs(fy))
    exact = (math.exp(0.0) * (3 * math.cos(2) + 2 * math.sin(2)) - 3 * math.exp(-3.0)) / 13
    assert m.integrate(f) == pytest.approx(exact, rel=1e-12)
    assert m.y[0] == 0.0 and m.y[-1] == 1.0 and np.all(np.diff(m.y) > 0)


def test_grading_clusters_points_at_the_tip():
    m = ChebyshevMesh.for_length(32, 3000.0, 0.3)
    gaps = np.diff(m.y) * 3000.0
    assert gaps[-1] < 0.3 and gaps.max() > 100.0
    back = m.interpolate(np.sin(m.y), np.array([0.2, 0.7, 0.999]))
    assert np.allclose(back, np.sin([0.2, 0.7, 0.999]), atol=1e-10)


def test_invalid_mesh_and_options_raise_with_names():
    with pytest.raises(ValueError, match="degree n"):
        ChebyshevMesh(2, 1.0)
    with pytest.raises(ValueError, match="beta"):
        ChebyshevMesh(16, -1.0)
    with pytest.raises(ValueError, match="chebyshev degree"):
        chebyshev_matrix(1)
    with pytest.raises(ValueError, match="'n_widths'"):
        Resolution(n_widths=1.0)
    with pytest.raises(ValueError, match="valid options"):
        Resolution.from_options(degree=3)


#: The scalar unknowns, and the velocity with a load that follows it (the growth cone's
#: ``Q = Q_gc - C V``, slope -C).
SYSTEMS = [(u, 0.0) for u in Unknown] + [(Unknown.VELOCITY, -0.7)]


@pytest.mark.parametrize(("unknown", "slope"), SYSTEMS)
def test_analytic_jacobian_matches_finite_differences(unknown, slope, rng):
    p = Dimensionless(eps=0.05, Q=0.04)
    system = SteadySystem(p, ChebyshevMesh(12, 2.0), unknown, length=3.0, velocity=0.02,
                          load_slope=slope)
    z = 0.1 * rng.normal(size=system.size)
    z[-1] = 0.3
    J = system.jacobian(z)
    h = 1e-6
    fd = np.column_stack([(system.residual(z + h * e) - system.residual(z - h * e)) / (2 * h)
                          for e in np.eye(system.size)])
    assert np.max(np.abs(J - fd)) < 1e-7 * np.max(np.abs(J))


def test_a_load_following_the_velocity_is_read_from_the_velocity():
    p = Dimensionless(eps=0.05, Q=0.04, Qmu=0.01)
    system = SteadySystem(p, ChebyshevMesh(12, 2.0), Unknown.VELOCITY, length=3.0,
                          load_slope=-0.7)
    z = np.zeros(system.size)
    z[-1] = 0.02
    assert system.split(z).dQ == pytest.approx(0.04 - 0.01 - 0.7 * 0.02, rel=1e-15)
    with pytest.raises(ValueError, match="velocity unknown"):
        SteadySystem(p, ChebyshevMesh(12, 2.0), Unknown.LENGTH, load_slope=-0.7)


def test_far_field_rates_solve_the_dispersion_relation():
    p = Dimensionless(w=0.2, a=0.5, eps=0.3)
    for V in (-0.5, 0.0, 0.7):
        for k in decay_rates(p, V):
            lhs = (p.eps - V * k - (1 - p.w) * k**2) * (p.w * k**2 - p.a) + (1 - p.w) * k**2
            assert abs(lhs) < 1e-12
    small = Dimensionless(eps=1e-4)
    assert 1.0 / far_field_decay_rate(small, 0.0) == pytest.approx(
        small.density_layer_width, rel=1e-4)


def test_overflowing_iterate_gives_a_non_finite_residual_not_an_exception():
    p = Dimensionless(eps=0.05, Q=0.04)
    system = SteadySystem(p, ChebyshevMesh(12, 1.0), Unknown.VELOCITY, length=5.0)
    z = np.zeros(system.size)
    z[0], z[-1] = 1000.0, 0.5  # rho(0) = e^1000 at V = 0.5
    with np.errstate(all="ignore"):
        F = system.residual(z)
    assert not np.all(np.isfinite(F))


def test_newton_from_an_iterate_whose_residual_norm_overflows_warns_of_nothing():
    """Finite residual entries near 1e173 square to infinity: a status, not a numpy warning."""
    p = Dimensionless(eps=0.05, Q=0.04)
    system = SteadySystem(p, ChebyshevMesh(12, 1.0), Unknown.VELOCITY, length=5.0)
    z = np.zeros(system.size)
    z[0], z[-1] = 400.0, 0.5
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r = newton(system, z, max_iter=3)
    assert r.status is Status.NON_FINITE and "initial iterate" in r.message


def test_newton_reports_failure_as_a_status():
    p = Dimensionless(eps=0.05, Q=0.04)
    system = SteadySystem(p, ChebyshevMesh(12, 1.0), Unknown.VELOCITY, length=5.0)
    z0 = np.full(system.size, np.nan)
    r = newton(system, z0, max_iter=3)
    assert not r.status.success and r.message


@pytest.mark.parametrize(("unknown", "slope"), SYSTEMS)
def test_reduced_solve_matches_the_dense_solve(unknown, slope):
    """The factorisation with J and v eliminated solves the full Jacobian's system."""
    p = Dimensionless(eps=0.3, Q=0.04)
    system = SteadySystem(p, ChebyshevMesh(24, 2.0), unknown, length=3.0, velocity=0.2,
                          load_slope=slope)
    rng = np.random.default_rng(7)
    z = 0.3 * rng.random(system.size)
    r = rng.random(system.size)
    dense = np.linalg.solve(system.jacobian(z), r)
    assert np.max(np.abs(system.factorise(z).solve(r) - dense)) < 1e-11 * np.max(np.abs(dense))


def test_single_threaded_blas_restores_the_thread_counts():
    from threadpoolctl import threadpool_info, threadpool_limits

    from neurogel.axoplasm.collocation import single_threaded

    def counts():
        return [lib["num_threads"] for lib in threadpool_info() if lib["user_api"] == "blas"]

    with threadpool_limits(limits=2, user_api="blas"):
        before = counts()
        assert before and set(before) == {2}
        with single_threaded():
            assert set(counts()) == {1}
        assert counts() == before


def _full_newton(system, z, tol=1e-14, max_iter=40):
    """Plain Newton, a dense solve of the analytic Jacobian at every step (reference)."""
    for _ in range(max_iter):
        dz = np.linalg.solve(system.jacobian(z), -system.residual(z))
        z = z + dz
        if np.max(np.abs(dz)) < tol * (1.0 + np.max(np.abs(z))):
            break
    return z


@pytest.mark.parametrize("unknown,length,velocity,Q", [
    (Unknown.LENGTH, 0.7, 0.0, 0.045), (Unknown.VELOCITY, 60.0, 1.4, 0.5),
    (Unknown.LOAD, 60.0, 0.0, 0.05)])
def test_simplified_newton_reaches_the_full_newton_solution(unknown, length, velocity, Q):
    from neurogel.axoplasm.collocation import layer_guess, tip_scale

    p = Dimensionless(eps=1.0 if unknown is not Unknown.LENGTH else 0.1, Q=Q)
    mesh = ChebyshevMesh.for_length(64, length, tip_scale(p, velocity))
    system = SteadySystem(p, mesh, unknown, length=length, velocity=velocity)
    z0 = layer_guess(system, length, velocity, p.dQ)
    reference = _full_newton(system, z0)
    r = newton(system, z0)
    assert r.status.success
    assert r.z[-1] == pytest.approx(reference[-1], rel=1e-11, abs=1e-13)
    assert np.max(np.abs(r.z - reference)) < 1e-9 * (1.0 + np.max(np.abs(reference)))


@pytest.mark.parametrize("unknown,length,velocity,Q", [
    (Unknown.LENGTH, 0.7, 0.0, 0.045), (Unknown.VELOCITY, 60.0, 1.4, 0.5)])
def test_newton_without_the_final_residual_takes_the_same_steps(unknown, length, velocity, Q):
    """``final_residual=False`` only skips the norm reported at the solution: the same
    iterate, steps, status and last factorisation, from a fresh start and from a given
    factorisation; the norms of the residual are those numpy computes."""
    from neurogel.axoplasm.collocation import layer_guess, tip_scale

    p = Dimensionless(eps=1.0 if unknown is not Unknown.LENGTH else 0.1, Q=Q)
    mesh = ChebyshevMesh.for_length(64, length, tip_scale(p, velocity))
    system = SteadySystem(p, mesh, unknown, length=length, velocity=velocity)
    z0 = layer_guess(system, length, velocity, p.dQ)
    full = newton(system, z0)
    assert full.residual == float(np.linalg.norm(system.residual(full.z)))
    near = system.p.replace(Q=Q * (1 + 1e-4))
    nearby = SteadySystem(near, mesh, unknown, length=length, velocity=velocity)
    for start, factors in ((z0, None), (full.z, full.factors)):
        a = newton(nearby, start, factors=factors)
        b = newton(nearby, start, factors=factors, final_residual=False)
        assert a.status.success and b.status == a.status
        assert np.array_equal(a.z, b.z) and (a.iterations, a.step) == (b.iterations, b.step)
        assert math.isnan(b.residual) and a.residual == pytest.approx(0.0, abs=1e-6)


def test_meshes_for_a_length_are_shared_and_read_only():
    """for_length keeps its meshes: an equal grading gives the same object, with the arrays
    of a mesh built afresh, which nobody may change in place."""
    from neurogel.axoplasm.mesh import grading_for

    mesh = ChebyshevMesh.for_length(32, 250.0, 0.7)
    assert ChebyshevMesh.for_length(32, 250.0, 0.7) is mesh
    fresh = ChebyshevMesh(32, grading_for(250.0, 0.7))
    for name in ("y", "Dy", "Dyy", "weights"):
        assert np.array_equal(getattr(mesh, name), getattr(fresh, name)), name
        with pytest.raises(ValueError, match="read-only"):
            getattr(mesh, name)[0] = 1.0
    assert ChebyshevMesh.for_length(32, 260.0, 0.7) is not mesh


def test_newtons_norms_are_numpys():
    """The norms of the Newton loop give numpy's values bit for bit, overflow and NaN too."""
    from neurogel.axoplasm.collocation import _largest, _norm

    rng = np.random.default_rng(3)
    cases = [rng.normal(size=196), 1e-300 * rng.normal(size=65), np.array([1e200, -3.0]),
             np.array([np.inf, 1.0]), np.array([np.nan, 2.0]), np.zeros(4)]
    with np.errstate(all="ignore"):
        for x in cases:
            for ours, theirs in ((_norm(x), float(np.linalg.norm(x))),
                                 (_largest(x), float(np.max(np.abs(x))))):
                assert ours == theirs or (math.isnan(ours) and math.isnan(theirs))
