"""Drug treatments of Table II: validation, directions, regimes and composition."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from neurogel.parameters import PAPER_DEFAULTS, PAPER_TEXT, Dimensionless, ParameterError
from neurogel.treatments import (
    DRUGS,
    REGIME_SWITCH,
    Effect,
    Treatment,
    apply_treatments,
    describe_drug,
    drug_names,
    treat,
)

#: Table II: the groups each drug changes and the direction (+1 up, -1 down).  Trypsin lowers
#: the adhesion zeta_c, so a = zeta_c/zeta_mu and L/(2 l_c) = (L/2) sqrt(zeta_c/eta) both fall.
TABLE_II = {
    "blebbistatin": {"Qc": -1},
    "BDM": {"Qc": -1},
    "latrunculin": {"vp": -1, "Qc": -1},
    "nocodazole": {"Qmu": +1},
    "epothilone B": {"Qmu": -1},
    "trypsin": {"a": -1, "gc_length_ratio": -1},
}
REGIMES = {  # (drug, regime) -> changed parameters and directions
    ("cytochalasin", "low"): {"vp": -1},
    ("cytochalasin", "high"): {"vp": -1, "Qc": -1},
    ("taxol", "low"): {"Qmu": -1},
    ("taxol", "high"): {"eps": -1},
}


def _changes(p: Dimensionless, q: Dimensionless) -> dict[str, int]:
    return {k: int(math.copysign(1, getattr(q, k) - getattr(p, k)))
            for k in p.names() if getattr(q, k) != getattr(p, k)}


def test_registry_holds_every_drug_of_table_ii():
    assert set(drug_names()) == set(TABLE_II) | {"cytochalasin", "taxol"}
    assert set(DRUGS) == set(drug_names())


@pytest.mark.parametrize("drug", sorted(TABLE_II))
@pytest.mark.parametrize("dose", [0.1, 0.5, 1.0])
def test_direction_of_every_parameter_change(drug, dose):
    assert _changes(PAPER_DEFAULTS, treat(PAPER_DEFAULTS, drug, dose)) == TABLE_II[drug]


@pytest.mark.parametrize(("drug", "regime"), sorted(REGIMES))
def test_concentration_dependent_regimes(drug, regime):
    dose = 0.4 if regime == "low" else 0.9
    t = Treatment(drug, dose)
    assert t.regime == regime
    assert _changes(PAPER_DEFAULTS, t.apply(PAPER_DEFAULTS)) == REGIMES[(drug, regime)]
    assert f"({regime})" in t.label()


def test_regime_switch_and_saturation():
    assert Treatment("taxol", REGIME_SWITCH).regime == "low"
    assert Treatment("taxol", REGIME_SWITCH + 1e-9).regime == "high"
    # cytochalasin's v_p effect is saturated in the high regime; Q_c falls from the switch on
    hi = treat(PAPER_DEFAULTS, "cytochalasin", 1.0)
    at_switch = treat(PAPER_DEFAULTS, "cytochalasin", REGIME_SWITCH)
    assert hi.vp == pytest.approx(0.5 * PAPER_DEFAULTS.vp) == at_switch.vp
    assert at_switch.Qc == PAPER_DEFAULTS.Qc and hi.Qc == pytest.approx(0.1 * PAPER_DEFAULTS.Qc)
    assert treat(PAPER_DEFAULTS, "taxol", 1.0).eps == pytest.approx(PAPER_DEFAULTS.eps / 100)


def test_the_low_dose_effect_acts_at_the_switch_dose_itself():
    """Dose 0.5 belongs to the low regime (``dose <= REGIME_SWITCH``) and gets the low-dose
    effect in full: taxol's sigma_mu shift of -0.03 E (Qmu - 0.03), not the high-dose eps."""
    p = PAPER_DEFAULTS
    at_switch = treat(p, "taxol", REGIME_SWITCH)
    assert at_switch.Qmu == pytest.approx(p.Qmu - 0.03, abs=1e-15)
    assert at_switch.eps == p.eps
    above = treat(p, "taxol", np.nextafter(REGIME_SWITCH, 1.0))
    assert above.Qmu == p.Qmu and above.eps == pytest.approx(p.eps, rel=1e-12)


@pytest.mark.parametrize("dose,factor", [(0.625, 10 ** -0.5), (0.75, 0.1), (0.875, 10 ** -1.5),
                                         (1.0, 0.01)])
def test_a_decade_effect_is_geometric_in_the_dose(dose, factor):
    """Taxol's high-dose E_tau x 10**(2 f), f = (dose - 0.5)/0.5: eps = eta/(E tau) falls by a
    decade per quarter dose; a linear law with the same end points would give x 1/50.5 at 0.75."""
    assert treat(PAPER_DEFAULTS, "taxol", dose).eps == pytest.approx(
        PAPER_DEFAULTS.eps * factor, rel=1e-12)


def test_documented_maximal_effects():
    p = PAPER_TEXT
    assert treat(p, "blebbistatin", 1).Qc == pytest.approx(0.03)
    assert treat(p, "nocodazole", 1).Qmu == pytest.approx(0.08)
    assert treat(p, "epothilone B", 1).Qmu == pytest.approx(-0.02)
    assert treat(p, "trypsin", 1).a == pytest.approx(0.01)
    assert treat(p, "trypsin", 1).gc_length_ratio == math.inf  # L >> 2 l_c stays so
    lat = treat(p, "latrunculin", 1)
    assert (lat.vp, lat.Qc) == pytest.approx((0.07, 0.03))


@pytest.mark.parametrize("drug", drug_names())
def test_zero_dose_is_identity(drug):
    assert treat(PAPER_DEFAULTS, drug, 0.0) == PAPER_DEFAULTS


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(sorted(TABLE_II)), st.floats(0, 1), st.floats(0, 1))
def test_effect_grows_with_dose(drug, d1, d2):
    lo, hi = sorted((d1, d2))
    p_lo, p_hi = treat(PAPER_DEFAULTS, drug, lo), treat(PAPER_DEFAULTS, drug, hi)
    for name, sign in TABLE_II[drug].items():
        assert sign * (getattr(p_hi, name) - getattr(p_lo, name)) >= 0


def test_sequence_equals_nested_application_and_accepts_tuples():
    p = PAPER_DEFAULTS
    seq = [Treatment("nocodazole", 0.3), ("BDM", 0.7), Treatment("trypsin", 0.2)]
    manual = treat(treat(treat(p, "nocodazole", 0.3), "BDM", 0.7), "trypsin", 0.2)
    assert apply_treatments(p, seq) == manual
    assert apply_treatments(p, Treatment("BDM", 0.5)) == treat(p, "BDM", 0.5)
    assert apply_treatments(p, []) == p


def test_same_parameter_effects_compose_multiplicatively():
    twice = apply_treatments(PAPER_DEFAULTS, [("blebbistatin", 0.5), ("BDM", 0.5)])
    assert twice.Qc == pytest.approx(PAPER_DEFAULTS.Qc * 0.55 ** 2)


def test_names_are_case_insensitive_and_normalised():
    assert Treatment("Blebbistatin", 0.2).drug == "blebbistatin"
    assert Treatment("bdm", 0.2).drug == "BDM"
    assert Treatment("epothilone", 0.2).drug == "epothilone B"
    assert Treatment("epothilone_b", 0.2).drug == "epothilone B"


@pytest.mark.parametrize("name", ["aspirin", "", "taxo"])
def test_unknown_drug_lists_valid_names(name):
    with pytest.raises(ParameterError, match="unknown drug") as exc:
        Treatment(name, 0.5)
    assert "blebbistatin" in str(exc.value) and "trypsin" in str(exc.value)


@pytest.mark.parametrize("dose", [-0.1, 1.01, math.nan, math.inf, "x", True])
def test_dose_out_of_range_is_rejected(dose):
    with pytest.raises(ParameterError, match="dose"):
        Treatment("taxol", dose)


def test_invalid_sequence_applies_nothing():
    with pytest.raises(ParameterError):
        apply_treatments(PAPER_DEFAULTS, [("BDM", 0.5), ("BDM", 2.0)])


def test_effect_validation():
    for group_or_load in ("Qc", "a", "Q", "diameter"):  # a drug acts on a material parameter
        with pytest.raises(ParameterError, match="physical parameter"):
            Effect(group_or_load, "scale", 0.5)
    with pytest.raises(ParameterError, match="kind"):
        Effect("chi_cbar", "square", 0.5)
    with pytest.raises(ParameterError, match="size"):
        Effect("chi_cbar", "scale", 1.5)
    with pytest.raises(ParameterError, match="stress"):
        Effect("zeta_c", "shift", 0.5)
    with pytest.raises(ParameterError, match="window"):
        Effect("chi_cbar", "scale", 0.5, (0.6, 0.4))
    with pytest.raises(ParameterError, match="regime"):
        Effect("chi_cbar", "scale", 0.5, only="medium")


def test_descriptions_document_the_effects():
    text = describe_drug("cytochalasin")
    assert "v_p x (1 - 0.5 f)" in text and "chi_cbar x (1 - 0.9 f)" in text
    assert "low concentration" in text and "moves vp" in text and "moves Qc" in text
    assert "sigma_mu + 0.05 E f" in describe_drug("nocodazole")
    assert "E_tau x 10^(2 f)" in describe_drug("taxol")
    assert "zeta_c x (1 - 0.9 f)" in describe_drug("trypsin")
    assert "moves a, gc_length_ratio" in describe_drug("trypsin")
