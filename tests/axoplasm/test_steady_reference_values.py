"""The steady solvers at the benchmark tolerance against recorded reference values.

The references were computed with the solvers as they stood before the Newton factorisation
eliminated the cortex velocity (commit 797dffd, which eliminated the flux only and
factorised ``2 n + 3`` unknowns), at the default ``n = 64`` and ``tol = 1e-12``::

    solve_static(p, tol=1e-12).length
    stalling_threshold(p, tol=1e-12).Q_s
    solve_travelling_wave(p, tol=1e-12).velocity

so they check the faster factorisation and Newton loop, not the discretisation (whose error
the limit, convergence and independent-solver tests of ``test_steady_static.py`` and
``test_steady_waves.py`` bound).  The points are those of ``benchmarks/bench_steady.py``, the
performance point ``eps = 1, a = w = 0.1, Qc = 0.3, Qmu = 0`` and one point of each other
route: small eps, a static state near ``Q_s`` (the branch search), a wave below ``Q_s``
and a wave reached by continuation in the load.  The static branch ``Q(l)`` on short domains
(``branch_load(p, l, n=n, tol=1e-12)``, where ``w v''`` dominates the momentum rows) checks
that eliminating ``v`` keeps the Newton direction accurate there.
"""

from __future__ import annotations

import pytest

from neurogel.axoplasm import solve_static, solve_travelling_wave, stalling_threshold
from neurogel.axoplasm.static import branch_load
from neurogel.parameters import Dimensionless

PERFORMANCE = {"eps": 1.0, "a": 0.1, "w": 0.1, "Qc": 0.3, "Qmu": 0.0}

#: Solver tolerance of the performance target; the answers must agree far below it.
TOL = 1e-8
RTOL = 1e-9

STATIC_LENGTHS = [
    (Dimensionless(eps=0.1, Q=0.045), 0.7089145595329366),
    (Dimensionless(**PERFORMANCE, Q=0.012), 0.4728042549397153),
    (Dimensionless(eps=1e-3, Q=0.04), 0.4352702728022029),
    (Dimensionless(eps=1e-2, Q=0.054458), 26.212988859434525),  # 1e-4 below Q_s: branch
]

THRESHOLDS = [
    (Dimensionless(eps=1.0), 0.05279579670312796),
    (Dimensionless(**PERFORMANCE), 0.025329701077387086),
    (Dimensionless(eps=1e-3), 0.054703067768415936),
    (Dimensionless(eps=10.0, w=0.3, a=0.5), 0.06414834919717086),
]

VELOCITIES = [
    (Dimensionless(eps=1.0, Q=0.5), 1.4944982144022816),
    (Dimensionless(**PERFORMANCE, Q=0.06), 0.11476506695742084),
    (Dimensionless(eps=1e-3, Q=0.1), 0.004961018898598558),
    (Dimensionless(eps=1.0, Q=0.04), -0.042351393693427976),  # below Q_s: shrinking
    (Dimensionless(eps=1e-3, Q=1.0), 0.10826488507592576),  # continued in the load
]


#: (parameters, length, degree, Q(l) of the reference)
SHORT_BRANCH_POINTS = [
    (Dimensionless(eps=0.3, w=0.9, a=0.05), 0.0049, 96, 0.03002160697155317),
    (Dimensionless(eps=3e-3, w=0.02, a=0.02), 0.0014, 24, 0.03000017999268634),
    (Dimensionless(eps=30.0, w=0.5, a=1.0, Qc=0.5, Qmu=-0.02), 0.0013, 96,
     -0.019999414139503662),
]


@pytest.mark.parametrize("p,reference", STATIC_LENGTHS)
def test_static_length_matches_the_reference(p, reference):
    s = solve_static(p, tol=TOL)
    assert s.success
    assert s.length == pytest.approx(reference, rel=RTOL)


@pytest.mark.parametrize("p,reference", THRESHOLDS)
def test_stalling_threshold_matches_the_reference(p, reference):
    r = stalling_threshold(p, tol=TOL)
    assert r.success
    assert r.Q_s == pytest.approx(reference, rel=RTOL)


@pytest.mark.parametrize("p,reference", VELOCITIES)
def test_wave_velocity_matches_the_reference(p, reference):
    wave = solve_travelling_wave(p, tol=TOL)
    assert wave.success
    assert wave.velocity == pytest.approx(reference, rel=RTOL)


@pytest.mark.parametrize("p,length,n,reference", SHORT_BRANCH_POINTS)
def test_short_branch_load_matches_the_reference(p, length, n, reference):
    Q, status, message = branch_load(p, length, n=n)
    assert status.success, message
    assert Q == pytest.approx(reference, rel=RTOL)


@pytest.mark.parametrize("p,reference", VELOCITIES[:3])
@pytest.mark.parametrize("slope", [-0.5, -3.0])
def test_wave_whose_load_follows_its_velocity_meets_the_reference(p, reference, slope):
    """The coupled wave (a growth cone's ``Q = Q0 + slope V``) on the line through the
    reference point ``(Q, V)`` of a fixed-load wave: it is that wave."""
    line = p.replace(Q=p.Q - slope * reference)  # the load at V = 0
    wave = solve_travelling_wave(line, load_slope=slope, tol=TOL)
    assert wave.success
    assert wave.velocity == pytest.approx(reference, rel=RTOL)
    assert wave.load == pytest.approx(p.Q, rel=RTOL)
