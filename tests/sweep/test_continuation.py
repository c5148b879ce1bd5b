"""Continuation along the rows of a full-model sweep gives the point-by-point answers.

The reference is the full route evaluated at each point alone (``routes.full_point`` without
a row: :func:`neurogel.axoplasm.steady.classify_steady` from its own first iterate); the
continued answers must have the same states, statuses and messages, and lengths and
velocities equal to the solver tolerance.
"""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.parameters import Dimensionless
from neurogel.results import State
from neurogel.routes import get_route
from neurogel.sweep import Grid, parse_axis, run_sweep
from neurogel.sweep.continuation import RowContinuation

#: The groups of Fig. 5(a).
BASE = Dimensionless(w=0.1, a=0.1, Qc=0.3, Qmu=0.0)

#: Relative agreement asked of continued lengths (the steady solvers' Newton tolerance is
#: 1e-9 on the step relative to 1 + max|z|, and the unknown is log l).
RTOL = 1e-9

#: Absolute agreement asked of continued velocities: the same tolerance fixes V to about
#: 1e-9 absolute, so near Q_s, where V -> 0, a relative bound would ask for more than the
#: solvers give (both paths agree to about 2e-12 on the Fig. 5 grid).
VTOL = 1e-10

ROUTE = get_route("full", "point")


def assert_same(continued, reference) -> None:
    assert (continued.state, continued.status, continued.message) == \
        (reference.state, reference.status, reference.message)
    assert continued.length == pytest.approx(reference.length, rel=RTOL)
    assert continued.velocity == pytest.approx(reference.velocity, rel=RTOL, abs=VTOL)


@pytest.mark.parametrize("p", [BASE.replace(eps=1e-3), BASE.replace(eps=0.1),
                               BASE.replace(eps=10.0),
                               Dimensionless(w=0.5, a=1.0, eps=1.0, Qc=0.5, Qmu=0.1)],
                         ids=["fig5-eps1e-3", "fig5-eps0.1", "fig5-eps10", "w0.5-a1"])
def test_a_continued_row_gives_the_point_by_point_answers(p):
    th = ROUTE.threshold(p)
    row = RowContinuation()
    states = []
    for Q in np.linspace(p.Qmu - 0.01, p.Qmu + 2.5 * (th.Q_s - p.Qmu), 48):
        q = p.replace(Q=float(Q))
        continued = ROUTE.point(q, th, row=row)
        assert_same(continued, ROUTE.point(q, th))
        states.append(continued.state)
    assert states.count(State.STATIC) >= 10 and states.count(State.MOTILE) >= 10


def test_a_row_in_any_order_gives_the_same_answers():
    """The continuation is a start, not an answer: shuffled loads (far neighbours, Newton
    failing from the prediction, the point solver taking over) change nothing."""
    p = BASE.replace(eps=1.0)
    th = ROUTE.threshold(p)
    row = RowContinuation()
    loads = np.random.default_rng(3).permutation(np.linspace(0.001, 0.06, 24))
    for Q in loads:
        q = p.replace(Q=float(Q))
        assert_same(ROUTE.point(q, th, row=row), ROUTE.point(q, th))


def test_threshold_decided_states_agree_with_the_solves_at_the_boundaries():
    """Just above Q_mu a short static state exists, just below Q_s a long one, and just above
    Q_s a slow forward wave: the states that Q_mu and Q_s decide before any solve are those
    the solvers find, on a continued row as alone."""
    p = BASE.replace(eps=0.1)
    th = ROUTE.threshold(p)
    row = RowContinuation()
    gap = 1e-4 * (th.Q_s - p.Qmu)
    loads = [p.Qmu - gap, p.Qmu + gap, *np.linspace(p.Qmu + 0.1 * th.Q_s, th.Q_s - gap, 10),
             th.Q_s + gap, th.Q_s + 10 * gap]
    results = [ROUTE.point(p.replace(Q=float(Q)), th, row=row) for Q in loads]
    for Q, r in zip(loads, results, strict=True):
        assert_same(r, ROUTE.point(p.replace(Q=float(Q)), th))
    collapse, short, *static, slow, faster = results
    assert collapse.state is State.COLLAPSE and collapse.length == 0.0
    assert short.state is State.STATIC and 0 < short.length < static[0].length
    assert all(r.state is State.STATIC for r in static)
    assert np.all(np.diff([r.length for r in static]) > 0)   # l_s grows towards Q_s
    assert static[-1].length > 10 * static[0].length
    assert slow.state is State.MOTILE and 0 < slow.velocity < faster.velocity < 1e-2


def test_a_continued_point_costs_one_factorisation_and_few_residuals(collocation_calls):
    """Cost counters, not timings: over a row of 120 static and motile points the continued
    solves factorise the Jacobian at most 1.3 times per point and evaluate the residual at
    most 0.6 times as often as the points solved alone."""
    calls = collocation_calls("factorise", "residual")
    p = BASE.replace(eps=0.1)
    th = ROUTE.threshold(p)
    loads = [float(Q) for Q in np.linspace(0.0005, 0.06, 120)]
    row = RowContinuation()
    for Q in loads:
        ROUTE.point(p.replace(Q=Q), th, row=row)
    continued = dict(calls)
    for Q in loads:
        ROUTE.point(p.replace(Q=Q), th)
    by_itself = {name: calls[name] - continued[name] for name in calls}
    assert continued["factorise"] <= 1.3 * len(loads)
    assert continued["residual"] <= 0.6 * by_itself["residual"]


def test_a_full_sweep_equals_the_points_evaluated_one_by_one(tmp_path):
    g = Grid(BASE, (parse_axis("Q=-0.02:0.06:30"), parse_axis("eps=1e-3:10:3:log")))
    s = run_sweep(g, "full", tmp_path / "f.zarr", workers=1)
    assert s.complete and s.counts.get("failed", 0) == 0
    ds = s.store.open_dataset(lazy=False)
    thresholds: dict[float, object] = {}
    for i in range(g.shape[0]):
        for j in range(g.shape[1]):
            p = g.params((i, j))
            th = thresholds.setdefault(p.eps, ROUTE.threshold(p))
            ref = ROUTE.point(p, th)
            point = ds.isel(Q=i, eps=j)
            assert str(point.state.values) == ref.state.value
            assert int(point.status.values) == int(ref.status)
            assert str(point.message.values) == ref.message
            assert float(point.length) == pytest.approx(ref.length, rel=RTOL)
            assert float(point.velocity) == pytest.approx(ref.velocity, rel=RTOL, abs=VTOL)
            assert float(point.Q_s) == th.Q_s


def test_continued_waves_reuse_their_neighbours_factorisation(collocation_calls):
    """Along a motile stretch of a row the continued wave solves start from the previous
    point's factorisation (same mesh and domain): far fewer factorisations than points."""
    calls = collocation_calls("factorise")
    p = BASE.replace(eps=0.1)
    th = ROUTE.threshold(p)
    loads = [float(Q) for Q in np.linspace(1.2 * th.Q_s, 2.0 * th.Q_s, 60)]
    row = RowContinuation()
    answers = [ROUTE.point(p.replace(Q=Q), th, row=row) for Q in loads]
    assert calls["factorise"] <= 0.3 * len(loads)
    for Q, got in zip(loads[::10], answers[::10], strict=True):
        alone = ROUTE.point(p.replace(Q=Q), th)
        assert got.state is alone.state is State.MOTILE
        assert got.velocity == pytest.approx(alone.velocity, rel=0.0, abs=1e-10)
