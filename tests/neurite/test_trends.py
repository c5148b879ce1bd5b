"""Experimental trend checks by the one verdict rule: every check's verdict on both routes at
both reference points, the rule's parts (starting state, dose range, located changes), and the
comparison of the routes per claim."""

from __future__ import annotations

import math

import pytest

from neurogel.analytic import metamodel
from neurogel.neurite.trends import (
    DOSE_RANGES,
    TRENDS,
    VERDICTS,
    _Check,
    compare_routes_on_claims,
    motile_reference,
    reference_points,
    run_trend,
    run_trends,
    towing_trend,
    verdict_counts,
)
from neurogel.neurite.whole import neurite_state
from neurogel.parameters import PAPER_DEFAULTS, ParameterError
from neurogel.results import State
from neurogel.treatments import REGIME_SWITCH

R, N, T = "reproduced", "not reproduced", "not testable here"

#: Verdicts (paper defaults, motile reference); the full model and the meta-model agree.
EXPECTED = {
    "towing": (R, R),
    "nocodazole": (R, R),
    "nocodazole+latrunculin": (N, N),
    "nocodazole+BDM": (N, R),
    "blebbistatin": (R, T),
    "blebbistatin+nocodazole": (R, N),
    "blebbistatin+cytochalasin": (R, N),
    "cytochalasin low": (T, R),
    "cytochalasin high": (T, R),
    "taxol high": (T, R),
    "taxol low": (T, R),
    "epothilone B": (R, T),
    "trypsin": (R, R),
    "blebbistatin on laminin": (T, N),
    "cytochalasin vs adhesion": (T, R),
}

N_DOSES = 11


@pytest.fixture(scope="module")
def claims():
    return {(c.key, c.reference): c for c in compare_routes_on_claims(n_doses=N_DOSES)}


def test_every_check_has_an_expected_verdict():
    assert {c.key for c in TRENDS} | {"towing"} == set(EXPECTED)


@pytest.mark.parametrize("key", sorted(EXPECTED))
def test_verdicts_on_both_routes_at_both_references(claims, key):
    for ref, verdict in zip(reference_points(), EXPECTED[key], strict=True):
        c = claims[(key, ref)]
        for r in (c.full, c.metamodel):
            assert r.verdict == verdict, r.report()
            text = r.report()
            assert f"[{verdict}]" in text and ref in text and r.explanation in text
            assert all(o.label in text for o in r.outcomes)
        assert c.agree
        assert c.paper_follows == ("both" if verdict == R else "neither")


def test_reference_points_are_the_same_for_both_routes():
    refs = reference_points()
    default, motile = refs["paper defaults"], refs["motile reference"]
    assert default == PAPER_DEFAULTS
    assert neurite_state(default, "metamodel").state is State.STATIC
    assert neurite_state(default).state is State.STATIC  # the full model, the default
    st = neurite_state(motile, "metamodel")
    assert st.state is State.MOTILE
    assert st.velocity * 482.99068 == pytest.approx(10.0, rel=1e-6)
    assert motile.replace(Qmu=PAPER_DEFAULTS.Qmu) == PAPER_DEFAULTS
    full = neurite_state(motile, "full")
    assert full.state is State.MOTILE and 0 < full.velocity < st.velocity
    assert motile == motile_reference(method="metamodel")


def test_motile_reference_of_the_full_model_moves_at_the_velocity_asked():
    """By default the velocity matched is the full model's; it moves more slowly than the
    meta-model at a given Qmu, so its reference lies at a lower Qmu."""
    ref = motile_reference()
    st = neurite_state(ref)
    assert st.method == "full" and st.state is State.MOTILE
    assert st.velocity * 482.99068 == pytest.approx(10.0, rel=1e-6)
    assert ref.Qmu < motile_reference(method="metamodel").Qmu


def test_wrong_starting_state_is_not_testable(claims):
    r = claims[("cytochalasin low", "paper defaults")].full
    assert r.verdict == T and "starts static" in r.explanation and "motile" in r.explanation
    r = claims[("blebbistatin", "motile reference")].full
    assert r.verdict == T and "starts motile" in r.explanation


def test_initiation_from_an_already_motile_state_is_not_testable():
    probe = _Check("probe", "epothilone B initiates growth", "epothilone B", "motile")
    r = run_trend(probe, "motile reference", reference_points()["motile reference"], n_doses=3)
    assert r.verdict == T


def test_blebbistatin_holds_from_the_analytic_threshold_dose():
    """Motility starts where Q_s(Qc) = Q_gc: Qc* = ((1 + f) Q_gc - Qmu)/f (meta-model)."""
    p = PAPER_DEFAULTS
    f = metamodel.f_eff(p)
    dose_star = (1 - ((1 + f) * p.Q_gc - p.Qmu) / f / p.Qc) / 0.9
    check = next(c for c in TRENDS if c.key == "blebbistatin")
    r = run_trend(check, "paper defaults", p, "metamodel", n_doses=21)
    (first, last), = r.holds_for
    assert first - 0.05 < dose_star < first
    assert last == 1.0
    assert f"static -> motile at dose {dose_star:.4g}" in r.changes


def test_dose_ranges_follow_the_regime():
    check = next(c for c in TRENDS if c.key == "taxol high")
    motile = reference_points()["motile reference"]
    r = run_trend(check, "motile reference", motile, n_doses=3)
    assert r.doses == DOSE_RANGES["high"] and r.doses[0] > REGIME_SWITCH
    low = next(c for c in TRENDS if c.key == "cytochalasin low")
    assert run_trend(low, "motile reference", motile, n_doses=3).doses == (0.0, REGIME_SWITCH)


def test_low_cytochalasin_collapse_is_located_at_its_dose():
    check = next(c for c in TRENDS if c.key == "blebbistatin+cytochalasin")
    r = run_trend(check, "paper defaults", PAPER_DEFAULTS, "full", n_doses=N_DOSES)
    p = PAPER_DEFAULTS
    vp_star = p.Qmu / (p.Q_gc / p.vp)  # Q_gc = Q_mu
    assert f"-> collapse at dose {(1 - vp_star / p.vp) / 0.5 * REGIME_SWITCH:.4g}" in r.changes


def test_nocodazole_collapse_cannot_be_rescued_by_lowering_qc(claims):
    r = claims[("nocodazole+BDM", "paper defaults")].metamodel
    assert [o.state.state for o in r.outcomes] == [State.COLLAPSE, State.COLLAPSE]
    assert "Q_c enters neither" in r.explanation


def test_counts_follow_the_rule(claims):
    full = [c.full for c in claims.values()]
    counts = verdict_counts(full)
    assert set(counts) == set(VERDICTS) and sum(counts.values()) == len(full)
    assert counts[R] == sum(v == R for pair in EXPECTED.values() for v in pair)
    d = full[0].to_dict()
    assert d["method"] == "full" and "verdict" in d


def test_invalid_keys_method_and_doses():
    with pytest.raises(ParameterError, match="unknown trend"):
        run_trends(keys=["coffee"])
    with pytest.raises(ParameterError, match="unknown route .*valid routes are"):
        run_trend(TRENDS[0], "x", PAPER_DEFAULTS, method="guess")
    # an unknown route is refused, never taken for another one, by every entry point
    valid = r"valid routes are \['metamodel', 'full', 'simulation'\]"
    with pytest.raises(ParameterError, match=r"unknown route 'guess'; " + valid):
        run_trends("guess", keys=["towing"])
    with pytest.raises(ParameterError, match="unknown route 'guess'"):
        towing_trend("x", PAPER_DEFAULTS, "guess")
    with pytest.raises(ParameterError, match=r"route 'eps0' has no neurite evaluator; " + valid):
        run_trends("eps0", keys=["towing"])
    with pytest.raises(ParameterError, match=r"valid methods are \['full', 'metamodel'\]"):
        motile_reference(method="simulation")
    with pytest.raises(ParameterError, match="n_doses"):
        run_trend(TRENDS[0], "x", PAPER_DEFAULTS, n_doses=1)
    with pytest.raises(ParameterError, match="velocity_um_per_h"):
        motile_reference(velocity_um_per_h=-1.0)


def test_towing_trend_at_both_references():
    from neurogel.neurite.towing import thresholds

    results = run_trends(keys=["towing"])
    assert [r.verdict for r in results] == [R, R]
    assert {r.method for r in results} == {"full"} and results[0].to_dict()["route"] == "full"
    r = results[0]
    states = [o.state.state for o in r.outcomes]
    assert states == [State.COLLAPSE, State.STATIC, State.STATIC, State.MOTILE]
    t = thresholds(PAPER_DEFAULTS)
    assert f"F_mu = {t.F_mu_pN:.3g} pN" in r.explanation and "over doses" not in r.report()
    assert r.to_dict()["outcomes"][3]["velocity_um_per_h"] > 0


def test_a_substrate_scales_the_adhesion_zeta_c():
    """The strongly adhesive substrate doubles zeta_c: a = zeta_c/zeta_mu doubles and
    L/(2 l_c) = (L/2) sqrt(zeta_c/eta) grows by sqrt(2); the untreated state there is the
    state of those groups."""
    ref = motile_reference()
    r = run_trend(next(c for c in TRENDS if c.key == "cytochalasin vs adhesion"),
                  "motile reference", ref, "metamodel", n_doses=3)
    strong = next(o for o in r.outcomes if o.label == "untreated on strongly adhesive")
    by_hand = ref.replace(a=2 * ref.a, gc_length_ratio=math.sqrt(2) * ref.gc_length_ratio)
    expected = neurite_state(by_hand, "metamodel")
    assert strong.state.state is expected.state is State.MOTILE
    assert strong.state.velocity == pytest.approx(expected.velocity, rel=1e-12)
