"""The large-eps law derived in neurogel.analytic.large_eps against the full travelling wave."""

from __future__ import annotations

import pytest

from neurogel import Dimensionless
from neurogel.analytic import large_eps
from neurogel.axoplasm.waves import solve_travelling_wave, stalling_threshold

BASE = Dimensionless(w=0.1, a=0.1, Qc=0.3, Qmu=0.0)


@pytest.mark.parametrize("dQ", [0.05, 0.2])
def test_two_term_law_converges_to_full_wave_velocity(dQ):
    errors = []
    for eps in (1e2, 1e3, 1e4):
        p = BASE.replace(eps=eps, Q=dQ)
        wave = solve_travelling_wave(p)
        assert wave.success, wave.message
        errors.append(abs(large_eps.velocity(p) / wave.velocity - 1.0))
        # the printed law (leading term ~ eps) is off by a growing factor
        assert large_eps.paper_velocity(p) / wave.velocity > 1.5
    # the relative error falls roughly like 1/eps (absolute error o(1) against V ~ sqrt(eps))
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 3e-3 and errors[1] < 2e-2


def test_stall_load_tends_to_qmu_like_inverse_sqrt_eps():
    qs = []
    for eps in (1e3, 1e4):
        p = BASE.replace(eps=eps)
        full = stalling_threshold(p)
        assert full.success, full.message
        assert full.Q_s == pytest.approx(large_eps.threshold(p), rel=0.03)
        qs.append(full.Q_s - p.Qmu)
    # Q_s - Qmu ~ eps^(-1/2), i.e. a factor sqrt(10) = 3.16 per decade up to corrections
    assert 2.3 < qs[0] / qs[1] < 3.3
