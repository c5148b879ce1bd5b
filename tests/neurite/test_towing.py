"""Towing: thresholds in pN against hand-computed values, lengths and velocities against the
closed forms, limits at the thresholds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.analytic import metamodel, static_eps0
from neurogel.neurite.towing import thresholds, tow, tow_curve
from neurogel.parameters import PAPER_DEFAULTS, Dimensionless, ParameterError
from neurogel.physical import PhysicalParameters
from neurogel.results import State

AREA_1UM = math.pi * (0.5e-6) ** 2  # m^2, cross-section of a 1 um neurite


def pN(load: float, E: float = 300.0, area: float = AREA_1UM) -> float:
    return load * E * area * 1e12


def test_thresholds_are_the_forces_of_qmu_and_qs():
    p = PAPER_DEFAULTS
    t0 = thresholds(p, "eps0")
    assert t0.F_mu_pN == pytest.approx(pN(0.03), rel=1e-12)
    assert t0.Q_s == pytest.approx(static_eps0.threshold(p), rel=1e-14)
    assert t0.F_s_pN == pytest.approx(pN(static_eps0.threshold(p)), rel=1e-12)
    tm = thresholds(p, "metamodel")
    assert tm.F_s_pN == pytest.approx(pN(metamodel.threshold(p)), rel=1e-12)
    assert tm.F_mu_pN < tm.F_s_pN < t0.F_s_pN  # Q_mu < Q_s(eps) < Q_s0


def test_thresholds_scale_with_the_cross_section_and_stiffness():
    p = PAPER_DEFAULTS
    ph = PhysicalParameters(diameter="2 um", E="400 Pa")
    t = thresholds(p, "eps0", ph)
    assert t.F_mu_pN == pytest.approx(pN(0.03, 400.0, 4 * AREA_1UM), rel=1e-12)


@pytest.mark.parametrize("method", ["metamodel", "eps0"])
def test_three_regimes_of_the_response(method):
    p = PAPER_DEFAULTS
    t = thresholds(p, method)
    below = tow(p, 0.5 * t.F_mu_pN, method)
    assert below.state is State.COLLAPSE and below.length == 0.0
    mid_force = 0.5 * (t.F_mu_pN + t.F_s_pN)
    mid = tow(p, mid_force, method)
    assert mid.state is State.STATIC and mid.velocity == 0.0
    q = p.replace(Q=mid.Q)
    expected = (metamodel.static_length(q) if method == "metamodel"
                else static_eps0.static_length(q).length)
    assert mid.length == pytest.approx(expected, rel=1e-12)
    assert mid.length_um == pytest.approx(expected * math.sqrt(1e3 / 5e15) * 1e6, rel=1e-9)
    above = tow(p, 2.0 * t.F_s_pN, method)
    assert above.state is State.MOTILE and math.isinf(above.length)
    if method == "metamodel":
        V = metamodel.motile_velocity(p.replace(Q=above.Q))
        assert above.velocity == pytest.approx(V, rel=1e-12)
        assert above.velocity_um_per_h == pytest.approx(V * 483.0, rel=1e-3)
    else:
        assert math.isnan(above.velocity) and "eps -> 0" in above.message


def test_elongation_grows_without_bound_at_the_growth_threshold():
    p = PAPER_DEFAULTS
    t = thresholds(p, "metamodel")
    lengths = [tow(p, t.F_s_pN * (1 - d), "metamodel").length for d in (1e-2, 1e-4, 1e-6)]
    assert lengths[0] < lengths[1] < lengths[2]
    # arctanh growth: l ~ -log(1 - Q/Q_s)/(2 sqrt(zeta_eff)) per decade of distance
    slope = (lengths[2] - lengths[1]) / math.log(100.0)
    assert slope == pytest.approx(1 / (2 * (1 + p.a)), rel=1e-2)
    # the growth velocity vanishes linearly above the threshold
    v1, v2 = (tow(p, t.F_s_pN * (1 + d), "metamodel").velocity for d in (1e-3, 2e-3))
    assert v2 == pytest.approx(2 * v1, rel=1e-9)


def test_tow_curve_dataset():
    F = np.linspace(0.0, 30.0, 31)
    ds = tow_curve(PAPER_DEFAULTS, F)
    assert ds.force.attrs["units"] == "pN"
    assert set(ds.state.values) == {"collapse", "static", "motile"}
    assert ds.attrs["F_mu_pN"] == pytest.approx(pN(0.03))
    assert "neurogel_version" in ds.attrs and ds.attrs["route"] == "full"  # the default
    assert np.all(np.diff(ds.Q.values) > 0)


@pytest.mark.parametrize("method", ["metamodel", "full"])
def test_tow_curve_gives_the_responses_of_tow(method):
    """A curve computes the thresholds once and, by the full model, continues each force from
    those before it: the states, thresholds and statuses of :func:`tow` at every force, the
    lengths and velocities to the solver tolerance (shuffled forces included)."""
    p = PAPER_DEFAULTS
    t = thresholds(p, "metamodel")
    F = np.concatenate([np.linspace(0.0, 3.0 * t.F_s_pN, 24), [1.4 * t.F_s_pN, 0.9 * t.F_mu_pN,
                                                                1.1 * t.F_mu_pN]])
    ds = tow_curve(p, F, method)
    alone = [tow(p, float(f), method) for f in F]
    assert ds.state.values.tolist() == [r.state.value for r in alone]
    assert ds.status.values.tolist() == [int(r.status) for r in alone]
    assert {ds.attrs["Q_s"]} == {r.thresholds.Q_s for r in alone}
    assert {"collapse", "static", "motile"} <= set(ds.state.values)
    for name in ("length_um", "velocity_um_per_h"):
        ours, ref = ds[name].values, np.array([getattr(r, name) for r in alone])
        assert np.array_equal(np.isfinite(ours), np.isfinite(ref))
        finite = np.isfinite(ref)
        np.testing.assert_allclose(ours[finite], ref[finite], rtol=1e-9, atol=0.0)


def test_invalid_input():
    with pytest.raises(ParameterError, match="unknown route .*valid routes are"):
        tow(PAPER_DEFAULTS, 10.0, "magic")
    with pytest.raises(ParameterError, match="force_pN"):
        tow(PAPER_DEFAULTS, math.inf)
    with pytest.raises(ParameterError, match="forces_pN"):
        tow_curve(PAPER_DEFAULTS, np.array([]))
    with pytest.raises(ParameterError, match="forces_pN must be finite"):
        tow_curve(PAPER_DEFAULTS, np.array([1.0, math.nan]))


def test_the_tip_load_is_the_applied_force_not_p_q():
    p = Dimensionless(Q=1.0)
    assert tow(p, 10.0).Q == pytest.approx(tow(PAPER_DEFAULTS, 10.0).Q)


def test_full_model_towing_tends_to_the_eps0_limit():
    """Independent methods: the full static solver at small eps against Eq. eq_integ_length."""
    p = PAPER_DEFAULTS.replace(eps=1e-6)
    for F in (8.0, 10.0, 12.0):
        full, exact = tow(p, F, "full"), tow(p, F, "eps0")
        assert full.state is exact.state is State.STATIC
        assert full.length == pytest.approx(exact.length, rel=2e-3)
    t_full, t0 = thresholds(p, "full"), thresholds(p, "eps0")
    assert t_full.F_s_pN == pytest.approx(t0.F_s_pN, rel=1e-3)
    grow = tow(PAPER_DEFAULTS, 2 * thresholds(PAPER_DEFAULTS, "full").F_s_pN, "full")
    assert grow.state is State.MOTILE and 0 < grow.velocity_um_per_h < tow(
        PAPER_DEFAULTS, 2 * thresholds(PAPER_DEFAULTS, "full").F_s_pN,
        "metamodel").velocity_um_per_h


def test_the_full_model_is_the_default_route():
    p = PAPER_DEFAULTS
    t, full = thresholds(p), thresholds(p, "full")
    assert t.method == "full" and t.Q_s == full.Q_s
    r = tow(p, 10.0)
    assert r.thresholds.method == "full" and r.length == tow(p, 10.0, "full").length
