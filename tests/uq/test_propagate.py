"""Propagation: exact probabilities recovered, seeds reproduce, stores resume and refuse."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from neurogel.analytic import metamodel
from neurogel.analytic.neurite import neurite_state_metamodel
from neurogel.parameters import ParameterError
from neurogel.physical import PhysicalParameters
from neurogel.results import STATE_NAMES
from neurogel.uq import groups, runner
from neurogel.uq.execute import evaluate
from neurogel.uq.model import (
    RouteUnavailable,
    check_route,
    evaluate_point,
    evaluate_sample,
)
from neurogel.uq.propagate import propagate, summarise
from neurogel.uq.space import ParameterSpace


class Interrupted(Exception):
    """Stands for a run killed half way."""


def _motile_probability_over_chi() -> float:
    """P(motile) for chi_cbar ~ U(10, 100) Pa: Q_gc > Q_s is linear in Qc = chi_cbar / E."""
    p = PhysicalParameters().to_dimensionless()
    f = metamodel.f_eff(p)
    chi_star = (p.Q_gc * (1 + f) - p.Qmu) / f * 300.0
    return float(np.clip((chi_star - 10.0) / 90.0, 0.0, 1.0))


def test_state_probability_matches_the_exact_value_within_its_interval():
    exact = _motile_probability_over_chi()
    res = propagate(ParameterSpace.table_i(["chi_cbar"]), 800, seed=11, executor="chunks")
    e = res.probability("motile")
    assert e.low <= exact <= e.high
    assert 0.1 < exact < 0.9  # a genuine mix of states, not a trivial case
    assert res.summary["probability"].sel(bound="estimate").sum() == pytest.approx(1.0)


def test_point_outputs_agree_with_the_whole_neurite_model():
    space = ParameterSpace.table_i()
    X = space.sample(40, seed=2)
    ds = runner.run_sample(space, X)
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


def test_seed_reproduces_and_intervals_shrink():
    space = ParameterSpace.table_i()
    a = propagate(space, 100, seed=5, executor="chunks")
    b = propagate(space, 100, seed=5, executor="chunks")
    xr.testing.assert_identical(a.samples.drop_attrs(), b.samples.drop_attrs())
    big = propagate(space, 900, seed=6, executor="chunks")
    ratio = big.probability("motile").width / a.probability("motile").width
    assert ratio == pytest.approx(1 / 3, rel=0.2)

    def width(res, name):
        low, high = res.summary[name].sel(bound=["low", "high"]).values
        return high - low

    assert width(big, "velocity_mean") < 0.5 * width(a, "velocity_mean")
    assert width(big, "length_mean") < 0.5 * width(a, "length_mean")


def test_store_resumes_after_an_interruption(tmp_path, monkeypatch):
    space = ParameterSpace.table_i()
    X = space.sample(50, seed=4)
    reference = runner.run_sample(space, X)
    calls = []
    fail_at = [3]
    original = runner.evaluate_chunk

    def flaky(space_dict, Xc, route):
        calls.append(len(Xc))
        if len(calls) == fail_at[0]:
            raise Interrupted
        return original(space_dict, Xc, route)

    monkeypatch.setattr(runner, "evaluate_chunk", flaky)
    store = tmp_path / "sample.zarr"
    with pytest.raises(Interrupted):
        runner.run_sample(space, X, store=store, chunk_size=10, workers=1)
    assert xr.open_zarr(store, consolidated=False).sizes["sample"] == 20
    import zarr  # a run killed during an append leaves some arrays longer than the others

    zarr.open_group(store, mode="r+")["velocity"].resize((25,))
    calls.clear()
    fail_at[0] = 0
    ds = runner.run_sample(space, X, store=store, chunk_size=10, workers=1)
    assert calls == [10, 10, 10]  # only the three missing chunks were evaluated
    np.testing.assert_array_equal(ds.velocity.values, reference.velocity.values)
    np.testing.assert_array_equal(ds.sample.values, np.arange(50))


def test_store_of_another_sample_is_refused(tmp_path):
    space = ParameterSpace.table_i()
    store = tmp_path / "s.zarr"
    runner.run_sample(space, space.sample(10, seed=1), store=store)
    with pytest.raises(ParameterError, match="holds another sample"):
        runner.run_sample(space, space.sample(10, seed=2), store=store)


def test_process_pool_gives_the_serial_result():
    space = ParameterSpace.table_i()
    X = space.sample(30, seed=9)
    serial = runner.run_sample(space, X, chunk_size=8)
    pooled = runner.run_sample(space, X, chunk_size=8, workers=2)
    xr.testing.assert_identical(serial.drop_attrs(), pooled.drop_attrs())


@pytest.mark.slow
def test_dask_scheduler_gives_the_serial_result():
    from distributed import LocalCluster

    space = ParameterSpace.table_i()
    X = space.sample(20, seed=9)
    serial = runner.run_sample(space, X, chunk_size=10)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                      dashboard_address=None) as cluster:
        dask = runner.run_sample(space, X, chunk_size=10, scheduler=cluster.scheduler_address)
    xr.testing.assert_identical(serial.drop_attrs(), dask.drop_attrs())


def test_bad_input_is_refused_before_work():
    space = ParameterSpace.table_i()
    with pytest.raises(ParameterError, match="valid routes"):
        check_route("exact")
    with pytest.raises(ParameterError, match="shape"):
        runner.run_sample(space, np.zeros((3, 2)))
    with pytest.raises(ParameterError, match="chunk_size"):
        runner.run_sample(space, space.sample(3), chunk_size=0)


def test_full_route_is_used_or_reported_unavailable():
    try:
        check_route("full")
    except RouteUnavailable as exc:
        assert "neurogel.neurite.whole" in str(exc)
    else:
        out = evaluate_point(PhysicalParameters(), "full")
        assert STATE_NAMES[int(out["state"])] in ("static", "failed")


def test_vectorised_map_matches_the_pint_map(rng):
    space = ParameterSpace.from_specs(
        ["E", "E_tau", "zeta_c", "chi_cbar", "L", "sigma_mu=-30:30", "v_p=1e-8:3e-8", "w=0.05:0.5",
         "diameter=0.5e-6:2e-6"])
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
        out = evaluate_point(phys)
        assert out["velocity"] == pytest.approx(float(evaluate_sample(space, X[k:k + 1])
                                                      ["velocity"][0]), rel=1e-10)


def test_sweep_engine_gives_the_chunked_result_and_resumes(tmp_path):
    space = ParameterSpace.table_i()
    X = space.sample(60, seed=12)
    chunks = evaluate(space, X, executor="chunks")
    store = tmp_path / "sweep.zarr"
    swept = evaluate(space, X, executor="sweep", store=store, chunk_size=16)
    for name in chunks.data_vars:
        np.testing.assert_array_equal(chunks[name].values, swept[name].values)
    from neurogel.sweep import summarize

    assert summarize(store).complete
    again = evaluate(space, X, executor="sweep", store=store, chunk_size=16)
    np.testing.assert_array_equal(again.velocity.values, swept.velocity.values)
    from neurogel.sweep import StoreError

    with pytest.raises(StoreError, match="other parameters"):
        evaluate(space, space.sample(60, seed=13), executor="sweep", store=store)


def test_executor_and_route_combinations_are_checked():
    space = ParameterSpace.table_i()
    with pytest.raises(ParameterError, match="valid executors"):
        evaluate(space, space.sample(2), executor="threads")
    with pytest.raises(ParameterError, match="route must be 'metamodel'"):
        evaluate(space, space.sample(2), route="full", executor="sweep")


def test_solver_failures_become_failed_points(monkeypatch):
    pytest.importorskip("neurogel.axoplasm.steady")
    import neurogel.neurite.whole as wn
    from neurogel.results import Status

    space = ParameterSpace.table_i()
    X = space.sample(3, seed=0)

    def broken(p):
        raise FloatingPointError("overflow in the wave solver")

    monkeypatch.setattr(wn, "solve_neurite_full", broken)
    ds = runner.run_sample(space, X, route="full", workers=1)  # the patch is in-process
    assert set(ds.state.values.tolist()) == {STATE_NAMES.index("failed")}
    assert np.all(ds.status.values == int(Status.CONVERGENCE_FAILURE))
    assert np.all(np.isnan(ds.velocity.values))
    res = summarise(ds)
    assert float(res.probability.sel(state="failed", bound="estimate")) == 1.0
