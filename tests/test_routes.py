"""The registry of routes: look-up, the errors that list the valid names, and the evaluators."""

from __future__ import annotations

import math

import pytest

from neurogel.analytic import metamodel, static_eps0
from neurogel.analytic.neurite import neurite_state_metamodel
from neurogel.parameters import PAPER_DEFAULTS, Dimensionless, ParameterError
from neurogel.results import State, Status
from neurogel.routes import EVALUATORS, ROUTES, get_route, route_names, static_state


def test_the_registry_holds_the_five_routes():
    assert route_names() == ("eps0", "metamodel", "full", "simulation", "motors")
    assert route_names("threshold") == route_names()
    assert route_names("point") == ("eps0", "metamodel", "full", "simulation")
    assert route_names("neurite") == ("metamodel", "full", "simulation")
    for name, route in ROUTES.items():
        assert route.name == name
        assert all(route.offers(e) == (name in route_names(e)) for e in EVALUATORS)


def test_errors_list_the_valid_names():
    with pytest.raises(ParameterError, match=r"unknown route 'exact'; valid routes are \["):
        get_route("exact")
    with pytest.raises(ParameterError, match=r"route 'motors' has no neurite evaluator; valid "
                                             r"routes are \['metamodel', 'full', 'simulation'\]"):
        get_route("motors", "neurite")
    with pytest.raises(ParameterError, match="unknown evaluator 'length'"):
        route_names("length")


def test_closed_form_routes_are_their_closed_forms():
    p = Dimensionless(Q=0.045)
    assert get_route("eps0").threshold(p).Q_s == static_eps0.threshold(p)
    meta = get_route("metamodel")
    th = meta.threshold(p, guess=0.01)  # a guess changes nothing for a closed form
    assert th.Q_s == metamodel.threshold(p) and th.success
    point = meta.point(p, th)
    assert point.state is State.STATIC and point.length == metamodel.static_length(p)
    assert meta.neurite(PAPER_DEFAULTS) == neurite_state_metamodel(PAPER_DEFAULTS)


def test_the_full_threshold_uses_its_guess_and_agrees_without():
    full = get_route("full").threshold
    p = PAPER_DEFAULTS.replace(eps=0.1)
    cold = full(p)
    warm = full(p, guess=cold.Q_s * 1.01)
    assert cold.success and warm.success
    assert warm.Q_s == pytest.approx(cold.Q_s, rel=1e-8)
    assert full(p, guess=math.nan).Q_s == pytest.approx(cold.Q_s, rel=1e-12)


@pytest.mark.parametrize("name", ["eps0", "metamodel"])
def test_static_state_outside_the_static_range(name):
    inside = static_state(Dimensionless(Q=0.04), name)
    assert inside.state is State.STATIC and inside.success and inside.length > 0
    for Q, state in ((0.0, State.COLLAPSE), (0.2, State.MOTILE)):
        r = static_state(Dimensionless(Q=Q), name)
        assert r.state is state and r.status is Status.NO_SOLUTION and math.isnan(r.length)
        assert "Qmu < Q < Q_s" in r.message


def test_the_motors_route_is_the_three_field_threshold():
    from neurogel.motors import MotorParameters
    from neurogel.motors.waves import stalling_threshold

    p = PAPER_DEFAULTS.replace(eps=0.1)
    th = get_route("motors", "threshold").threshold(p)
    assert th.success and th.Q_s == stalling_threshold(p, MotorParameters()).Q_s
    assert p.Qmu < th.Q_s < static_eps0.threshold(p)


def test_full_point_continued_along_its_row_gives_the_unstarted_answers():
    route = get_route("full", "point")
    assert route.continuation is not None
    p = Dimensionless(w=0.1, a=0.1, Qc=0.3, Qmu=0.0, eps=1.0)
    th = route.threshold(p)
    row = route.continuation()
    states = []
    for k in range(14):  # collapse, static and motile points of one row, Q increasing
        q = p.replace(Q=-0.004 + 0.004 * k)
        alone, continued = route.point(q, th), route.point(q, th, row=row)
        states.append(continued.state)
        assert (continued.state, continued.status, continued.message) == \
            (alone.state, alone.status, alone.message)
        assert continued.length == pytest.approx(alone.length, rel=1e-9)
        assert continued.velocity == pytest.approx(alone.velocity, rel=1e-9, abs=1e-10)
    assert set(states) == {State.COLLAPSE, State.STATIC, State.MOTILE}
