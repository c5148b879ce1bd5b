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


# ------------------------------------------------------- the distance from the full model
def test_the_default_route_is_the_full_model_and_approximations_are_named():
    from neurogel.routes import APPROXIMATIONS, DEFAULT_ROUTE, with_approximations

    assert DEFAULT_ROUTE == "full" and DEFAULT_ROUTE not in APPROXIMATIONS
    assert with_approximations("neurite") == ("full", "metamodel")
    assert with_approximations("point") == ("full", "eps0", "metamodel")


def _solved(p, evaluator):
    return lambda name: get_route(name, evaluator).neurite(p)


def test_difference_from_full_of_a_static_neurite_is_that_of_the_lengths():
    """At the defaults both routes find the neurite static: the deciding value is the static
    length, (meta - full)/full from the two routes' own lengths."""
    from neurogel.routes import difference_from_full

    p = PAPER_DEFAULTS
    meta, full = neurite_state_metamodel(p), get_route("full", "neurite").neurite(p)
    d = difference_from_full("metamodel", meta, _solved(p, "neurite"))
    assert (d.full_state, d.same_state, d.quantity) == ("static", True, "length")
    assert d.full_value == full.length and d.value == meta.length
    assert d.relative_difference == pytest.approx((meta.length - full.length) / full.length,
                                                  rel=1e-14)
    assert -0.2 < d.relative_difference < -0.15  # 0.330 um against 0.407 um
    assert d.to_dict()["relative_difference_from_full"] == d.relative_difference


def test_difference_from_full_of_a_motile_neurite_is_that_of_the_velocities():
    from neurogel.routes import difference_from_full

    p = PAPER_DEFAULTS.replace(Qmu=-0.02)
    meta = neurite_state_metamodel(p)
    full = get_route("full", "neurite").neurite(p)
    d = difference_from_full("metamodel", meta, _solved(p, "neurite"))
    assert d.quantity == "velocity" and d.same_state
    assert d.relative_difference == pytest.approx(meta.velocity / full.velocity - 1, rel=1e-12)


def test_difference_from_full_is_not_computed_without_a_common_value():
    """None with its reason: both collapsed, states that differ, a velocity eps0 does not
    give, a failed full solve; and no comparison at all for the full model itself."""
    from dataclasses import replace

    from neurogel.routes import difference_from_full

    collapsed = PAPER_DEFAULTS.replace(Qmu=0.05)
    d = difference_from_full("metamodel", neurite_state_metamodel(collapsed),
                             _solved(collapsed, "neurite"))
    assert d.relative_difference is None and d.same_state and "both collapse" in d.reason
    static = neurite_state_metamodel(PAPER_DEFAULTS)
    motile = replace(static, state=State.MOTILE, length=math.inf, velocity=0.01)
    d = difference_from_full("metamodel", motile, _solved(PAPER_DEFAULTS, "neurite"))
    assert d.same_state is False and d.relative_difference is None
    assert d.reason == "the states differ: metamodel motile, full model static"
    p = Dimensionless(Q=0.2)  # motile: eps0 has no travelling wave, so no velocity
    d = difference_from_full("eps0", static_state(p, "eps0"), lambda n: static_state(p, n))
    assert d.quantity == "velocity" and d.relative_difference is None
    assert d.full_value > 0 and "gives no velocity" in d.reason
    failed = replace(static, state=State.FAILED, length=math.nan, message="no convergence")
    d = difference_from_full("metamodel", static, lambda name: failed)
    assert d.relative_difference is None and d.full_state == "failed"
    assert d.reason == "the full model's solve failed: no convergence"
    assert d.to_dict()["not_compared_because"] == d.reason
    assert difference_from_full("full", static, lambda name: pytest.fail("solved")) is None


def test_difference_from_full_of_a_threshold_is_that_of_q_s():
    from neurogel.routes import difference_from_full

    p = PAPER_DEFAULTS.replace(eps=1.0)
    meta, full = get_route("metamodel").threshold(p), get_route("full").threshold(p)
    d = difference_from_full("metamodel", meta, lambda name: get_route(name).threshold(p))
    assert d.quantity == "Q_s" and d.full_state is None and "full_model_state" not in d.to_dict()
    assert d.relative_difference == pytest.approx((meta.Q_s - full.Q_s) / full.Q_s, rel=1e-12)
    assert "relative difference" in d.describe()
