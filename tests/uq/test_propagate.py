"""Propagation: exact probabilities recovered, seeds reproduce, executors agree (stores:
tests/uq/test_execute.py)."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from neurogel.analytic import metamodel
from neurogel.analytic.neurite import neurite_state_metamodel
from neurogel.neurite.whole import solve_neurite_full
from neurogel.parameters import ParameterError
from neurogel.physical import PhysicalParameters
from neurogel.results import STATE_NAMES
from neurogel.routes import DEFAULT_ROUTE
from neurogel.uq import groups
from neurogel.uq.execute import evaluate
from neurogel.uq.model import check_route, evaluate_point, evaluate_sample
from neurogel.uq.propagate import propagate, summarise
from neurogel.uq.space import ParameterSpace


def _motile_probability_over_chi() -> float:
    """P(motile) for chi_cbar ~ U(10, 100) Pa: Q_gc > Q_s is linear in Qc = chi_cbar / E."""
    p = PhysicalParameters().to_dimensionless()
    f = metamodel.f_eff(p)
    chi_star = (p.Q_gc * (1 + f) - p.Qmu) / f * 300.0
    return float(np.clip((chi_star - 10.0) / 90.0, 0.0, 1.0))


def test_state_probability_matches_the_exact_value_within_its_interval():
    exact = _motile_probability_over_chi()
    res = propagate(ParameterSpace.table_i(["chi_cbar"]), 800, seed=11, route="metamodel")
    e = res.probability("motile")
    assert e.low <= exact <= e.high
    assert 0.1 < exact < 0.9  # a genuine mix of states, not a trivial case
    assert res.summary["probability"].sel(bound="estimate").sum() == pytest.approx(1.0)


def test_metamodel_outputs_agree_with_the_whole_neurite_metamodel():
    space = ParameterSpace.table_i()
    X = space.sample(40, seed=2)
    ds = evaluate(space, X, "metamodel")
    assert ds.attrs["route"] == "metamodel"
    for k in range(0, 40, 7):
        phys = space.point(X[k])
        s = neurite_state_metamodel(phys.to_dimensionless())
        assert STATE_NAMES[int(ds.state[k])] == s.state.value
        assert float(ds.margin_s[k]) == pytest.approx(s.Q_gc - s.Q_s)
        if s.state.value == "motile":
            assert float(ds.velocity[k]) == pytest.approx(
                s.velocity * phys.scales.velocity.magnitude)
        if s.state.value == "static":
            assert float(ds.length[k]) == pytest.approx(s.length * phys.scales.length.magnitude)


def test_the_default_route_is_the_full_model_and_outputs_name_it():
    assert DEFAULT_ROUTE == "full"
    space = ParameterSpace.table_i()
    res = propagate(space, 8, seed=4, workers=1)
    assert res.samples.attrs["route"] == res.summary.attrs["route"] == DEFAULT_ROUTE
    # Table I: static by both routes, at the full model's length (0.407 um, not 0.330)
    full, meta = evaluate_point(PhysicalParameters()), evaluate_point(PhysicalParameters(),
                                                                      "metamodel")
    p = PhysicalParameters()
    direct = solve_neurite_full(p.to_dimensionless()).state
    assert full["length"] == pytest.approx(direct.length * p.scales.length.magnitude,
                                           rel=1e-12)
    assert abs(full["length"] / meta["length"] - 1) > 0.1


def test_full_route_states_agree_with_independent_whole_neurite_solves():
    """The sample's states, velocities, lengths and thresholds by the default route are
    those of solve_neurite_full at each point, solved alone from the pint map of the point
    (the solver tolerance: Newton to 1e-10 on the coupling load, 1e-8 residuals)."""
    space = ParameterSpace.table_i()
    X = space.sample(48, seed=21)
    ds = evaluate(space, X, chunk_size=16, workers=1)
    seen = set()
    for k in range(48):
        phys = space.point(X[k])
        r = solve_neurite_full(phys.to_dimensionless())
        assert r.success
        s = r.state
        seen.add(s.state.value)
        assert STATE_NAMES[int(ds.state[k])] == s.state.value
        assert float(ds.Q_s[k]) == pytest.approx(s.Q_s, rel=1e-8)
        assert float(ds.margin_mu[k]) == pytest.approx(s.Q_gc - s.Q_mu, rel=1e-10)
        if s.state.value == "motile":
            assert float(ds.velocity[k]) == pytest.approx(
                s.velocity * phys.scales.velocity.magnitude, rel=1e-7)
        if s.state.value == "static":
            assert float(ds.length[k]) == pytest.approx(
                s.length * phys.scales.length.magnitude, rel=1e-7)
    assert seen == {"collapse", "static", "motile"}  # every branch of the rule is checked


def test_seed_reproduces_and_intervals_shrink():
    space = ParameterSpace.table_i()
    a = propagate(space, 100, seed=5)
    b = propagate(space, 100, seed=5)
    xr.testing.assert_identical(a.samples.drop_attrs(), b.samples.drop_attrs())
    big = propagate(space, 900, seed=6)
    ratio = big.probability("motile").width / a.probability("motile").width
    assert ratio == pytest.approx(1 / 3, rel=0.2)

    def width(res, name):
        low, high = res.summary[name].sel(bound=["low", "high"]).values
        return high - low

    assert width(big, "velocity_mean") < 0.5 * width(a, "velocity_mean")
    assert width(big, "length_mean") < 0.5 * width(a, "length_mean")


def test_process_pool_gives_the_serial_result():
    space = ParameterSpace.table_i()
    X = space.sample(30, seed=9)
    serial = evaluate(space, X, chunk_size=8, workers=1)
    pooled = evaluate(space, X, chunk_size=8, workers=2)
    xr.testing.assert_identical(serial.drop_attrs(), pooled.drop_attrs())


@pytest.mark.slow
def test_dask_scheduler_gives_the_serial_result():
    from distributed import LocalCluster

    space = ParameterSpace.table_i()
    X = space.sample(20, seed=9)
    serial = evaluate(space, X, chunk_size=10, workers=1)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster:
        dask = evaluate(space, X, chunk_size=10, scheduler=cluster.scheduler_address)
    xr.testing.assert_identical(serial.drop_attrs(), dask.drop_attrs())


def test_bad_input_is_refused_before_work():
    space = ParameterSpace.table_i()
    with pytest.raises(ParameterError, match="valid routes"):
        check_route("exact")
    with pytest.raises(ParameterError, match="valid routes"):
        evaluate(space, space.sample(2), route="exact")
    with pytest.raises(ParameterError, match="shape"):
        evaluate(space, np.zeros((3, 2)))
    with pytest.raises(ParameterError, match="chunk_size"):
        evaluate(space, space.sample(3), chunk_size=0)


def test_the_routes_are_those_of_the_registry_with_a_neurite_evaluator():
    assert check_route("full").name == "full"
    assert check_route("metamodel").name == "metamodel"
    with pytest.raises(ParameterError, match="no neurite evaluator"):
        check_route("eps0")


def test_an_undecided_point_keeps_its_loads_and_is_counted_as_undecided(monkeypatch):
    """A growth cone's stall load within the solver's accuracy of Q_s (the route says
    undecided): no velocity or length, but the loads and margins, and its own state."""
    import dataclasses

    from neurogel import routes
    from neurogel.analytic.neurite import NeuriteState
    from neurogel.results import State, Status

    def near_threshold(p):
        return NeuriteState(State.UNDECIDED, float("nan"), float("nan"), p.Qmu, p.Q_gc,
                            p.Q_gc, float("nan"), "full", "near-threshold")

    full = routes.ROUTES["full"]
    monkeypatch.setitem(routes.ROUTES, "full", dataclasses.replace(full, neurite=near_threshold))
    space = ParameterSpace.table_i()
    X = space.sample(4, seed=0)
    ds = evaluate(space, X, "full", workers=1)  # the patch is in-process
    assert set(ds.state.values.tolist()) == {STATE_NAMES.index("undecided")}
    assert np.all(ds.status.values == int(Status.SUCCESS))
    assert np.all(np.isnan(ds.velocity.values)) and np.all(np.isnan(ds.length.values))
    np.testing.assert_array_equal(ds.margin_s.values, 0.0)
    for k in range(4):
        p = space.point(X[k]).to_dimensionless()
        assert float(ds.margin_mu[k]) == pytest.approx(p.Q_gc - p.Qmu, rel=1e-12)
    res = summarise(ds)
    assert float(res.probability.sel(state="undecided", bound="estimate")) == 1.0


def test_vectorised_map_matches_the_pint_map(rng):
    space = ParameterSpace.from_specs(
        ["E", "E_tau", "zeta_c", "chi_cbar", "L", "sigma_mu=-30Pa:30Pa", "v_p=10nm/s:30nm/s",
         "w=0.05:0.5", "diameter=0.5um:2um"])
    X = space.sample(12, seed=int(rng.integers(1000)))
    g = groups.dimensionless_columns(space, X)
    for k in range(len(X)):
        phys = space.point(X[k])
        p = phys.to_dimensionless()
        for name in p.names():
            assert g[name][k] == pytest.approx(getattr(p, name), rel=1e-12, abs=1e-15)
        assert g["velocity_scale"][k] == pytest.approx(phys.scales.velocity.magnitude, rel=1e-12)
        assert g["length_scale"][k] == pytest.approx(phys.scales.length.magnitude, rel=1e-12)
        assert g["force_scale"][k] == pytest.approx(phys.scales.force(1.0).magnitude, rel=1e-12)
        out = evaluate_point(phys, "metamodel")
        assert out["velocity"] == pytest.approx(float(evaluate_sample(space, X[k:k + 1],
                                                                      "metamodel")
                                                      ["velocity"][0]), rel=1e-10)


def test_sweep_engine_gives_the_vectorised_model_point_for_point():
    space = ParameterSpace.table_i()
    X = space.sample(60, seed=12)
    direct = evaluate_sample(space, X)
    swept = evaluate(space, X, chunk_size=16, workers=1)
    for name, values in direct.items():
        np.testing.assert_array_equal(swept[name].values, values, err_msg=name)
    for j, name in enumerate(space.names):
        np.testing.assert_array_equal(swept[name].values, X[:, j])
        assert swept[name].attrs["units"] == space.ranges[j].unit
    assert swept.state.dtype == np.int8 and swept.sample.values.tolist() == list(range(60))


def test_solver_failures_become_failed_points(monkeypatch):
    import neurogel.neurite.whole as wn
    from neurogel.results import Status

    space = ParameterSpace.table_i()
    X = space.sample(3, seed=0)

    def broken(p):
        raise FloatingPointError("overflow in the wave solver")

    monkeypatch.setattr(wn, "solve_neurite_full", broken)
    ds = evaluate(space, X, route="full", workers=1)  # the patch is in-process
    assert set(ds.state.values.tolist()) == {STATE_NAMES.index("failed")}
    assert np.all(ds.status.values == int(Status.CONVERGENCE_FAILURE))
    assert np.all(np.isnan(ds.velocity.values))
    res = summarise(ds)
    assert float(res.probability.sel(state="failed", bound="estimate")) == 1.0
