"""Model layer of the explorer against the library computed directly."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from neurogel.analytic import metamodel
from neurogel.analytic.neurite import NeuriteState, neurite_state_metamodel
from neurogel.explorer.controls import GROWTH_CONE, TIP_FORCE, default_physical
from neurogel.explorer.model import ROUTES, Inputs, evaluate, towed_state
from neurogel.neurite.whole import solve_neurite_full
from neurogel.parameters import Dimensionless
from neurogel.physical import PAPER_PHYSICAL, PhysicalParameters
from neurogel.results import State
from neurogel.routes import DEFAULT_ROUTE, get_route
from neurogel.treatments import apply_treatments, treat

META = "metamodel"


def test_the_full_model_is_the_default_and_the_meta_model_is_asked_for_by_name():
    assert ROUTES == (DEFAULT_ROUTE, META) and Inputs().route == DEFAULT_ROUTE == "full"
    ev = evaluate(Inputs())
    assert ev.ok and ev.message == "" and ev.warnings == () and ev.route == "full"
    assert ev.state == solve_neurite_full(PAPER_PHYSICAL.to_dimensionless()).state
    assert ev.comparison is None  # the full model is not compared with itself
    meta = evaluate(Inputs(route=META))
    assert meta.route == META
    assert meta.state == neurite_state_metamodel(PAPER_PHYSICAL.to_dimensionless())


def test_an_approximation_carries_its_relative_difference_from_the_full_model():
    meta = evaluate(Inputs(route=META))
    full = evaluate(Inputs())
    c = meta.comparison
    assert c is not None and c.route == META and c.full_state == "static"
    assert c.quantity == "length"  # both static at Table I: the static length decides
    assert (c.value, c.full_value) == (meta.state.length, full.state.length)
    assert c.relative_difference == pytest.approx(meta.state.length / full.state.length - 1.0,
                                                  rel=1e-14)


def test_the_issue_point_towed_full_model_velocity_and_the_meta_model_difference():
    """Tip force 15 pN, blebbistatin 1, E tau 5 MPa s: the full route's point evaluator
    (``neurogel velocity --Q 0.06366 --eps 2e-4 --Qc 0.03`` gives 0.80 um/h), and the
    meta-model's 16.11 um/h a relative difference of about +19 from it."""
    inputs = Inputs(load=TIP_FORCE, force_pN=15.0, doses={"blebbistatin": 1.0},
                    physical={**default_physical(), "E_tau": 5e6})
    ev = evaluate(inputs)
    assert ev.ok and ev.route == "full" and ev.state.state is State.MOTILE
    p = ev.params
    assert (p.Q, p.eps, p.Qc) == pytest.approx((0.06366, 2e-4, 0.03), rel=1e-3)
    route = get_route("full", "point")
    expected = route.point(p, route.threshold(p))
    assert ev.state.velocity == expected.velocity
    assert ev.quantities("physical")["velocity"][0] == pytest.approx(0.80, abs=0.005)
    meta = evaluate(inputs.with_changes(route=META))
    v_meta = meta.quantities("physical")["velocity"][0]
    assert v_meta == pytest.approx(16.11, abs=0.005)
    c = meta.comparison
    assert c.quantity == "velocity" and c.full_value == ev.state.velocity
    assert c.relative_difference == pytest.approx(meta.state.velocity / ev.state.velocity - 1,
                                                  rel=1e-12)


def test_an_undecided_state_is_an_answer_with_its_reason(monkeypatch):
    """Near a threshold the full model does not decide: the evaluation keeps the state
    ``undecided`` and its reason, without a length or velocity."""
    from neurogel.explorer import model

    def near(p, load, route="full"):
        return NeuriteState(State.UNDECIDED, math.nan, math.nan, p.Qmu, 0.05, p.Q_gc,
                            math.nan, route, "Q_gc is within the solver's accuracy of Q_s")

    monkeypatch.setattr(model, "state_of", near)
    ev = evaluate(Inputs())
    assert ev.ok and ev.state.state is State.UNDECIDED
    assert ev.state.message == "Q_gc is within the solver's accuracy of Q_s"
    assert math.isnan(ev.quantities("physical")["velocity"][0])


def test_unknown_route_is_refused_naming_the_valid_ones():
    ev = evaluate(Inputs(route="eps0"))
    assert not ev.ok and "eps0" in ev.message and "['full', 'metamodel']" in ev.message


@pytest.mark.parametrize(("drug", "dose"), [("blebbistatin", 0.8), ("nocodazole", 0.6),
                                            ("taxol", 0.9), ("cytochalasin", 0.3)])
def test_treated_state_and_physical_velocity(drug, dose):
    ev = evaluate(Inputs(doses={drug: dose, "trypsin": 0.0}, route=META))
    p = treat(PAPER_PHYSICAL.to_dimensionless(), drug, dose)
    expected = neurite_state_metamodel(p)
    assert ev.state == expected
    q = ev.quantities("physical")
    s = PAPER_PHYSICAL.scales
    assert q["velocity"] == (pytest.approx(expected.velocity * s.velocity.magnitude,
                                           rel=1e-13), "µm/h")
    assert q["Q_gc"][0] == pytest.approx(s.force(expected.Q_gc).magnitude, rel=1e-13)
    assert ev.quantities("dimensionless")["length"] == (expected.length, "")


def test_doses_apply_in_sequence_like_apply_treatments():
    doses = {"latrunculin": 0.4, "nocodazole": 0.7, "taxol": 0.2}
    ev = evaluate(Inputs(doses=doses))
    assert ev.params == apply_treatments(PAPER_PHYSICAL.to_dimensionless(), doses.items())


@pytest.mark.parametrize("route", ROUTES)
@pytest.mark.parametrize("force", [2.0, 10.0, 30.0])
def test_towing_uses_the_force_in_pN_and_the_route(force, route):
    ev = evaluate(Inputs(load=TIP_FORCE, force_pN=force, route=route))
    Q = PAPER_PHYSICAL.scales.load_from_force_pN(force)
    p = PAPER_PHYSICAL.to_dimensionless().replace(Q=Q)
    assert ev.state == towed_state(p, route)
    assert ev.loads()["Q_applied"] == pytest.approx(Q, rel=1e-14)
    assert ev.quantities("physical")["Q_applied"][0] == pytest.approx(force, rel=1e-12)


def test_towed_state_follows_the_meta_model_laws():
    base = Dimensionless()
    Q_s = metamodel.threshold(base)
    collapse = towed_state(base.replace(Q=base.Qmu - 0.01), META)
    static = towed_state(base.replace(Q=0.5 * (base.Qmu + Q_s)), META)
    motile = towed_state(base.replace(Q=Q_s + 0.02), META)
    assert (collapse.state, collapse.length, collapse.velocity) == (State.COLLAPSE, 0.0, 0.0)
    assert static.state is State.STATIC
    assert static.length == metamodel.static_length(base.replace(Q=0.5 * (base.Qmu + Q_s)))
    assert motile.state is State.MOTILE and math.isinf(motile.length)
    assert motile.velocity == pytest.approx(0.02 * metamodel.axoplasm_slope(base), rel=1e-12)


@settings(max_examples=25, deadline=None)
@given(shift=st.floats(-0.05, 0.05), Q=st.floats(-0.02, 0.1))
def test_towed_state_is_shift_invariant(shift, Q):
    p = Dimensionless(Q=Q)
    q = p.replace(Q=Q + shift, Qc=p.Qc + shift, Qmu=p.Qmu + shift)
    a, b = towed_state(p, META), towed_state(q, META)
    assert a.state is b.state
    assert b.velocity == pytest.approx(a.velocity, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize(("inputs", "words"), [
    (Inputs(doses={"blebbistatin": 1.5}), ["blebbistatin", "1.5", "[0, 1]"]),
    (Inputs(doses={"aspirin": 0.5}), ["unknown drug", "aspirin", "valid drugs"]),
    (Inputs(physical={**default_physical(), "w": 1.2}), ["'w'", "(0, 1)"]),
    (Inputs(physical={**default_physical(), "E": -3.0}), ["'E'", "> 0"]),
    (Inputs(load="pulling"), ["load", "growth cone", "tip force"]),
    (Inputs(load=TIP_FORCE, force_pN=math.nan), ["tip force", "finite"]),
])
def test_invalid_inputs_give_a_message_and_no_state(inputs, words):
    ev = evaluate(inputs)
    assert not ev.ok and ev.state is None and ev.params is None
    assert all(w in ev.message for w in words), ev.message
    assert ev.loads() == {} and ev.quantities("physical") == {}


def test_values_outside_table_i_are_computed_with_a_warning():
    ev = evaluate(Inputs(physical={**default_physical(), "E": 600.0}, route=META))
    assert ev.ok and any(w.startswith("E:") and "Table I" in w for w in ev.warnings)
    expected = neurite_state_metamodel(PhysicalParameters(E="600 Pa").to_dimensionless())
    assert ev.state == expected


def test_with_changes_merges_and_rejects_unknown_fields():
    base = Inputs(doses={"BDM": 0.2})
    new = base.with_changes(doses={"taxol": 0.1}, physical={"E": 250.0}, load=GROWTH_CONE)
    assert new.doses == {"BDM": 0.2, "taxol": 0.1} and new.physical["E"] == 250.0
    assert new.physical["eta"] == base.physical["eta"]
    with pytest.raises(ValueError, match="unknown input"):
        base.with_changes(colour="red")


def test_unknown_view_is_rejected():
    with pytest.raises(ValueError, match="view"):
        evaluate(Inputs()).quantities("imperial")


def test_a_failed_solve_is_no_answer_with_its_reason(monkeypatch):
    """Where the route's solver fails the evaluation has no state and says why; it is not
    taken for invalid input."""
    from neurogel.explorer import model

    def failing(p, load, route="full"):
        return NeuriteState(State.FAILED, math.nan, math.nan, p.Qmu, math.nan, p.Q_gc, p.Q,
                            route, "stalling threshold: no sign change")

    monkeypatch.setattr(model, "state_of", failing)
    ev = evaluate(Inputs())
    assert not ev.ok and ev.solver_failed and ev.state is None
    assert ev.message == ("The full model could not be solved for these parameters: "
                          "stalling threshold: no sign change")
    assert not evaluate(Inputs(doses={"taxol": 2.0})).solver_failed
