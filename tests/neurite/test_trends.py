"""Experimental trend checks: the outcome of every check, the predicates, the dose scans and
the labelled reference points."""

from __future__ import annotations

import pytest

from neurogel.analytic import metamodel
from neurogel.neurite.trends import (
    DOSES,
    TRENDS,
    _Check,
    motile_reference,
    reference_points,
    run_trend,
    run_trends,
)
from neurogel.neurite.whole import neurite_state
from neurogel.parameters import PAPER_DEFAULTS, ParameterError
from neurogel.results import State

#: Verdicts of the meta-model with the dose table, (paper defaults, motile reference).
EXPECTED = {
    "nocodazole": ("reproduced", "not reproduced"),
    "nocodazole+latrunculin": ("not reproduced", "vacuous"),
    "nocodazole+BDM": ("not reproduced", "vacuous"),
    "nocodazole low+latrunculin": ("not reproduced", "vacuous"),
    "nocodazole low+BDM": ("not reproduced", "vacuous"),
    "blebbistatin": ("reproduced", "reproduced"),
    "blebbistatin+nocodazole": ("reproduced", "not reproduced"),
    "blebbistatin+cytochalasin": ("reproduced", "not reproduced"),
    "cytochalasin low": ("vacuous", "reproduced"),
    "cytochalasin high": ("reproduced", "reproduced"),
    "taxol high": ("vacuous", "negligible"),
    "taxol low": ("reproduced", "reproduced"),
    "epothilone B": ("reproduced", "reproduced"),
    "trypsin": ("reproduced", "not reproduced"),
    "blebbistatin on laminin": ("vacuous", "not reproduced"),
    "cytochalasin vs adhesion": ("vacuous", "reproduced"),
}


@pytest.fixture(scope="module")
def results():
    return {(r.key, r.reference): r for r in run_trends(scan=False)}


def test_every_check_has_an_expected_verdict():
    assert {c.key for c in TRENDS} == set(EXPECTED)


@pytest.mark.parametrize("key", sorted(EXPECTED))
def test_verdicts_at_both_reference_points(results, key):
    refs = list(reference_points())
    for ref, verdict in zip(refs, EXPECTED[key], strict=True):
        r = results[(key, ref)]
        assert r.verdict == verdict, r.report()
        text = r.report()
        assert f"[{verdict}]" in text and ref in text and r.explanation in text
        assert all(o.label in text for o in r.outcomes)


def test_the_paper_defaults_are_static_and_the_reference_moves_at_10um_per_h():
    refs = reference_points()
    default, motile = refs["paper defaults"], refs["motile reference (10 um/h)"]
    assert neurite_state(default).state is State.STATIC
    st = neurite_state(motile)
    assert st.state is State.MOTILE
    assert st.velocity * 482.99068 == pytest.approx(10.0, rel=1e-6)
    assert motile.replace(Qmu=PAPER_DEFAULTS.Qmu) == PAPER_DEFAULTS


def test_outcome_units_and_states(results):
    r = results[("blebbistatin", "paper defaults")]
    before, after = r.outcomes
    assert before.state.state is State.STATIC and after.state.state is State.MOTILE
    assert before.length_um == pytest.approx(before.state.length * 0.4472135955, rel=1e-9)
    assert after.velocity_um_per_h > 0 and "um/h" in after.summary()
    d = r.to_dict()
    assert d["outcomes"][1]["state"] == "motile" and d["dose"] == DOSES["blebbistatin"]


def test_nocodazole_collapse_cannot_be_rescued_by_lowering_qc(results):
    r = results[("nocodazole+BDM", "paper defaults")]
    assert [o.state.state for o in r.outcomes] == [State.COLLAPSE, State.COLLAPSE]
    assert "Q_c does not enter" in r.explanation


def test_blebbistatin_scan_starts_at_the_analytic_threshold_dose():
    """Motility starts where Q_s(Qc) = Q_gc: Qc* = ((1 + f) Q_gc - Qmu)/f."""
    p = PAPER_DEFAULTS
    f = metamodel.f_eff(p)
    qc_star = ((1 + f) * p.Q_gc - p.Qmu) / f
    dose_star = (1 - qc_star / p.Qc) / 0.9
    check = next(c for c in TRENDS if c.key == "blebbistatin")
    r = run_trend(check, "paper defaults", p)
    first = float(r.holds_for.strip("[]").split(",")[0])
    assert first - 0.05 < dose_star < first
    assert r.holds_for.endswith("1.00]")


def test_coupled_co_treatment_follows_the_tested_dose():
    check = next(c for c in TRENDS if c.key == "blebbistatin on laminin")
    r = run_trend(check, "motile reference", motile_reference(), scan=True)
    assert not r.holds_for.startswith("[0.00")  # at dose 0 no adhesion is lost either


def test_vacuous_velocity_claims_from_static_states():
    slow = run_trends(scan=False, keys=["cytochalasin low"],
                      references={"paper defaults": PAPER_DEFAULTS})[0]
    assert slow.verdict == "vacuous" and "cannot slow" in slow.explanation
    fast = _Check("probe", "a stall that should speed up", "nocodazole low", "faster")
    r = run_trend(fast, "paper defaults", PAPER_DEFAULTS, scan=False)
    assert r.verdict == "vacuous" and "static before and after" in r.explanation


def test_invalid_keys_and_method():
    with pytest.raises(ParameterError, match="unknown trend"):
        run_trends(keys=["coffee"])
    with pytest.raises(ParameterError, match="unknown route .*valid routes are"):
        run_trend(TRENDS[0], "x", PAPER_DEFAULTS, method="guess")
    with pytest.raises(ParameterError, match="velocity_um_per_h"):
        motile_reference(velocity_um_per_h=-1.0)


@pytest.mark.slow
def test_full_model_motile_reference_moves_at_10um_per_h():
    pytest.importorskip("neurogel.axoplasm.steady")
    refs = reference_points("full")
    (label, p), = ((k, v) for k, v in refs.items() if "motile" in k)
    assert "full model" in label
    v = neurite_state(p, "full").velocity * 482.99068
    assert v == pytest.approx(10.0, rel=1e-5)
    assert p.Qmu < motile_reference().Qmu  # the full model is slower at eps = 1e-3


def test_towing_trend_at_both_references():
    from neurogel.neurite.towing import thresholds

    results = run_trends(scan=False, keys=["towing"])
    assert [r.verdict for r in results] == ["reproduced", "reproduced"]
    r = results[0]
    states = [o.state.state for o in r.outcomes]
    assert states == [State.COLLAPSE, State.STATIC, State.STATIC, State.MOTILE]
    t = thresholds(PAPER_DEFAULTS)
    assert f"F_mu = {t.F_mu_pN:.3g} pN" in r.explanation and "at dose" not in r.report()
    assert r.to_dict()["outcomes"][3]["velocity_um_per_h"] > 0
