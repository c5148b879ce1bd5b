"""Travelling waves and the stalling threshold on the semi-infinite domain: limits, an
independent solver (scipy's solve_bvp), convergence, invariances."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_bvp

from conftest import FULL
from neurogel.analytic import large_eps, solid, static_eps0
from neurogel.axoplasm.collocation import far_field_decay_rate
from neurogel.axoplasm.static import branch_load
from neurogel.axoplasm.waves import solve_travelling_wave, stalling_threshold
from neurogel.parameters import Dimensionless

#: The parameters of the report: a = 0.1, w = 0.1, Qc = 0.3, Qmu = 0.
BASE = Dimensionless(w=0.1, a=0.1, Qc=0.3, Qmu=0.0)


def _bvp_far_field(p: Dimensionless, unknown: str) -> float:
    """``V`` (``unknown = "V"``) or ``Q_s`` (``"Q"``, with ``V = 0``) by scipy's solve_bvp.

    The tip-frame ODEs in ``u = log rho``, the flux ``J`` relative to the tip, ``v`` and
    ``v'`` on ``-L < xi < 0``, ``L`` = 30 decay lengths at ``V = 0.1``, on nodes spaced
    geometrically from the tip and started from an exponential layer with ``v = 0``.
    """
    w, a, eps = p.w, p.a, p.eps
    V0, Q0 = (0.1, p.Q) if unknown == "V" else (0.0, 0.05)
    k = far_field_decay_rate(p, V0)
    xi = -np.expm1(np.linspace(np.log1p(30.0 / k), 0.0, 400))
    xi[-1] = 0.0

    def scalars(q):
        return (q[0], p.Q) if unknown == "V" else (0.0, q[0])

    def rhs(_xi, Y, q):
        V, _ = scalars(q)
        u, J, v, s = Y
        Je = J * np.exp(-u)
        return np.vstack([(v - V - Je) / (1 - w), eps * (1 - np.exp(u)), s,
                          ((1 + a) * v - V - Je) / w])

    def bc(Ya, Yb, q):
        V, Q = scalars(q)
        return np.array([Ya[2], Ya[1] + V * np.exp(Ya[0]), Yb[0] - (p.Qmu - Q), Yb[1],
                         Yb[3] - (Q - p.Qc)])

    layer = np.exp(k * xi)
    Y0 = np.vstack([(p.Qmu - Q0) * layer, -V0 * (1 - layer), 0 * xi, 0 * xi])
    sol = solve_bvp(rhs, bc, xi, Y0, p=[V0 if unknown == "V" else Q0], tol=1e-9,
                    max_nodes=200000)
    assert sol.success, sol.message
    return float(sol.p[0])


@pytest.mark.parametrize("p", [Dimensionless(eps=1.0, Q=0.5), BASE.replace(eps=1.0, Q=0.06),
                               Dimensionless(eps=1e-3, Q=0.1), Dimensionless(eps=1.0, Q=0.04)])
def test_velocity_agrees_with_independent_bvp_solver(p):
    wave = solve_travelling_wave(p, tol=1e-8)
    assert wave.success
    assert wave.velocity == pytest.approx(_bvp_far_field(p, "V"), rel=1e-9)


@pytest.mark.parametrize("p", [Dimensionless(eps=1.0), BASE.replace(eps=1.0),
                               Dimensionless(eps=1e-3)])
def test_threshold_agrees_with_independent_bvp_solver(p):
    r = stalling_threshold(p, tol=1e-8)
    assert r.success
    assert r.Q_s == pytest.approx(_bvp_far_field(p, "Q"), rel=1e-9)


@pytest.mark.parametrize("Q", [-0.1, 0.1, 0.3])
def test_w_to_zero_recovers_the_solid_wave_with_order_one_in_w(Q):
    exact = solid.tip_velocity(0.1, 1e-2, Q, 0.0)
    err = [solve_travelling_wave(BASE.replace(w=w, eps=1e-2, Q=Q)).velocity / exact - 1
           for w in (1e-3, 1e-4)]
    assert abs(err[1]) < 5e-4
    assert err[0] / err[1] == pytest.approx(10.0, rel=0.05)


def test_threshold_lies_between_Qmu_and_Qs0_and_falls_with_eps():
    eps = [1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0]
    Q_s = [stalling_threshold(BASE.replace(eps=e)).Q_s for e in eps]
    assert all(BASE.Qmu < q < static_eps0.threshold(BASE) for q in Q_s)
    assert np.all(np.diff(Q_s) < 0)


def test_threshold_approaches_Qs0_like_sqrt_eps():
    gaps = [static_eps0.threshold(BASE) - stalling_threshold(BASE.replace(eps=e)).Q_s
            for e in (1e-6, 1e-7)]
    assert gaps[1] < 1e-6
    assert gaps[0] / gaps[1] == pytest.approx(10**0.5, rel=0.02)


@pytest.mark.parametrize("eps,rtol", [(1e3, 0.03), (1e4, 0.01), (1e5, 0.004)])
def test_large_eps_threshold_and_velocity_approach_the_asymptotic_law(eps, rtol):
    p = BASE.replace(eps=eps)
    assert stalling_threshold(p).Q_s == pytest.approx(large_eps.threshold(p), rel=rtol)
    q = p.replace(Q=0.5)
    assert solve_travelling_wave(q).velocity == pytest.approx(large_eps.velocity(q),
                                                              rel=rtol)


@pytest.mark.parametrize("eps", [1e-3, 1.0, 100.0])
def test_threshold_is_the_root_of_the_wave_velocity(eps):
    p = BASE.replace(eps=eps)
    Q_s = stalling_threshold(p).Q_s
    V = [solve_travelling_wave(p.replace(Q=Q_s + d)).velocity for d in (-1e-4, 0.0, 1e-4)]
    assert V[0] < 0 < V[2]
    assert abs(V[1]) < 1e-8 * abs(V[2])
    slope = (V[2] - V[0]) / 2e-4
    V_small = solve_travelling_wave(p.replace(Q=Q_s + 1e-6)).velocity
    assert V_small == pytest.approx(slope * 1e-6, rel=1e-3)  # V -> 0 linearly from above


def test_threshold_is_the_limit_of_long_static_states():
    p = BASE.replace(eps=1e-2)
    thr = stalling_threshold(p)
    Q_long, status, _ = branch_load(p, 0.5 * thr.domain_length)
    assert status.success and Q_long == pytest.approx(thr.Q_s, abs=1e-10)


@pytest.mark.parametrize("eps", [1e-3, 1.0, 1e4])
def test_threshold_and_velocity_do_not_depend_on_domain_or_mesh(eps):
    p = BASE.replace(eps=eps)
    a = stalling_threshold(p)
    b = stalling_threshold(p, n=96, n_widths=45)
    assert b.domain_length > 1.4 * a.domain_length
    assert a.Q_s == pytest.approx(b.Q_s, rel=1e-9)
    q = p.replace(Q=a.Q_s + 0.05)
    assert solve_travelling_wave(q).velocity == pytest.approx(
        solve_travelling_wave(q, n=96, n_widths=45).velocity, rel=1e-9)


def test_spectral_convergence_of_the_threshold():
    p = BASE.replace(eps=1e-3)
    ref = stalling_threshold(p, n=128).Q_s
    degrees = [16, 24, 32, 40]
    errs = np.array([abs(stalling_threshold(p, n=n).Q_s - ref) for n in degrees])
    assert np.all(np.diff(np.log(errs)) < 0)
    assert np.polyfit(degrees, np.log(errs), 1)[0] < -0.3
    assert errs[-1] < 1e-6 * ref


def test_wave_profiles_meet_tip_and_far_field_conditions():
    p = BASE.replace(eps=1e-2, Q=0.2)
    wave = solve_travelling_wave(p)
    assert wave.success and wave.velocity > 0
    assert wave.xi[-1] == 0.0 and wave.xi[0] == pytest.approx(-wave.domain_length)
    assert wave.rho[-1] == pytest.approx(p.tip_density, rel=1e-13)
    assert wave.v_mu[-1] == pytest.approx(wave.velocity, rel=1e-10)  # Stefan condition
    assert wave.sigma[-1] == pytest.approx(p.Q, abs=1e-12)
    assert abs(wave.rho[0] - 1) < 1e-10 and abs(wave.v[0]) < 1e-12
    ds = wave.to_xarray()
    assert ds.attrs["velocity"] == wave.velocity and "xi" in ds.coords


def test_motile_velocity_near_threshold_scales_like_sqrt_eps_at_small_eps():
    V = []
    for eps in (1e-4, 1e-3):
        p = BASE.replace(eps=eps)
        V.append(solve_travelling_wave(p.replace(Q=stalling_threshold(p).Q_s + 0.01)).velocity)
    assert V[0] > 0 and V[1] / V[0] == pytest.approx(10**0.5, rel=0.02)


@pytest.mark.slow
def test_velocity_force_curve_is_monotone_over_a_wide_range():
    loads = np.linspace(-0.3, 1.0, 27 if FULL else 9)
    V = [solve_travelling_wave(BASE.replace(eps=1e-2, Q=q)).velocity for q in loads]
    assert np.all(np.diff(V) > 0)


def test_hard_wave_is_reached_by_continuation_in_the_load():
    # a wide cortex and a load far above Qc: Newton fails from the layer iterate
    p = Dimensionless(eps=1e-3, w=0.9, a=0.05, Q=2.0)
    wave = solve_travelling_wave(p)
    assert wave.success and wave.velocity > 0 and wave.rho.min() < 0.5 * p.tip_density
    assert wave.velocity == pytest.approx(solve_travelling_wave(p, n=96).velocity, rel=1e-5)


def test_invalid_guesses_raise():
    with pytest.raises(ValueError, match="V_guess"):
        solve_travelling_wave(BASE, V_guess=float("nan"))
    with pytest.raises(ValueError, match="Q_guess"):
        stalling_threshold(BASE, Q_guess=float("inf"))
