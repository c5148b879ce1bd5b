"""Simulation jobs of the explorer: backends against the solvers, progress, cancellation."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from neurogel.analytic import metamodel
from neurogel.axoplasm import AxoplasmProblem, TipCoupling, simulate
from neurogel.explorer.simulation import (
    BACKENDS,
    SimulationJob,
    SimulationOutcome,
    SimulationRequest,
    front_backend,
    pde_backend,
)
from neurogel.parameters import Dimensionless, ParameterError
from neurogel.results import State, Status


def _collect(backend, request, stop_after=None):
    reports: list[tuple[float, SimulationOutcome]] = []

    def report(f, out):
        reports.append((f, out))

    def stopped():
        return stop_after is not None and len(reports) >= stop_after

    return backend(request, report, stopped), reports


@pytest.mark.parametrize("Q", [0.02, 0.045, 0.07])
def test_front_backend_ends_with_the_library_trajectory(Q):
    p = Dimensionless(Q=Q)
    req = SimulationRequest(p, l0=3.0, t_end=400.0, pieces=8)
    out, reports = _collect(front_backend, req)
    ref = metamodel.integrate_front(p, 3.0, 400.0)
    assert (out.state, out.status, out.message) == (ref.state, ref.status, ref.message)
    if ref.state is State.COLLAPSE:  # the run stops at the first piece that sees the event
        assert out.t[-1] == pytest.approx(ref.t[-1], rel=1e-6) and out.length[-1] == 0.0
        np.testing.assert_allclose(np.interp(ref.t[:-1], out.t, out.length), ref.length[:-1],
                                   rtol=1e-3, atol=1e-4)  # linear interpolation of l(t)
    else:
        np.testing.assert_array_equal(out.length, ref.length)
    fractions = [f for f, _ in reports]
    assert fractions == sorted(fractions) and fractions[-1] == 1.0
    assert not out.cancelled and out.rho is None


def test_front_backend_cancels_between_pieces():
    req = SimulationRequest(Dimensionless(Q=0.045), l0=3.0, t_end=400.0, pieces=8)
    out, reports = _collect(front_backend, req, stop_after=3)
    assert out.cancelled and out.state is State.UNDECIDED and out.status is Status.MAX_TIME
    assert len(reports) == 3 and reports[-1][0] == pytest.approx(3 / 8)
    assert "Cancelled" in out.message


@pytest.mark.parametrize("growth_cone", [False, True])
def test_pde_backend_is_the_free_boundary_solver(growth_cone):
    p = Dimensionless(w=0.5, a=1.0, eps=1.0, Q=0.0, vp=0.14)
    req = SimulationRequest(p, l0=1.0, t_end=2.0, growth_cone=growth_cone)
    out, reports = _collect(pde_backend, req)
    coupling = TipCoupling.growth_cone(p) if growth_cone else None
    ref = simulate(AxoplasmProblem(p, 1.0, 2.0, coupling=coupling))
    assert (out.state, out.status) == (ref.state, ref.status)
    assert out.final_length == ref.length and out.final_velocity == ref.velocity
    ds = ref.to_xarray()
    np.testing.assert_array_equal(out.length, ds["length"].values)
    np.testing.assert_array_equal(out.rho, ds["rho"].values[-1])
    np.testing.assert_array_equal(out.x_v, ds["x_face"].values[-1])
    assert all(0.0 <= f <= 1.0 for f, _ in reports)


def test_pde_backend_cancels_from_the_progress_callback():
    req = SimulationRequest(Dimensionless(), l0=4.0, t_end=1e5, growth_cone=True)
    out, reports = _collect(pde_backend, req, stop_after=2)
    assert out.cancelled and len(reports) == 2 and out.rho is None
    assert out.t[-1] < 1e5 and len(out.t) == len(out.length) == 3


def test_job_runs_in_a_thread_and_reports_progress():
    started, release = threading.Event(), threading.Event()

    def gated(request, report, stopped):
        report(0.5, SimulationOutcome(np.zeros(1), np.ones(1), State.UNDECIDED,
                                      Status.MAX_TIME, "half", "gated"))
        started.set()
        release.wait(10.0)
        return front_backend(request, report, stopped)

    request = SimulationRequest(Dimensionless(Q=0.045), 2.0, 100.0)
    job = SimulationJob(request, gated)
    job.start()
    assert started.wait(10.0) and job.running and job.progress == 0.5
    assert job.partial is not None and job.outcome is None
    release.set()
    assert job.wait(30.0) and job.progress == 1.0 and job.outcome is not None
    assert job.outcome.state is metamodel.integrate_front(request.params, 2.0, 100.0).state


def test_job_cancel_and_failure_are_reported():
    job = SimulationJob(SimulationRequest(Dimensionless(), 4.0, 1e6, growth_cone=True),
                        BACKENDS["free boundary"])
    job.start()
    job.cancel()
    assert job.wait(60.0) and job.outcome is not None and job.outcome.cancelled

    def broken(request, report, stopped):
        raise RuntimeError("singular matrix")

    bad = SimulationJob(SimulationRequest(Dimensionless(), 1.0, 1.0), broken)
    bad.start()
    assert bad.wait(10.0) and bad.outcome is None
    assert "RuntimeError: singular matrix" in bad.error


@pytest.mark.parametrize(("kw", "match"), [({"l0": 0.0}, "l0"), ({"t_end": float("inf")},
                                           "t_end"), ({"pieces": 0}, "pieces")])
def test_invalid_requests_raise(kw, match):
    args = {"params": Dimensionless(), "l0": 1.0, "t_end": 1.0, **kw}
    with pytest.raises(ParameterError, match=match):
        SimulationRequest(**args)
