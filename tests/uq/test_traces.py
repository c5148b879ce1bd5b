"""Calibration to length traces: reading, synthetic data fitted back, posterior, parallel runs."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from conftest import FULL
from neurogel.axoplasm import SolverOptions
from neurogel.neurite.protocols import Event, Protocol
from neurogel.parameters import Dimensionless, ParameterError
from neurogel.physical import PhysicalParameters
from neurogel.uq.calibrate import fit, posterior
from neurogel.uq.space import ParameterSpace, Range
from neurogel.uq.trace_data import Trace
from neurogel.uq.trace_plot import plot_trace_fit
from neurogel.uq.traces import TraceCalibration, protocols_by_trace, trace_curves

BASE = PhysicalParameters.from_dimensionless(Dimensionless(eps=0.2, Qmu=0.03, Qc=0.3))
TRUTH = np.array([90.0, 9.0])          # chi_cbar (Pa), sigma_mu (Pa)
SPACE = ParameterSpace((Range("chi_cbar", "40 Pa", "150 Pa"), Range("sigma_mu", "3 Pa", "15 Pa")),
                       base=BASE)
RUN = {"start": "fresh", "l0": "2 um"}
NOISE = 0.02                            # um


def _protocols(duration: str = "6 h") -> dict[str, Protocol]:
    return {"control": Protocol(duration, base=BASE),
            "blebbistatin": Protocol(duration, [Event.drug("blebbistatin", 1.0, at="1 h")],
                                     base=BASE)}


def _synthetic(protocols, times, options, seed=3):
    """Traces from the true parameters plus Gaussian noise of NOISE um."""
    blank = {n: Trace(n, times, np.ones_like(times), np.full(times.size, NOISE))
             for n in protocols}
    clean = TraceCalibration(SPACE, blank, protocols, options, RUN).curves(
        TRUTH, {n: times for n in protocols})
    rng = np.random.default_rng(seed)
    return {n: Trace(n, times, np.abs(clean[n] + NOISE * rng.standard_normal(times.size)),
                     np.full(times.size, NOISE)) for n in protocols}, clean


def test_synthetic_traces_are_fitted_back_with_the_truth_inside_the_intervals():
    """Two traces (control and blebbistatin at 1 h) on a coarse mesh, from a start off the
    truth; the 95 % intervals of the least squares contain the true values."""
    protocols = _protocols()
    options = SolverOptions(n_cells=16, rtol=1e-7, atol=1e-9)
    times = np.linspace(0.0, 6.0, 7)
    traces, _ = _synthetic(protocols, times, options)
    cal = TraceCalibration(SPACE, traces, protocols, options, RUN)
    res = fit(cal, x0=np.array([70.0, 11.0]), diff_step=1e-3)
    assert res.success and res.identifiable, res.message
    for name, true in zip(SPACE.names, TRUTH, strict=True):
        lo, hi = res.interval(name)
        assert lo < true < hi, (name, lo, hi)
        assert hi - lo < 0.1 * true                   # the data do constrain it
    assert res.chi2 / res.dof < 3.0


@pytest.mark.slow
def test_a_fuller_synthetic_fit_with_a_posterior_band():
    """More traces, a finer mesh and an emcee posterior: the truth inside both the
    least-squares and the posterior 95 % intervals, and a figure with the band (reduced:
    two traces, a short chain)."""
    protocols = _protocols("8 h")
    if FULL:
        protocols["nocodazole"] = Protocol("8 h", [Event.drug("nocodazole", 0.3, at="2 h"),
                                                   Event.drug("nocodazole", 0.0, at="5 h")],
                                           base=BASE)
    options = SolverOptions(n_cells=32 if FULL else 12, rtol=1e-8 if FULL else 1e-7,
                            atol=1e-10 if FULL else 1e-9)
    times = np.linspace(0.0, 8.0, 17 if FULL else 5)
    traces, _ = _synthetic(protocols, times, options, seed=5)
    cal = TraceCalibration(SPACE, traces, protocols, options, RUN)
    best = fit(cal, x0=np.array([100.0, 8.0]), diff_step=1e-3)
    assert best.success
    for name, true in zip(SPACE.names, TRUTH, strict=True):
        lo, hi = best.interval(name)
        assert lo < true < hi
    steps, burn = (200, 50) if FULL else (12, 4)
    post = posterior(cal, best, n_walkers=8 if FULL else 4, n_steps=steps, burn=burn, seed=1)
    q = post["quantile"]
    for j, (name, true) in enumerate(zip(SPACE.names, TRUTH, strict=True)):
        if FULL:      # a chain long enough to trust its tails
            assert float(q[0, j]) < true < float(q[2, j])
        else:         # a short chain: its median stays inside the least-squares interval
            lo, hi = best.interval(name)
            assert lo < float(q[1, j]) < hi
    draws = post["samples"].values
    ds = trace_curves(cal, best.values, draws[:: max(draws.shape[0] // 8, 1)], n_times=9)
    assert np.all(ds["low_blebbistatin"] <= ds["high_blebbistatin"])
    fig = plot_trace_fit(ds, "synthetic")
    assert len(fig.axes) == len(protocols)


def test_parallel_traces_give_the_serial_predictions():
    protocols = _protocols("2 h")
    options = SolverOptions(n_cells=12, rtol=1e-6)
    times = np.array([0.0, 1.0, 2.0])
    blank = {n: Trace(n, times, np.ones(3)) for n in protocols}
    serial = TraceCalibration(SPACE, blank, protocols, options, RUN).predict(TRUTH)
    par = TraceCalibration(SPACE, blank, protocols, options, RUN, workers=2)
    np.testing.assert_array_equal(par.predict(TRUTH), serial)


@pytest.mark.slow
@pytest.mark.fp_lenient  # dask and zarr are not under our errstate
@pytest.mark.filterwarnings("ignore")
def test_traces_on_a_dask_cluster_give_the_serial_predictions():
    protocols = _protocols("2 h")
    options = SolverOptions(n_cells=12, rtol=1e-6)
    times = np.array([0.0, 1.0, 2.0])
    blank = {n: Trace(n, times, np.ones(3)) for n in protocols}
    serial = TraceCalibration(SPACE, blank, protocols, options, RUN).predict(TRUTH)
    dask = TraceCalibration(SPACE, blank, protocols, options, RUN, workers=1,
                            scheduler="local")
    np.testing.assert_array_equal(dask.predict(TRUTH), serial)


def test_the_fitted_values_go_into_each_protocols_base():
    protocols = {"a": Protocol("1 h", base=BASE.replace(E="250 Pa"))}
    cal = TraceCalibration(SPACE, {"a": Trace("a", [0.0, 1.0], [1.0, 1.0], [0.1, 0.1])},
                           protocols, run=RUN)
    base = cal.base_at(np.array([50.0, 5.0]), "a")
    assert base.chi_cbar.magnitude == 50.0 and base.sigma_mu.magnitude == 5.0
    assert base.E.magnitude == 250.0


def test_run_keywords_of_single_traces_override_the_shared_ones():
    """A trace's own start (``runs``) gives what the same start shared by all gives, and the
    other traces keep the shared one."""
    protocols = _protocols("2 h")
    options = SolverOptions(n_cells=12, rtol=1e-6)
    times = np.array([0.0, 1.0, 2.0])
    blank = {n: Trace(n, times, np.ones(3)) for n in protocols}
    shared = TraceCalibration(SPACE, blank, protocols, options, RUN).curves(
        TRUTH, {n: times for n in protocols})
    other = {"start": "fresh", "l0": "3 um"}
    own = TraceCalibration(SPACE, blank, protocols, options, other,
                           runs={"control": RUN}).curves(TRUTH, {n: times for n in protocols})
    np.testing.assert_array_equal(own["control"], shared["control"])
    assert own["blebbistatin"][0] == pytest.approx(3.0) and shared["blebbistatin"][0] == \
        pytest.approx(2.0)
    with pytest.raises(ParameterError, match=r"unknown trace\(s\) \['x'\]"):
        TraceCalibration(SPACE, blank, protocols, options, RUN, runs={"x": RUN})


def test_neurites_of_a_condition_write_to_netcdf_under_safe_keys_and_plot_together(tmp_path):
    """Two neurites of one condition from one start give one curve; any trace name writes to
    netCDF; the figure has one panel per condition."""
    options = SolverOptions(n_cells=12, rtol=1e-6)
    times = np.array([0.0, 1.0, 2.0])
    traces = {n: Trace(n, times, np.full(3, 2.0), condition=c) for n, c in (
        ("control/cell A", "control"), ("control_2", "control"), ("blebbistatin_1",
                                                                  "blebbistatin"))}
    cal = TraceCalibration(SPACE, traces, protocols_by_trace(traces, _protocols("2 h")),
                           options, RUN)
    ds = trace_curves(cal, TRUTH, n_times=5)
    assert ds.attrs["traces"] == ["control_cell_A", "control_2", "blebbistatin_1"]
    np.testing.assert_array_equal(ds["fit_control_cell_A"], ds["fit_control_2"])
    assert not np.allclose(ds["fit_control_2"], ds["fit_blebbistatin_1"])
    ds.to_netcdf(tmp_path / "curves.nc", engine="h5netcdf")
    with xr.open_dataset(tmp_path / "curves.nc", engine="h5netcdf") as back:
        assert back["fit_control_cell_A"].attrs["trace"] == "control/cell A"
        assert list(back.attrs["conditions"]) == ["control", "control", "blebbistatin"]
    fig = plot_trace_fit(ds)
    assert [ax.get_title() for ax in fig.axes] == ["control", "blebbistatin"]
    fits = [ln.get_label() for ln in fig.axes[0].get_lines() if ln.get_label().endswith("fit")]
    assert fits == ["control/cell A: fit", "control_2: fit"]      # one run per neurite


def test_traces_and_protocols_must_match():
    tr = {"a": Trace("a", [0.0, 5.0], [1.0, 1.0])}
    with pytest.raises(ParameterError, match="traces without protocol"):
        TraceCalibration(SPACE, tr, {"b": Protocol("6 h")})
    with pytest.raises(ParameterError, match="after the end of its protocol"):
        TraceCalibration(SPACE, tr, {"a": Protocol("2 h")})
