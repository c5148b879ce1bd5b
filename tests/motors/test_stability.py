"""Linear stability of the homogeneous cortex, against the time-dependent solver."""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import FULL
from neurogel.motors import MotorParameters, MotorProblem, simulate
from neurogel.motors.stability import (
    dispersion,
    fastest_mode,
    growth_matrix,
    growth_rate,
    threshold,
    unstable,
)
from neurogel.parameters import Dimensionless

M = MotorParameters(D=0.1, tau_c=1.0)


def test_closed_form_eigenvalues_match_the_matrix():
    p = Dimensionless(w=0.6, Qc=2.0)
    k = np.linspace(0.05, 6.0, 40)
    ev = np.linalg.eigvals(growth_matrix(k, p, M))
    np.testing.assert_allclose(np.sort_complex(dispersion(k, p, M)), np.sort_complex(ev),
                               atol=1e-12)


@pytest.mark.parametrize("w, tau", [(0.1, 1.0), (0.5, 1.0), (0.9, 1.0), (0.5, 0.01)])
def test_threshold_is_marginal(w, tau):
    p, m = Dimensionless(w=w, eps=1e-3), M.replace(tau_c=tau)
    th = threshold(p, m)
    at = p.replace(Qc=th.Qc)
    k_grid = np.logspace(-3, 3, 4001)
    assert np.max(growth_rate(k_grid, at, m)) < 1e-7 * th.Qc
    assert growth_rate(th.k, at, m) == pytest.approx(0.0, abs=1e-8 * th.Qc)
    assert growth_rate(th.k, p.replace(Qc=1.01 * th.Qc), m) > 0.0
    assert not unstable(at.replace(Qc=0.99 * th.Qc), m) and unstable(at.replace(
        Qc=1.01 * th.Qc), m)
    if th.kind == "oscillatory":
        s = dispersion(th.k, at, m)
        assert abs(s[0].imag) == pytest.approx(th.frequency, rel=1e-6)


def test_oscillatory_onset_exists_for_a_wide_cortex():
    assert threshold(Dimensionless(w=0.9), M).kind == "oscillatory"
    assert threshold(Dimensionless(w=0.1), M).kind == "stationary"


def test_cortex_only_limit_is_the_classical_active_gel_threshold():
    """w -> 1: onset when Qc G = 1/tau_c + D k^2, G = k^2/(a + k^2), i.e. at
    k^4 = a / (D tau_c) with Qc* = (sqrt(a D) + sqrt(1/tau_c))^2."""
    p = Dimensionless(w=1 - 1e-9, a=0.1, eps=1e-3)
    th = threshold(p, M)
    assert th.Qc == pytest.approx((math.sqrt(p.a * M.D) + math.sqrt(1 / M.tau_c)) ** 2,
                                  rel=1e-5)
    assert th.k == pytest.approx((p.a / (M.D * M.tau_c)) ** 0.25, rel=1e-3)


def test_homogeneous_motors_are_stable():
    hom = MotorParameters(D=math.inf)
    assert threshold(Dimensionless(), hom).Qc == math.inf
    assert np.all(growth_rate(np.linspace(0.01, 10, 50), Dimensionless(Qc=100.0), hom) < 0)
    with pytest.raises(ValueError, match="homogeneous"):
        growth_matrix(1.0, Dimensionless(), hom)


def _neutral(qc: float) -> Dimensionless:
    """A tip that keeps rho = c = 1, v = 0 exact (Q = Qmu = Qc): the bulk alone evolves."""
    return Dimensionless(eps=1.0, Qc=qc, Qmu=qc, Q=qc)


@pytest.mark.slow
def test_growth_rate_of_a_small_mode_in_the_time_dependent_solver():
    p = _neutral(5.0)
    k, s = fastest_mode(p, M)
    ev, vec = np.linalg.eig(growth_matrix(k, p, M))
    v = vec[:, np.argmax(ev.real)].real
    v = v / v[1]
    length, n, d = (20.0, 200, 1e-5) if FULL else (10.0, 100, 1e-5)
    times = np.linspace(0.0, 4.0, 9)
    r = simulate(MotorProblem(p, M, l0=length, t_end=4.0, n_cells=n, t_eval=tuple(times),
                              fixed_step=0.02, rho0=lambda x: 1 + d * v[0] * np.cos(k * x),
                              c0=lambda x: 1 + d * np.cos(k * x)))
    span = 2 * math.pi / k * math.floor(length / 2 / (2 * math.pi / k))
    xs = np.linspace(0.0, span, 2001)
    amp = [2 / span * np.trapezoid((np.interp(xs, r.x(j), r.c[j]) - 1) * np.cos(k * xs), xs)
           for j in range(times.size)]
    measured = np.polyfit(times[2:], np.log(np.abs(amp[2:])), 1)[0]
    assert measured == pytest.approx(s, rel=2e-3)


@pytest.mark.slow
def test_pattern_wavelength_past_the_threshold():
    """From noise, the fastest mode of the dispersion relation emerges in the bulk."""
    m = M
    qc = 1.3 * threshold(_neutral(1.0), m).Qc
    p = _neutral(qc)
    k, _ = fastest_mode(p, m)
    length, n = (30.0, 300) if FULL else (16.0, 160)
    rng = np.random.default_rng(3)
    xc = (np.arange(n) + 0.5) / n * length
    noise = 1e-3 * rng.standard_normal(n)
    r = simulate(MotorProblem(p, m, l0=length, t_end=12.0, n_cells=n, t_eval=(0.0, 12.0),
                              fixed_step=0.05, c0=lambda x: 1 + np.interp(x, xc, noise)))
    assert r.success
    xs = np.linspace(0.0, 0.75 * length, 3001)
    dc = np.interp(xs, r.x(-1), r.c[-1])
    dc = (dc - dc.mean()) * np.hanning(xs.size)
    ks = np.linspace(0.5, 8.0, 3000)
    power = np.abs(dc @ np.exp(-1j * np.outer(xs, ks)))
    assert ks[np.argmax(power)] == pytest.approx(k, rel=0.1)


@pytest.mark.slow
def test_the_pattern_saturates():
    """Past the threshold the motor peaks stop growing: a bounded stationary pattern."""
    p = _neutral(1.3 * threshold(_neutral(1.0), M).Qc)
    n, length = 80, 8.0
    rng = np.random.default_rng(3)
    xc = (np.arange(n) + 0.5) / n * length
    noise = 1e-3 * rng.standard_normal(n)
    r = simulate(MotorProblem(p, M, l0=length, t_end=24.0, n_cells=n, rtol=1e-5, atol=1e-8,
                              t_eval=(0.0, 8.0, 20.0, 24.0),
                              c0=lambda x: 1 + np.interp(x, xc, noise)))
    assert r.success
    peaks = r.c.max(axis=1)
    assert peaks[2] > 3.0
    assert abs(peaks[3] - peaks[2]) < 0.1 * peaks[2]  # bounded: no finite-time collapse
    assert r.mt_balance_error < 1e-12 and r.motor_balance_error < 1e-11


@pytest.mark.slow
@pytest.mark.parametrize("eps, kind", [(1.0, "stationary"), (1e-3, "oscillatory")])
def test_both_fields_follow_the_linear_system_past_onset(eps, kind):
    """A cos(kx) motor perturbation at 1.1 Qc*: the projected (rho, c) amplitudes follow
    exp(M(k) t), including the growing oscillation of a Hopf onset (w = 0.9)."""
    from scipy.linalg import expm

    def neutral(qc: float) -> Dimensionless:
        return Dimensionless(w=0.9, eps=eps, Qc=qc, Qmu=qc, Q=qc)

    th = threshold(neutral(1.0), M)
    assert th.kind == kind
    p, k = neutral(1.1 * th.Qc), th.k
    lam = 2 * math.pi / k
    n, dt, t_end = (240, 0.02, 24.0) if FULL else (160, 0.05, 24.0)
    times = np.linspace(0.0, t_end, 9)
    d = 1e-5
    r = simulate(MotorProblem(p, M, l0=6 * lam, t_end=t_end, n_cells=n, t_eval=tuple(times),
                              fixed_step=dt, c0=lambda x: 1 + d * np.cos(k * x)))
    xs = np.linspace(0.0, 3 * lam, 3001)
    amp = np.array([[2 / (3 * lam) * np.trapezoid((np.interp(xs, r.x(j), f[j]) - 1)
                                                   * np.cos(k * xs), xs) for f in (r.rho, r.c)]
                    for j in range(times.size)]) / d
    pred = np.array([expm(growth_matrix(k, p, M) * t) @ np.array([0.0, 1.0]) for t in times])
    assert np.max(np.abs(amp - pred)) < 1e-2 * np.max(np.abs(pred))
