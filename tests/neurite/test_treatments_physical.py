"""Drugs act on the physical parameters of Table I and every group follows by Eq. (15).

The expectations are computed here by hand from the Table I values (eta = 1e3 Pa s,
E = 300 Pa, zeta_c = 5e14 and zeta_mu = 5e15 Pa s m^-2, v_p = 2e-8 m/s, L = 15 um, sigma_mu =
9 Pa), not by the package's map.
"""

from __future__ import annotations

import math

import pytest

from neurogel.parameters import PAPER_DEFAULTS, Dimensionless
from neurogel.physical import PAPER_PHYSICAL, PhysicalParameters
from neurogel.table_i import depends_on, dimensionless_groups, si_from_groups
from neurogel.treatments import DRUGS, TREATED_GROUPS, apply_treatments, scaled, treat

ETA, E, ZETA_C, ZETA_MU, V_P, L, SIGMA_MU = 1e3, 300.0, 5e14, 5e15, 2e-8, 15e-6, 9.0
DOSES = (0.1, 0.3, 0.5, 0.5 + 1e-9, 0.8, 1.0)
#: A physical set away from Table I's typical values, to show the groups do not depend on it.
OTHER = PhysicalParameters(eta="2e3 Pa*s", E="250 Pa", E_tau="2e6 Pa*s", zeta_c="3e14 Pa*s/m**2",
                           zeta_mu="4e15 Pa*s/m**2", chi_cbar="60 Pa", v_p="1.5e-8 m/s",
                           L="12 um", sigma_mu="5 Pa")


def _same_groups(p: Dimensionless, q: Dimensionless) -> None:
    for name in Dimensionless.names():
        assert getattr(p, name) == pytest.approx(getattr(q, name), rel=1e-14, abs=1e-16), name


def _l_over_2lc(zeta_c: float) -> float:
    """L / (2 l_c) with l_c = sqrt(eta/zeta_c), at Table I's eta and L."""
    return L / (2.0 * math.sqrt(ETA / zeta_c))


@pytest.mark.parametrize("drug", sorted(DRUGS))
@pytest.mark.parametrize("dose", DOSES)
def test_every_group_is_the_map_of_the_treated_physical_set(drug, dose):
    """The treated groups equal Eq. (15) of the treated physical set (pint route of
    PhysicalParameters), at Table I and at another physical set."""
    for phys in (PAPER_PHYSICAL, OTHER):
        treated = treat(phys, drug, dose)
        assert isinstance(treated, PhysicalParameters)
        _same_groups(treat(phys.to_dimensionless(), drug, dose), treated.to_dimensionless())
        changed = {k for k, v in treated.si().items() if v != phys.si()[k]}
        assert changed <= {e.parameter for e in DRUGS[drug].effects}


def test_combinations_follow_the_treated_physical_set():
    regimen = [("nocodazole", 0.4), ("trypsin", 0.7), ("taxol", 0.9), ("latrunculin", 0.3)]
    _same_groups(apply_treatments(PAPER_DEFAULTS, regimen),
                 apply_treatments(PAPER_PHYSICAL, regimen).to_dimensionless())


@pytest.mark.parametrize("dose", DOSES)
def test_trypsin_l_over_2lc_scales_with_sqrt_zeta_c(dose):
    """Trypsin: zeta_c -> zeta_c (1 - 0.9 d), so a = zeta_c/zeta_mu falls linearly and
    L/(2 l_c) = (L/2) sqrt(zeta_c/eta) with the square root of the same factor."""
    s = 1.0 - 0.9 * dose
    q = treat(PAPER_DEFAULTS, "trypsin", dose)
    assert q.a == pytest.approx(ZETA_C * s / ZETA_MU, rel=1e-14)
    assert q.gc_length_ratio == pytest.approx(_l_over_2lc(ZETA_C * s), rel=1e-14)
    assert q.gc_length_ratio / PAPER_DEFAULTS.gc_length_ratio == pytest.approx(math.sqrt(s),
                                                                               rel=1e-14)
    for name in ("w", "eps", "Q", "Qc", "Qmu", "vp"):  # zeta_c enters none of them
        assert getattr(q, name) == getattr(PAPER_DEFAULTS, name)


def test_trypsin_lowers_q_gc_at_a_001_by_the_finite_growth_cone():
    """At full trypsin (a = 0.01) Q_gc = sqrt(a) vp tanh(L/(2 l_c)) with L/(2 l_c) = 5.303
    sqrt(0.1) = 1.677: tanh = 0.932, about 7 % below the Q_gc of an unchanged L/(2 l_c)."""
    vp = V_P * math.sqrt(ETA * ZETA_MU) / E
    ratio = _l_over_2lc(0.1 * ZETA_C)
    q = treat(PAPER_DEFAULTS, "trypsin", 1.0)
    assert ratio == pytest.approx(1.677, abs=1e-3)
    assert q.Q_gc == pytest.approx(math.sqrt(0.01) * vp * math.tanh(ratio), rel=1e-13)
    fixed = math.sqrt(0.01) * vp * math.tanh(_l_over_2lc(ZETA_C))
    assert 1.0 - q.Q_gc / fixed == pytest.approx(0.0677, abs=5e-4)


def test_stress_shifts_are_in_units_of_e_and_eps_follows_e_tau():
    """Nocodazole: sigma_mu + 0.05 E, so Qmu = sigma_mu/E rises by 0.05 at any E; taxol
    (high): E_tau x 100, so eps = eta/E_tau falls by two decades."""
    ph = treat(OTHER, "nocodazole", 1.0)
    assert ph.sigma_mu.magnitude == pytest.approx(5.0 + 0.05 * 250.0, rel=1e-14)
    assert ph.to_dimensionless().Qmu == pytest.approx(5.0 / 250.0 + 0.05, rel=1e-14)
    hi = treat(PAPER_PHYSICAL, "taxol", 1.0)
    assert hi.E_tau.magnitude == pytest.approx(1e8, rel=1e-14)
    assert hi.to_dimensionless().eps == pytest.approx(ETA / 1e8, rel=1e-14)


def test_untreated_and_zero_dose_are_exact():
    for drug in DRUGS:
        assert treat(PAPER_PHYSICAL, drug, 0.0) == PAPER_PHYSICAL
        assert treat(PAPER_DEFAULTS, drug, 0.0) == PAPER_DEFAULTS


def test_inverse_map_and_dependencies():
    """si_from_groups inverts Eq. (15) at the base's eta, E, zeta_mu; depends_on reads the
    dependencies off the map: a = zeta_c/zeta_mu, L/(2 l_c) = L sqrt(zeta_c/eta)/2, ..."""
    g = PAPER_DEFAULTS.to_dict()
    back = dimensionless_groups(si_from_groups(g, OTHER.si()))
    assert back == pytest.approx(g, rel=1e-14)
    assert si_from_groups(g)["L"] == pytest.approx(L, rel=1e-14)
    assert depends_on("zeta_c") == ("a", "gc_length_ratio")
    assert depends_on("eta") == ("eps", "vp", "gc_length_ratio")
    assert depends_on("v_p") == ("vp",) and depends_on("E_tau") == ("eps",)
    assert depends_on("chi_cbar") == ("Qc",) and depends_on("sigma_mu") == ("Qmu",)
    assert set(TREATED_GROUPS) == {"a", "eps", "Qc", "Qmu", "vp", "gc_length_ratio"}


def test_a_less_adhesive_substrate_moves_both_groups_of_zeta_c():
    q = scaled(PAPER_DEFAULTS, "zeta_c", 0.5)
    assert q.a == pytest.approx(0.05, rel=1e-14)
    assert q.gc_length_ratio == pytest.approx(_l_over_2lc(0.5 * ZETA_C), rel=1e-14)
