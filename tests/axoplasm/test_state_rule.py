"""The state rule (neurogel.results.classify) for every ordering of Qmu, Qc and Q_s,
checked point by point against the solvers it summarises.

The rule says: a static state exists exactly for Q strictly between Qmu and Q_s; it is stable
when Qmu < Q_s and unstable (a separatrix between collapse and motion) when Q_s < Qmu; the
long neurite moves where the travelling-wave velocity is positive (Q > Q_s).  The points are
drawn over the Table I ranges and beyond them: Qc < Qmu and Qc > Qmu, both signs of Qmu,
eps from 1e-4 to 1e3, a from 1e-3 to 10, w from 0.02 to 0.95, and every tenth point within
1e-13 to 1e-2 (relative) of Q_s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from conftest import FULL
from neurogel.axoplasm.stability import static_stability
from neurogel.axoplasm.steady import solve_static, solve_travelling_wave
from neurogel.axoplasm.timestep import AxoplasmProblem, SolverOptions, classify_by_simulation
from neurogel.axoplasm.timestep import simulate as run
from neurogel.parameters import Dimensionless
from neurogel.results import State, bistable, threshold_bounds
from neurogel.routes import get_route

DECIDED = (State.COLLAPSE, State.STATIC, State.MOTILE)
#: The point of the finding: Qc < Qmu, eps = 1, the static state unstable.
WEDGE = Dimensionless(eps=1.0, Qc=0.01, Qmu=0.05, Q=0.049)


def draw(n: int, seed: int) -> list[Dimensionless]:
    """``n`` parameter sets; every tenth is moved next to the full model's Q_s."""
    rng = np.random.default_rng(seed)
    route = get_route("full")
    out = []
    for k in range(n):
        Qc, Qmu = rng.uniform(0.0, 0.45), rng.uniform(-0.3, 0.4)
        lo, hi = threshold_bounds(Qmu, Qc)
        span = hi - lo
        p = Dimensionless(w=rng.uniform(0.02, 0.95), a=10 ** rng.uniform(-3, 1),
                          eps=10 ** rng.uniform(-4, 3), Qc=Qc, Qmu=Qmu,
                          Q=rng.uniform(lo - 0.5 * span, hi + 0.5 * span))
        if k % 10 == 9:
            Q_s = route.threshold(p).Q_s
            p = p.replace(Q=Q_s + span * rng.choice([1e-13, 1e-7, 1e-4, 1e-2])
                          * rng.choice([-1.0, 1.0]))
        out.append(p)
    return out


POINTS = draw(500, seed=20261224)


def test_the_sample_covers_every_ordering():
    route = get_route("full")
    wedge = [p for p in POINTS if p.Qc < p.Qmu]
    assert len(wedge) >= 100 and len(POINTS) - len(wedge) >= 200
    assert sum(p.Qmu < 0 for p in POINTS) >= 100
    eps = np.log10([p.eps for p in POINTS])
    assert eps.min() < -3.8 and eps.max() > 2.8
    bistable_points = [p for p in wedge if bistable(p.Qmu, route.threshold(p).Q_s, p.Q)]
    assert len(bistable_points) >= 20


@pytest.mark.parametrize("chunk", range(5))
def test_the_rule_agrees_with_the_wave_and_static_solvers(chunk):
    """At each of 500 points: the full route's state against the sign of the travelling-wave
    velocity and the existence of a static state; undecided only within the threshold
    solver's accuracy of Q_s.  A wave solve may fail only where the rule needs none (below
    both loads), at most twice in a chunk."""
    route = get_route("full")
    wrong, failed_waves = [], []
    for p in POINTS[chunk::5]:
        th = route.threshold(p)
        assert th.status.success, th.message
        point = route.point(p, th)
        gap = p.Q - th.Q_s
        if point.state is State.UNDECIDED:
            if abs(gap) > 1e-9 * max(1.0, abs(th.Q_s)):
                wrong.append((p, "undecided far from Q_s", gap))
            continue
        assert point.state in DECIDED, (p, point.message)
        wave = solve_travelling_wave(p)
        if not wave.success:  # the rule decided it without a wave: see the count below
            assert point.state is State.COLLAPSE and p.Q <= threshold_bounds(p.Qmu, p.Qc)[0]
            failed_waves.append(p)
            continue
        if (point.state is State.MOTILE) != (wave.velocity > 0):
            wrong.append((p, point.state, wave.velocity))
        static_exists = min(p.Qmu, th.Q_s) < p.Q < max(p.Qmu, th.Q_s)
        if point.state is State.STATIC or bistable(p.Qmu, th.Q_s, p.Q):
            assert static_exists
            s = solve_static(p)
            if not (s.success and s.length > 0):
                wrong.append((p, "no static state where the rule has one", s.message))
            elif point.state is State.STATIC and abs(s.length / point.length - 1) > 1e-8:
                wrong.append((p, "static length", s.length, point.length))
        else:
            assert not static_exists
            assert point.state is State.COLLAPSE or p.Q > max(p.Qmu, th.Q_s)
    assert wrong == []
    assert len(failed_waves) <= 2  # fast retraction waves deep below both loads


def _time_points() -> list[Dimensionless]:
    return POINTS if FULL else POINTS[::12]


@pytest.mark.slow
def test_the_rule_agrees_with_the_time_solver():
    """The time-dependent solver (96 cells; from the eps -> 0 static state where it is
    stable, from a neurite longer than the unstable one otherwise) decides no point
    differently from the rule; it may stay undecided near Q_s, where its mesh cannot tell
    the side, but must decide most points farther than 1 % of |Qc - Qmu| from Q_s.
    Reduced form: every twelfth point (42); NEUROGEL_FULL_TESTS=1: all 500."""
    route = get_route("full")
    wrong, far, far_decided = [], 0, 0
    for p in _time_points():
        th = route.threshold(p)
        rule = route.point(p, th).state
        sim = classify_by_simulation(p, n_cells=96)
        if rule in DECIDED and sim.state in DECIDED and sim.state is not rule:
            wrong.append((p, rule, sim.state, sim.message))
        lo, hi = threshold_bounds(p.Qmu, p.Qc)
        if abs(p.Q - th.Q_s) > 1e-2 * (hi - lo):
            far += 1
            far_decided += sim.state in DECIDED
    assert wrong == []
    assert far_decided >= 0.8 * far


def test_a_time_run_near_q_s_stays_undecided_where_its_mesh_cannot_tell():
    """eps = 117, a = 0.005, Q = Q_s + 1e-4 |Qc - Qmu| (motile by the steady solvers, their
    Q_s converged to 1e-11): the 96-cell run approaches a static state of length 36.9 that
    its own mesh makes (104 on 192 cells, none on 384). The run checks a long static state on
    twice its cells and, where they disagree, is undecided with the reason, not static."""
    p = Dimensionless(w=0.5668585119135161, a=0.0048956360895955, eps=117.3831201379149,
                      Q=0.07692485460744715, Qc=0.4088020384670823, Qmu=-0.1550058480266417)
    route = get_route("full")
    assert route.point(p, route.threshold(p)).state is State.MOTILE
    sim = classify_by_simulation(p, n_cells=96)
    assert sim.state is State.UNDECIDED
    assert "depends on the mesh" in sim.message and "192" in sim.message
    # a long static state that both meshes give: decided, its error estimated from the two
    # (second order: the 96-cell error is 4/3 of the gap to 192 cells)
    s = classify_by_simulation(Dimensionless(eps=1.0, Qmu=0.0, Q=0.025), n_cells=96)
    assert s.state is State.STATIC and "from the mesh (192 cells)" in s.message
    off = abs(s.length - solve_static(s.problem.params).length)
    assert 0.9 * s.error <= off <= 1.6 * s.error


def test_the_unstable_static_state_separates_collapse_from_motion():
    """At Qc < Qmu, Q_s < Q < Qmu: the static state exists, has one real unstable eigenvalue,
    and a run from its profile stretched by 3 % moves while one shrunk by 3 % collapses."""
    route = get_route("full")
    th = route.threshold(WEDGE)
    assert bistable(WEDGE.Qmu, th.Q_s, WEDGE.Q)
    assert route.point(WEDGE, th).state is State.MOTILE
    s = solve_static(WEDGE)
    assert s.success
    stab = static_stability(WEDGE)
    assert stab.success and stab.n_unstable == 1
    lead = stab.leading_eigenvalue
    assert lead.real > 0 and lead.imag == 0.0
    outcomes = {}
    for factor in (0.97, 1.03):
        l0 = factor * s.length
        problem = AxoplasmProblem(WEDGE, l0=l0, t_end=20000.0,
                                  rho0=lambda x, l0=l0: np.interp(x * s.length / l0, s.x, s.rho))
        outcomes[factor] = run(problem, SolverOptions(n_cells=64))
    assert outcomes[0.97].state is State.COLLAPSE
    assert outcomes[1.03].state is State.MOTILE
    wave = solve_travelling_wave(WEDGE)
    assert outcomes[1.03].velocity == pytest.approx(wave.velocity, rel=2e-3)


def test_a_stable_ordering_has_a_stable_static_state():
    p = Dimensionless(eps=1.0, Q=0.045)
    th = get_route("full").threshold(p)
    assert not bistable(p.Qmu, th.Q_s, p.Q)
    stab = static_stability(p)
    assert stab.success and stab.n_unstable == 0


@pytest.mark.parametrize("name", ["eps0", "metamodel", "full"])
def test_every_route_gives_the_unstable_length_with_the_state(name):
    """``static_state`` keeps the state motile and gives the separatrix length; the three
    routes agree on it to their approximation (eps -> 0 and the meta-model within 20 %)."""
    from neurogel.routes import static_state

    r = static_state(WEDGE, name)
    full = solve_static(WEDGE).length
    assert r.state is State.MOTILE and r.status.success
    assert "unstable" in r.message and math.isfinite(r.length)
    assert r.length == pytest.approx(full, rel=1e-12 if name == "full" else 0.2)


def test_the_whole_neurite_in_the_wedge_is_motile():
    """``state --route full --Qc 0.01 --Qmu 0.05``: Q_s < Q_gc < Qmu, so the coupled wave
    moves (V > 0 at a tip load between Q_s and Q_gc) and the message names the separatrix."""
    from neurogel.neurite.whole import solve_neurite_full

    p = Dimensionless(Qc=0.01, Qmu=0.05)
    r = solve_neurite_full(p)
    st = r.state
    assert r.success and st.state is State.MOTILE and st.velocity > 0
    assert st.Q_s < st.Q_tip < st.Q_gc < st.Q_mu
    assert "unstable" in st.message
    meta = get_route("metamodel", "neurite").neurite(p)
    assert meta.state is State.MOTILE and meta.velocity > 0
