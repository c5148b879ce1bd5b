"""Model layer of the explorer against the library computed directly."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from neurogel.analytic import metamodel
from neurogel.analytic.neurite import neurite_state_metamodel
from neurogel.explorer.controls import GROWTH_CONE, TIP_FORCE, default_physical
from neurogel.explorer.model import Inputs, evaluate, towed_state
from neurogel.parameters import Dimensionless
from neurogel.physical import PAPER_PHYSICAL, PhysicalParameters
from neurogel.results import State
from neurogel.treatments import apply_treatments, treat


def test_default_point_is_the_library_state():
    ev = evaluate(Inputs())
    assert ev.ok and ev.message == "" and ev.warnings == ()
    assert ev.state == neurite_state_metamodel(PAPER_PHYSICAL.to_dimensionless())


@pytest.mark.parametrize(("drug", "dose"), [("blebbistatin", 0.8), ("nocodazole", 0.6),
                                            ("taxol", 0.9), ("cytochalasin", 0.3)])
def test_treated_state_and_physical_velocity(drug, dose):
    ev = evaluate(Inputs(doses={drug: dose, "trypsin": 0.0}))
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


@pytest.mark.parametrize("force", [2.0, 10.0, 30.0])
def test_towing_uses_the_force_in_pN_and_the_meta_model(force):
    ev = evaluate(Inputs(load=TIP_FORCE, force_pN=force))
    Q = PAPER_PHYSICAL.scales.load_from_force_pN(force)
    p = PAPER_PHYSICAL.to_dimensionless().replace(Q=Q)
    assert ev.state == towed_state(p)
    assert ev.loads()["Q_applied"] == pytest.approx(Q, rel=1e-14)
    assert ev.quantities("physical")["Q_applied"][0] == pytest.approx(force, rel=1e-12)


def test_towed_state_follows_the_meta_model_laws():
    base = Dimensionless()
    Q_s = metamodel.threshold(base)
    collapse = towed_state(base.replace(Q=base.Qmu - 0.01))
    static = towed_state(base.replace(Q=0.5 * (base.Qmu + Q_s)))
    motile = towed_state(base.replace(Q=Q_s + 0.02))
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
    a, b = towed_state(p), towed_state(q)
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
    ev = evaluate(Inputs(physical={**default_physical(), "E": 600.0}))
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
