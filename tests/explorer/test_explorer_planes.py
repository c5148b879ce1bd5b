"""Phase diagrams of the explorer: exact grids, the current point, invalid planes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from neurogel.explorer import planes
from neurogel.explorer.controls import GROWTH_CONE, TIP_FORCE, default_physical
from neurogel.explorer.model import ROUTES, Inputs, base_parameters, evaluate, state_of
from neurogel.explorer.planes import (
    PENDING,
    RowStates,
    _monomial,
    available_axes,
    axis_by_key,
    input_plane_groups,
    phase_diagram,
    phase_rows,
    physical_axis_groups,
)
from neurogel.parameters import ParameterError
from neurogel.results import STATE_CODES, State
from neurogel.treatments import apply_treatments

PLANES = [
    (Inputs(), "group:Qmu", "group:Qc", "dimensionless"),
    (Inputs(doses={"blebbistatin": 0.6}), "group:a", "group:eps", "dimensionless"),
    (Inputs(), "physical:sigma_mu", "physical:chi_cbar", "physical"),
    (Inputs(doses={"taxol": 0.7}), "physical:E", "physical:chi_cbar", "physical"),
    (Inputs(), "physical:zeta_c", "physical:L", "physical"),
    (Inputs(doses={"nocodazole": 0.3}), "dose:blebbistatin", "dose:nocodazole", "physical"),
    (Inputs(load=TIP_FORCE, force_pN=12.0), "physical:E", "force:force", "physical"),
    (Inputs(load=TIP_FORCE), "group:Q", "dose:trypsin", "dimensionless"),
    (Inputs(physical={**default_physical(), "sigma_mu": 0.0}), "physical:E",
     "physical:sigma_mu", "physical"),
    (Inputs(load=TIP_FORCE, force_pN=0.0), "force:force", "physical:diameter", "physical"),
]


def _point_inputs(inputs: Inputs, axis_key: str, value: float, view: str) -> Inputs:
    """The inputs of one grid point, built the slow, direct way."""
    axis = axis_by_key(axis_key, view, inputs.load)
    if axis.kind == "physical":
        return inputs.with_changes(physical={axis.name: value * axis.factor})
    if axis.kind == "force":
        return inputs.with_changes(force_pN=value)
    if axis.kind == "dose":
        return inputs.with_changes(doses={axis.name: value})
    raise AssertionError("group axes are checked through Dimensionless.replace")


@pytest.mark.parametrize(("inputs", "xk", "yk", "view"), PLANES,
                         ids=[f"{p[1]}-{p[2]}" for p in PLANES])
@pytest.mark.parametrize("route", ROUTES)
def test_grid_points_are_the_states_evaluate_gives(inputs, xk, yk, view, route, rng):
    inputs = inputs.with_changes(route=route)
    d = phase_diagram(inputs, xk, yk, view, n=12)
    assert d.codes.shape == (12, 12)
    assert set(np.unique(d.codes)) <= {-1, 0, 1, 2} and d.route == route
    # the current point lies on the axes and has the current state
    assert d.x[0] <= d.x0 <= d.x[-1] and d.y[0] <= d.y0 <= d.y[-1]
    ev = evaluate(inputs)
    assert ev.state is not None
    i0, j0 = list(d.x).index(d.x0), list(d.y).index(d.y0)  # the marked point is a grid point
    assert d.codes[j0, i0] == STATE_CODES[ev.state.state]
    if "group" not in xk + yk:
        for _ in range(4):  # random grid points against a direct evaluation
            i, j = rng.integers(0, 12, size=2)
            point = _point_inputs(_point_inputs(inputs, xk, d.x[i], view), yk, d.y[j], view)
            state = evaluate(point).state
            assert state is not None
            assert d.codes[j, i] == STATE_CODES[state.state], (i, j)


@pytest.mark.parametrize("route", ROUTES)
def test_group_plane_matches_replace_then_treat(route):
    inputs = Inputs(doses={"cytochalasin": 0.7}, route=route)
    d = phase_diagram(inputs, "group:Qmu", "group:vp", "dimensionless", n=9)
    assert d.route == route
    _, base = base_parameters(inputs)
    for i, j in [(0, 0), (4, 7), (8, 3)]:
        p = apply_treatments(base.replace(Qmu=d.x[i], vp=d.y[j]), [("cytochalasin", 0.7)])
        assert d.codes[j, i] == STATE_CODES[state_of(p, inputs.load, route).state]


@pytest.mark.parametrize(("load", "xk", "yk", "view"), [
    (GROWTH_CONE, "group:eps", "group:Qmu", "dimensionless"),
    (GROWTH_CONE, "dose:blebbistatin", "physical:chi_cbar", "physical"),
    (TIP_FORCE, "physical:sigma_mu", "physical:chi_cbar", "physical"),
    (TIP_FORCE, "force:force", "physical:E", "physical"),
])
def test_rows_continued_by_the_full_model_give_the_points_solved_alone(load, xk, yk, view):
    """The full model's rows (a PlaneRow path, or the towed axoplasm's branches followed
    in x) give every point the state, and the length or velocity, of the point solved alone
    by the route's evaluators, to the solvers' tolerance."""
    inputs = Inputs(load=load, force_pN=12.0, doses={"blebbistatin": 0.5})
    d, rows = phase_rows(inputs, xk, yk, view, n=8)
    states = RowStates("full", load)
    solved = 0
    for j in range(2, 5):  # three rows, each continued from its first point
        states.new_row()
        for i in range(8):
            p = _grid_point(inputs, d, xk, yk, view, i, j)
            at = float(np.log(d.x[i])) if d.x_axis.log else float(d.x[i])
            continued, alone = states.state(p, at), state_of(p, load, "full")
            assert continued.state is alone.state, (i, j)
            assert continued.Q_s == pytest.approx(alone.Q_s, rel=1e-7, abs=1e-10)
            for name in ("length", "velocity"):
                assert getattr(continued, name) == pytest.approx(
                    getattr(alone, name), rel=1e-6, abs=1e-10), (name, i, j)
            solved += continued.state is not State.COLLAPSE
    assert solved >= 4, "the rows must hold solved static or motile points"
    assert list(rows) == list(range(1, 9)) and not (d.codes == PENDING).any()


def _grid_point(inputs, d, xk, yk, view, i, j):
    """The treated groups of grid point ``(i, j)``, built the slow, direct way."""
    point = _point_inputs(_point_inputs(inputs, xk, d.x[i], view), yk, d.y[j], view) \
        if "group" not in xk + yk else None
    if point is not None:
        return evaluate(point).params
    _, base = base_parameters(inputs)
    groups = {a.name: v for a, v in ((d.x_axis, d.x[i]), (d.y_axis, d.y[j]))}
    return apply_treatments(base.replace(**groups), inputs.treatments())


def test_rows_are_filled_in_order_and_a_consumer_can_stop():
    d, rows = phase_rows(Inputs(), "group:Qmu", "group:Qc", "dimensionless", n=6)
    assert (d.codes == PENDING).all()
    assert next(rows) == 1 and next(rows) == 2
    assert not (d.codes[:2] == PENDING).any() and (d.codes[2:] == PENDING).all()
    rows.close()  # the page drops a diagram that a newer change superseded
    assert (d.codes[2:] == PENDING).all()
    assert (d.codes[:2] == phase_diagram(Inputs(), "group:Qmu", "group:Qc", "dimensionless",
                                         n=6).codes[:2]).all()


@pytest.mark.parametrize("name", ["E", "zeta_c", "zeta_mu", "sigma_mu", "L", "diameter",
                                  "eta", "v_p"])
def test_physical_axis_map_is_the_exact_map(name):
    inputs = Inputs(load=TIP_FORCE, force_pN=7.0)
    axis = axis_by_key(f"physical:{name}", "physical", TIP_FORCE)
    si = np.linspace(axis.lo, axis.hi, 7) * axis.factor
    cols = physical_axis_groups(inputs, name, si)
    assert cols, "every Table I parameter enters some group"
    for k, x in enumerate(si):
        exact = base_parameters(inputs.with_changes(physical={name: float(x)}))[1].to_dict()
        for group, values in cols.items():
            assert values[k] == pytest.approx(exact[group], rel=1e-12, abs=1e-15)
        unchanged = set(exact) - set(cols)
        _, base = base_parameters(inputs)
        assert all(exact[g] == getattr(base, g) for g in unchanged)


def test_log_axes_are_geometric_and_extend_to_the_current_point():
    inputs = Inputs(physical={**default_physical(), "E_tau": 1e8})  # eps = 1e-5... below
    d = phase_diagram(inputs, "group:eps", "group:a", "dimensionless", n=6)
    assert d.x0 == pytest.approx(1e-5) and d.x[0] == d.x0
    assert np.allclose(np.diff(np.log(d.x)), np.log(d.x[1] / d.x[0]))
    assert d.y0 in d.y and np.all(np.diff(d.y) > 0)


def test_monomial_law_is_refused_when_the_check_fails_and_the_exact_map_used(monkeypatch):
    axes = (np.array([1.0, 2.0]),)
    assert _monomial(axes, (2.0,), 4.0, (1.0,), 4.0 / 9.0) is not None  # g = x**2
    assert _monomial(axes, (2.0,), 3.0, (2.0,), 1.5) is None  # g = 1 + x is no monomial
    assert _monomial(axes, (2.0,), 0.0, (1.0,), 0.0) is None
    inputs = Inputs()
    fitted = input_plane_groups(inputs, (axis_by_key("physical:E", "physical", "growth cone"),),
                                (np.array([210.0, 330.0]),))
    planes._plane_map.cache_clear()
    monkeypatch.setattr(planes, "_monomial", lambda *args: None)
    exact = input_plane_groups(inputs, (axis_by_key("physical:E", "physical", "growth cone"),),
                               (np.array([210.0, 330.0]),))
    planes._plane_map.cache_clear()
    assert fitted.keys() == exact.keys() == {"Qc", "Qmu", "vp"}  # Q = 0 without towing
    for k in fitted:
        np.testing.assert_allclose(fitted[k], exact[k], rtol=1e-12)


@pytest.mark.parametrize(("xk", "yk", "match"), [
    ("group:Qc", "group:Qc", "must differ"),
    ("group:Qc", "physical:E", "not offered"),
    ("group:Q", "group:Qc", "not offered"),  # Q is an axis only when towing
])
def test_invalid_planes_raise(xk, yk, match):
    with pytest.raises(ParameterError, match=match):
        phase_diagram(Inputs(), xk, yk, "dimensionless", n=4)


def test_invalid_inputs_raise_before_work():
    with pytest.raises(ParameterError, match="dose"):
        phase_diagram(Inputs(doses={"BDM": -1.0}), "group:Qc", "group:Qmu", "dimensionless")
    with pytest.raises(ParameterError, match="grid size"):
        phase_diagram(Inputs(), "group:Qc", "group:Qmu", "dimensionless", n=1)


def test_axes_offered_in_each_view():
    phys = {a.key for a in available_axes("physical", TIP_FORCE)}
    dim = {a.key for a in available_axes("dimensionless", "growth cone")}
    assert {"physical:chi_cbar", "force:force", "dose:taxol"} <= phys
    assert {"group:Qc", "group:eps", "dose:taxol"} <= dim and "group:Q" not in dim


def test_a_towed_diagram_keeps_its_thresholds_for_the_next_force(monkeypatch):
    """A change of the tip force alone moves no threshold: the next diagram by the same
    RowStates solves none, and gives the states of a fresh one."""
    from neurogel.routes import ROUTES as REGISTRY

    inputs = Inputs(load=TIP_FORCE, force_pN=12.0)
    states = RowStates("full", TIP_FORCE)
    first, rows = phase_rows(inputs, "physical:sigma_mu", "physical:chi_cbar", "physical",
                             n=5, states=states)
    list(rows)
    calls = []
    full = REGISTRY["full"]
    monkeypatch.setitem(REGISTRY, "full", dataclasses.replace(
        full, threshold=lambda p, guess=None: calls.append(p) or full.threshold(p, guess)))
    moved = inputs.with_changes(force_pN=20.0)
    again, rows = phase_rows(moved, "physical:sigma_mu", "physical:chi_cbar", "physical",
                             n=5, states=states)
    list(rows)
    assert calls == []
    np.testing.assert_array_equal(again.codes, phase_diagram(moved, "physical:sigma_mu",
                                                             "physical:chi_cbar", "physical",
                                                             n=5).codes)
    assert len(calls) == 25  # a fresh diagram solves one threshold per axoplasm
    assert (again.codes != first.codes).any()  # 20 pN moves some points
