"""Dose-response of the whole neurite: the located state changes against their closed forms,
both routes, units, combinations and input errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.analytic.neurite import neurite_state_metamodel
from neurogel.neurite.dose_response import (
    COMBINATIONS,
    DOSE_TOL,
    dose_response,
    regimen_drugs,
    regimen_names,
    treated,
)
from neurogel.parameters import PAPER_DEFAULTS, ParameterError
from neurogel.physical import PAPER_PHYSICAL
from neurogel.treatments import DRUGS, REGIME_SWITCH


def _changes(ds, route):
    c = ds.sel(route=route)
    return [(float(d), str(a), str(b)) for d, a, b in zip(
        c.change_dose.values, c.change_from.values, c.change_to.values, strict=True)
        if np.isfinite(d)]


def test_low_cytochalasin_collapse_at_the_growth_cone_stall():
    """Collapse sets in where Q_gc = sqrt(a) vp falls to Q_mu: vp = Qmu/sqrt(a) ~ 0.095,
    on a linear vp x (1 - 0.5 f), f = 2 d, over the low window."""
    ds = dose_response("cytochalasin", doses=np.linspace(0, 1, 11))
    p = PAPER_DEFAULTS
    vp_star = p.Qmu / (math.sqrt(p.a) * math.tanh(p.gc_length_ratio))
    d_star = (1 - vp_star / p.vp) / 0.5 * REGIME_SWITCH
    assert vp_star == pytest.approx(0.0949, abs=1e-4)
    for route in ("full", "metamodel"):
        (d, before, after), = _changes(ds, route)
        assert (before, after) == ("static", "collapse")
        assert d == pytest.approx(d_star, abs=10 * DOSE_TOL)
    assert float(ds.vp.sel(dose=0.5)) == pytest.approx(0.5 * p.vp)


def test_nocodazole_collapse_dose_is_where_qmu_reaches_q_gc():
    ds = dose_response("nocodazole", doses=[0.0, 0.5, 1.0])
    d_star = (PAPER_DEFAULTS.Q_gc - PAPER_DEFAULTS.Qmu) / 0.05
    for route in ("full", "metamodel"):
        assert _changes(ds, route)[0][0] == pytest.approx(d_star, abs=10 * DOSE_TOL)


def test_trypsin_collapse_dose_follows_the_hydrodynamic_length():
    """Trypsin lowers zeta_c by s = 1 - 0.9 d: a = 0.1 s and L/(2 l_c) = r0 sqrt(s) with
    r0 = (15 um / 2) sqrt(5e14 / 1e3) (Table I).  Collapse where Q_gc = sqrt(0.1 s) vp
    tanh(r0 sqrt(s)) falls to Q_mu = 0.03, solved here by bisection: d = 0.6590, below the
    0.6611 of an L/(2 l_c) held fixed (tanh(r0) instead of tanh(r0 sqrt(s)))."""
    vp = 2e-8 * math.sqrt(1e3 * 5e15) / 300.0
    r0 = 15e-6 / 2.0 * math.sqrt(5e14 / 1e3)

    def margin(d: float, follows: bool) -> float:
        s = 1.0 - 0.9 * d
        return math.sqrt(0.1 * s) * vp * math.tanh(r0 * math.sqrt(s) if follows else r0) - 0.03

    def root(follows: bool) -> float:
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if margin(mid, follows) > 0 else (lo, mid)
        return 0.5 * (lo + hi)

    d_star = root(True)
    assert (round(d_star, 4), round(root(False), 4)) == (0.659, 0.6611)
    ds = dose_response("trypsin", doses=np.linspace(0, 1, 11))
    for route in ("full", "metamodel"):
        (d, before, after), = _changes(ds, route)
        assert (before, after) == ("static", "collapse")
        assert d == pytest.approx(d_star, abs=10 * DOSE_TOL)
    s = float(ds.a.sel(dose=1.0)) / 0.1
    assert float(ds.gc_length_ratio.sel(dose=1.0)) == pytest.approx(r0 * math.sqrt(s),
                                                                    rel=1e-12)


def test_state_change_dose_is_finer_than_the_grid():
    """The located dose does not depend on the grid that brackets it."""
    coarse = _changes(dose_response("BDM", doses=[0.0, 1.0]), "full")[0][0]
    fine = _changes(dose_response("BDM", doses=np.linspace(0, 1, 21)), "full")[0][0]
    assert coarse == pytest.approx(fine, abs=1e-5)
    assert 0.2 < fine < 0.45


def test_metamodel_route_matches_the_closed_forms_and_units():
    ds = dose_response("blebbistatin", doses=[0.0, 0.5, 1.0], methods=("metamodel",))
    s = PAPER_PHYSICAL.scales
    for j, d in enumerate(ds.dose.values):
        st = neurite_state_metamodel(treated(PAPER_DEFAULTS, ("blebbistatin",), float(d)))
        row = ds.sel(route="metamodel").isel(dose=j)
        assert str(row.state_name.values) == st.state.value
        assert float(row.velocity_um_per_h) == pytest.approx(st.velocity
                                                             * s.velocity.magnitude)
        assert float(row.length_um) == pytest.approx(st.length * s.length.magnitude)
    assert ds.velocity_um_per_h.attrs["units"] == "um/h"
    assert ds.length_um.attrs["units"] == "um"
    assert all("long_name" in ds[k].attrs for k in ds.data_vars)


def test_taxol_switch_is_located_at_the_regime_switch():
    ds = dose_response("taxol", doses=np.linspace(0, 1, 11))
    kinds = _changes(ds, "full")
    assert [(a, b) for _, a, b in kinds] == [("static", "motile"), ("motile", "static")]
    assert kinds[1][0] == pytest.approx(REGIME_SWITCH, abs=10 * DOSE_TOL)


def test_every_drug_and_combination_has_a_dose_response():
    names = regimen_names()
    assert set(DRUGS) | set(COMBINATIONS) == set(names)
    ds = dose_response("nocodazole + BDM", doses=[0.0, 1.0])
    assert ds.attrs["drugs"] == "nocodazole, BDM"
    assert regimen_drugs("taxol + bdm") == ("taxol", "BDM")
    assert set(ds.route.values) == {"full", "metamodel"}


@pytest.mark.parametrize("regimen", ["nocodazole", "blebbistatin", "taxol", "cytochalasin",
                                     "blebbistatin + trypsin"])
def test_doses_continued_along_the_path_give_the_doses_solved_alone(regimen):
    """``continued=True`` (the figure's path, :class:`PlaneRow` without an axis) gives the
    states, messages and state changes of the doses solved alone, the thresholds, static
    lengths and velocities to the solvers' tolerance (through the collapse and motility
    boundaries, taxol's regime switch, and a regimen changing both ``a`` and ``Qc``)."""
    doses = np.linspace(0.0, 1.0, 26)
    alone = dose_response(regimen, doses=doses)
    path = dose_response(regimen, doses=doses, continued=True)
    for name in ("state_name", "message", "change_from", "change_to", "change_boundary"):
        assert path[name].values.tolist() == alone[name].values.tolist(), name
    for name in ("change_dose", "Q_mu", "Q_gc"):
        np.testing.assert_array_equal(path[name].values, alone[name].values, err_msg=name)
    for name, atol in (("Q_s", 0.0), ("length", 0.0), ("velocity", 1e-12)):
        np.testing.assert_allclose(path[name].values, alone[name].values, rtol=3e-9,
                                   atol=atol, err_msg=name)


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"regimen": "aspirin"}, "unknown drug"),
    ({"regimen": "BDM", "doses": [0.5, 0.2]}, "increase"),
    ({"regimen": "BDM", "doses": [0.0, 1.5]}, "within [0, 1]"),
    ({"regimen": "BDM", "methods": ("simulation",)}, "valid routes"),
])
def test_invalid_input(kwargs, message):
    with pytest.raises(ParameterError, match=message.replace("[", r"\[").replace("]", r"\]")):
        dose_response(**kwargs)
