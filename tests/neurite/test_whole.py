"""Whole-neurite routes: the coupling solver of the full route checked against closed forms
through stand-in axoplasm laws, failure reporting, dispatch and phase grids."""

from __future__ import annotations

import math
import sys
from types import SimpleNamespace

import numpy as np
import pytest

import neurogel.axoplasm
from neurogel.analytic import growth_cone, metamodel
from neurogel.analytic.neurite import NeuriteState, neurite_state_metamodel
from neurogel.axoplasm.steady import steady_rule
from neurogel.neurite.whole import neurite_state, phase_grid, solve_neurite_full
from neurogel.parameters import PAPER_DEFAULTS, PAPER_TEXT, Dimensionless, ParameterError
from neurogel.results import STATE_CODES, State, Status, classify

MOTILE = PAPER_TEXT.replace(Qmu=-0.02)
COLLAPSED = PAPER_TEXT.replace(vp=0.05)


def _ok(**kw):
    return SimpleNamespace(status=Status.SUCCESS, message="ok", **kw)


def stand_in(curvature: float = 0.0, wave_status: Status = Status.SUCCESS,
             static_status: Status = Status.SUCCESS, coupled: bool = False
             ) -> SimpleNamespace:
    """Axoplasm laws of the meta-model, with V_n = K (Q - Q_s) + c (Q - Q_s)^2.

    A wave whose load follows its velocity (``load_slope``) is solved in closed form with
    ``coupled`` (the linear law only); without it that solve fails, so the coupling
    equation is what the route solves."""

    def wave(p, V_guess=None, load_slope=0.0):
        K, Q_s = metamodel.axoplasm_slope(p), metamodel.threshold(p)
        if load_slope:
            if not coupled or curvature:
                return SimpleNamespace(velocity=math.nan, status=Status.CONVERGENCE_FAILURE,
                                       message="no coupled law", success=False)
            v = K * (p.Q - Q_s) / (1.0 - K * load_slope)  # V = K (p.Q + s V - Q_s)
            return SimpleNamespace(velocity=v, status=wave_status, message="coupled says hi",
                                   success=wave_status.success)
        d = p.Q - Q_s
        v = K * d + curvature * d * d
        return SimpleNamespace(velocity=v, status=wave_status, message="wave says hi",
                               success=wave_status.success)

    def static(p):
        return SimpleNamespace(length=metamodel.static_length(p), status=static_status,
                               message="static says hi")

    return SimpleNamespace(stalling_threshold=lambda p: _ok(Q_s=metamodel.threshold(p)),
                           solve_static=static, solve_travelling_wave=wave,
                           steady_rule=steady_rule)


@pytest.fixture
def use_steady(monkeypatch):
    def install(module):
        monkeypatch.setitem(sys.modules, "neurogel.axoplasm.steady", module)
        monkeypatch.setattr(neurogel.axoplasm, "steady", module, raising=False)
    return install


@pytest.mark.parametrize("p", [PAPER_DEFAULTS, MOTILE, COLLAPSED,
                               PAPER_DEFAULTS.replace(gc_length_ratio=0.7, Qmu=0.0)])
def test_coupling_with_linear_law_recovers_the_closed_form(use_steady, p):
    use_steady(stand_in())
    r = solve_neurite_full(p, xtol=1e-13)
    meta = neurite_state_metamodel(p)
    assert r.success and r.state.method == "full"
    assert r.state.state is meta.state
    for key in ("length", "velocity", "Q_tip", "Q_s", "Q_gc", "Q_mu"):
        assert getattr(r.state, key) == pytest.approx(getattr(meta, key), rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("p", [PAPER_DEFAULTS, MOTILE,
                               PAPER_DEFAULTS.replace(gc_length_ratio=0.7, Qmu=0.0)])
def test_coupled_wave_of_a_linear_law_recovers_the_closed_form_in_one_solve(use_steady, p):
    use_steady(stand_in(coupled=True))
    r = solve_neurite_full(p)
    meta = neurite_state_metamodel(p)
    assert r.success and r.state.state is meta.state
    for key in ("length", "velocity", "Q_tip"):
        assert getattr(r.state, key) == pytest.approx(getattr(meta, key), rel=1e-12, abs=1e-14)
    assert r.nfev == (1 if meta.state is State.MOTILE else 0)


def test_coupling_with_a_nonlinear_law_solves_the_quadratic(use_steady):
    c = 3.0
    use_steady(stand_in(curvature=c))
    p = MOTILE
    r = solve_neurite_full(p, xtol=1e-14)
    K, Q_s = metamodel.axoplasm_slope(p), metamodel.threshold(p)
    # V_gc(Q) = V_n(Q): (Q_gc - Q)/(2 sqrt(a)) = K d + c d^2, d = Q - Q_s
    g = 1 / (2 * math.sqrt(p.a))
    b = K + g
    d = (-b + math.sqrt(b * b + 4 * c * g * (p.Q_gc - Q_s))) / (2 * c)
    assert r.state.Q_tip == pytest.approx(Q_s + d, rel=1e-10)
    assert r.state.velocity == pytest.approx(growth_cone.velocity(p, Q_s + d), rel=1e-9)
    assert 4 <= r.nfev < 40  # the failed coupled wave, then the coupling equation's solves


def test_failed_wave_is_reported_not_hidden(use_steady):
    use_steady(stand_in(wave_status=Status.CONVERGENCE_FAILURE))
    r = solve_neurite_full(MOTILE)
    assert not r.success and r.status is Status.CONVERGENCE_FAILURE
    assert r.state.state is State.FAILED and math.isnan(r.state.velocity)
    assert "travelling wave" in r.message and "wave says hi" in r.message
    assert neurite_state(MOTILE, "full").state is State.FAILED


def test_failed_static_solve_is_reported(use_steady):
    use_steady(stand_in(static_status=Status.NO_SOLUTION))
    r = solve_neurite_full(PAPER_DEFAULTS)
    assert r.status is Status.NO_SOLUTION and "static length" in r.message
    assert r.state.state is State.FAILED


def test_invalid_input():
    with pytest.raises(ParameterError, match="unknown route .*valid routes are"):
        neurite_state(PAPER_DEFAULTS, "exact")
    with pytest.raises(ParameterError, match="xtol"):
        solve_neurite_full(PAPER_DEFAULTS, xtol=0.0)


def test_full_route_returns_the_same_dataclass_and_keys(use_steady):
    use_steady(stand_in())
    full, meta = neurite_state(MOTILE, "full"), neurite_state(MOTILE, "metamodel")
    assert isinstance(full, NeuriteState)
    assert full.to_dict().keys() == meta.to_dict().keys()


@pytest.mark.parametrize("route", ["full", "metamodel"])
def test_phase_grid_matches_the_three_load_classification(route):
    """The full model by default, the meta-model by name: at every point the state of the
    three loads with the route's own stalling threshold."""
    from neurogel.routes import get_route

    vp = np.linspace(0.01, 0.3, 7)
    qc = np.linspace(0.0, 0.5, 5)
    ds = (phase_grid(PAPER_DEFAULTS, ("vp", vp), ("Qc", qc)) if route == "full" else
          phase_grid(PAPER_DEFAULTS, ("vp", vp), ("Qc", qc), route))
    assert ds.state.shape == (5, 7) and ds.attrs["x_name"] == "vp"
    assert ds.attrs["route"] == route
    for i, c in enumerate(qc):
        for j, v in enumerate(vp):
            p = PAPER_DEFAULTS.replace(vp=v, Qc=c)
            q_s = get_route(route).threshold(p).Q_s
            code = STATE_CODES[classify(p.Qmu, q_s, p.Q_gc)]
            assert ds.state.values[i, j] == code
    motile = ds.state.values == 2
    assert np.all(ds.velocity_um_per_h.values[motile] > 0)
    assert np.all(np.isinf(ds.length_um.values[motile]))


def test_phase_grid_validation():
    with pytest.raises(ParameterError, match="grid parameter"):
        phase_grid(PAPER_DEFAULTS, ("zeta", np.ones(2)), ("Qc", np.ones(2)))
    with pytest.raises(ParameterError, match="differ"):
        phase_grid(PAPER_DEFAULTS, ("Qc", np.ones(2)), ("Qc", np.ones(2)))
    with pytest.raises(ParameterError, match="1-D"):
        phase_grid(Dimensionless(), ("a", np.array([])), ("Qc", np.ones(2)))


#: Motile points away from the paper's defaults: the one where the coupled wave and the
#: coupling equation's root differed most (2e-10) among 400 points drawn uniformly over
#: eps, a, w, Qc, Qmu, vp and L / (2 l_c) (218 of them motile), rounded; and a stiff one
#: (small eps, large a and w, a long cone).
SPREAD = [PAPER_DEFAULTS.replace(eps=0.383, a=0.21, w=0.33, Qc=0.253, Qmu=-0.0208, vp=0.13,
                                 gc_length_ratio=1.29),
          PAPER_DEFAULTS.replace(eps=2e-5, a=3.0, w=0.7, Qc=0.05, Qmu=0.0, vp=0.35,
                                 gc_length_ratio=20.0)]


@pytest.mark.parametrize("p", [MOTILE, MOTILE.replace(eps=1e-5), MOTILE.replace(eps=3.0),
                               MOTILE.replace(vp=0.3, Qmu=0.05), *SPREAD])
def test_motile_root_is_brents_root_of_the_real_coupling_in_fewer_wave_solves(p):
    """Second method: Brent's method alone on the same mismatch, over (Q_s, Q_gc)."""
    from scipy.optimize import brentq

    from neurogel.axoplasm.steady import solve_travelling_wave

    xtol = 1e-10
    r = solve_neurite_full(p, xtol=xtol)
    assert r.success and r.state.state is State.MOTILE
    calls = []

    def mismatch(q):
        calls.append(q)
        return growth_cone.velocity(p, q) - solve_travelling_wave(p.replace(Q=q)).velocity

    ref = brentq(mismatch, r.state.Q_s + 0.5 * xtol, p.Q_gc, xtol=xtol)
    assert r.state.Q_tip == pytest.approx(ref, abs=4 * xtol)
    assert r.nfev <= 4 < len(calls)


def test_coupling_root_falls_back_to_brent_inside_the_bracket():
    from neurogel.neurite.whole import coupling_root

    calls = []

    def steep(q):  # a secant step from the bracket's ends overshoots this step-like curve
        calls.append(q)
        return -math.tanh(50.0 * (q - 0.3))

    root, ok = coupling_root(steep, 0.0, steep(0.0), 1.0, 0.99, 1e-12)
    assert ok and root == pytest.approx(0.3, abs=1e-12)
    with pytest.raises(ValueError):
        coupling_root(lambda q: 1.0 + q, 0.0, 1.0, 1.0, 0.5, 1e-12)


def test_shared_solves_solve_a_state_once_and_give_the_unshared_result(use_steady):
    from neurogel.neurite.whole import shared_solves

    calls = []
    module = stand_in(curvature=3.0)
    wave = module.solve_travelling_wave
    module.solve_travelling_wave = lambda p, **kw: calls.append(p) or wave(p, **kw)
    use_steady(module)
    alone = solve_neurite_full(MOTILE)
    n = len(calls)
    with shared_solves():
        first = solve_neurite_full(MOTILE)
        with shared_solves():  # nested: the same store
            again = solve_neurite_full(MOTILE.replace(Q=0.3))  # Q is ignored
        other = solve_neurite_full(MOTILE, xtol=1e-12)
    assert first is again and first == alone and other is not first
    assert len(calls) == 2 * n + other.nfev
    assert solve_neurite_full(MOTILE) is not first, "the results end with the block"
