"""Coupled time-dependent neurite: decided states, the coupling at the end of the run, and
agreement with the steady routes."""

from __future__ import annotations

import math

import pytest

from conftest import FULL
from neurogel.analytic import growth_cone, metamodel
from neurogel.neurite.dynamics import neurite_problem, simulate_neurite
from neurogel.neurite.whole import neurite_state
from neurogel.parameters import PAPER_DEFAULTS, PAPER_TEXT, ParameterError
from neurogel.results import State

N_CELLS = 100 if FULL else 40


def test_problem_carries_the_growth_cone_coupling():
    prob = neurite_problem(PAPER_TEXT.replace(eps=1.0), l0=5.0, t_end=10.0)
    assert prob.coupling is not None and prob.coupling.name == "growth_cone"
    assert prob.coupling.residual(0.0, 0.07, 5.0) == pytest.approx(0.0)


def test_motile_run_ends_on_the_coupled_steady_state():
    p = PAPER_DEFAULTS.replace(eps=1.0, Qmu=-0.02)
    s = simulate_neurite(p, n_cells=N_CELLS)
    assert s.success and s.state.state is State.MOTILE and s.state.method == "simulation"
    # stress continuity: the cone moves with the tip at the reported load
    assert growth_cone.velocity(p, s.state.Q_tip) == pytest.approx(s.state.velocity, rel=1e-12)
    # the run itself ended close to that load
    assert s.result.snapshots.data["Q"][-1] == pytest.approx(s.state.Q_tip, abs=1e-3)
    # the load lies between the axoplasm threshold and the cone's stall load
    assert metamodel.threshold(p) - 0.01 < s.state.Q_tip < p.Q_gc
    assert math.isinf(s.state.length)


def test_collapse_when_the_cone_cannot_hold_the_microtubules():
    s = simulate_neurite(PAPER_DEFAULTS.replace(eps=1.0, vp=0.05), n_cells=N_CELLS)
    assert s.state.state is State.COLLAPSE and s.state.length == 0.0


@pytest.mark.slow
def test_static_run_stalls_the_cone_at_a_length_close_to_the_metamodel():
    p = PAPER_DEFAULTS.replace(eps=1.0)
    s = simulate_neurite(p, n_cells=N_CELLS)
    assert s.state.state is State.STATIC
    assert s.state.Q_tip == pytest.approx(p.Q_gc, rel=1e-3)  # cone stalled: V_gc(Q) = 0
    meta = neurite_state(p, "metamodel")
    assert 1.0 < s.state.length / meta.length < 1.15  # the meta-model is ~7% short at eps = 1


def test_motile_run_agrees_with_the_steady_full_route():
    from neurogel.neurite.whole import solve_neurite_full

    p = PAPER_DEFAULTS.replace(eps=1.0, Qmu=-0.02)
    full = solve_neurite_full(p)
    s = simulate_neurite(p, n_cells=N_CELLS)
    assert full.success
    assert s.state.velocity == pytest.approx(full.state.velocity, rel=5e-3)
    assert s.state.Q_tip == pytest.approx(full.state.Q_tip, rel=5e-3)


def test_invalid_input():
    with pytest.raises(ParameterError, match="Dimensionless"):
        simulate_neurite({"eps": 1.0})  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="l0"):
        simulate_neurite(PAPER_DEFAULTS, l0=-1.0)
