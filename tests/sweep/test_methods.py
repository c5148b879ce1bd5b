"""Per-point routes of a sweep: closed forms reproduced, Fig. 4 agreement, route look-up."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel import routes
from neurogel.analytic import metamodel, static_eps0
from neurogel.parameters import Dimensionless, ParameterError
from neurogel.reproduce.figures import fig4
from neurogel.results import State, Status
from neurogel.sweep.engine import BlockTask, evaluate_block
from neurogel.sweep.grid import Grid, Points, parse_axis
from neurogel.sweep.methods import METHODS, get_method


@pytest.mark.parametrize("a, w", [(0.05, 0.1), (1.0, 0.1), (0.1, 0.5), (0.1, 0.8)])
def test_eps0_method_agrees_with_fig4(a, w):
    """The sweep's eps0 lengths are Fig. 4's length-force curve, point for point."""
    p = Dimensionless(w=w, a=a, Qc=5.0, Qmu=0.0)
    Q, L = fig4.length_force_curve(p, 15)
    task = BlockTask(((0, Q.size),), Points(p, {"Q": tuple(Q)}), "eps0")
    _, out = evaluate_block(task)
    assert (out["state"] == "static").all()
    np.testing.assert_allclose(out["length"], L, rtol=1e-12)
    np.testing.assert_allclose(out["Q_s"], static_eps0.threshold(p))


def test_eps0_states_at_the_thresholds():
    p = Dimensionless(Qmu=0.0)
    th = routes.eps0_threshold(p)
    assert routes.eps0_point(p.replace(Q=0.0), th).state is State.COLLAPSE
    motile = routes.eps0_point(p.replace(Q=th.Q_s), th)
    assert motile.state is State.MOTILE and motile.length == math.inf
    assert math.isnan(motile.velocity)


def test_metamodel_method_is_the_closed_form():
    g = Grid(Dimensionless(Qmu=0.03), (parse_axis("Q=0:0.1:21"), parse_axis("eps=1e-3,1,10")))
    _, out = evaluate_block(BlockTask(((0, 21), (0, 3)), g, "metamodel"))
    for ix in np.ndindex(*g.shape):
        p = g.params(ix)
        Qs = metamodel.threshold(p)
        assert out["Q_s"][ix] == Qs and out["Q_mu"][ix] == 0.03 and out["Q_gc"][ix] == p.Q_gc
        if p.Q <= p.Qmu:
            assert out["state"][ix] == "collapse" and out["length"][ix] == 0.0
        elif p.Q < Qs:
            assert out["state"][ix] == "static"
            assert out["length"][ix] == metamodel.static_length(p)
            assert out["velocity"][ix] == 0.0
        else:
            assert out["state"][ix] == "motile"
            assert out["velocity"][ix] == metamodel.motile_velocity(p)
    assert (out["status"] == 0).all() and np.all(out["wall_time"] >= 0)


def test_unknown_method_lists_valid_names():
    with pytest.raises(ParameterError, match=r"valid routes are \['eps0', 'metamodel', 'full', "
                                             r"'simulation'\]"):
        get_method("newton")


def test_a_sweep_runs_the_routes_with_points_only():
    assert list(METHODS) == ["eps0", "metamodel", "full", "simulation"]
    assert all(METHODS[name] is routes.ROUTES[name] for name in METHODS)
    with pytest.raises(ParameterError, match="route 'motors' has no point evaluator"):
        get_method("motors")


def test_failed_threshold_marks_its_row_failed():
    p = Dimensionless(Q=0.04)
    th = routes.Threshold(math.nan, Status.CONVERGENCE_FAILURE, "no root bracketed")
    r = routes.full_point(p, th)
    assert r.state is State.FAILED and r.status is Status.CONVERGENCE_FAILURE
    assert "no root bracketed" in r.message
