"""The ``full`` and ``simulation`` routes on tiny grids, and the direct phase boundary of the
full model against its classified grid."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.axoplasm import steady  # noqa: E402
from neurogel.parameters import Dimensionless
from neurogel.sweep import Grid, Points, open_dataset, parse_axis, run_sweep
from neurogel.sweep.boundaries import fit_exponent, inconsistent_cells, stalling_boundary

BASE = Dimensionless(w=0.1, a=0.1, Qc=0.3, Qmu=0.0)


def test_full_sweep_is_consistent_with_its_thresholds(tmp_path):
    g = Grid(BASE, (parse_axis("Q=-0.01:0.05:7"), parse_axis("eps=1e-3,1")))
    s = run_sweep(g, "full", tmp_path / "f.zarr", workers=2, chunk_points=7)
    ds = open_dataset(tmp_path / "f.zarr").load()
    assert s.complete and s.counts.get("failed", 0) == 0, s.failures
    assert inconsistent_cells(ds) == 0
    state = ds["state"].values.astype(object)
    motile, static = state == "motile", state == "static"
    assert motile.any() and static.any() and (state == "collapse").any()
    assert (ds["velocity"].values[motile] > 0).all()
    assert np.isfinite(ds["length"].values[static]).all()
    assert (ds["length"].values[static] > 0).all()
    for k, e in enumerate(ds["eps"].values):
        assert ds["Q_s"].values[0, k] == pytest.approx(
            steady.stalling_threshold(BASE.replace(eps=float(e))).Q_s, rel=1e-9)


def test_direct_boundary_separates_static_states_from_forward_waves():
    """Q_s(eps) traced by continuation: just below it a static state exists, just above it
    the travelling wave moves forward (V > 0), each found by its own solver."""
    eps = np.array([1e-3, 0.1, 10.0])
    direct = stalling_boundary(BASE, eps, "full")
    assert (direct["status"].values >= 0).all()
    for e, qs in zip(eps, direct["Q_s"].values, strict=True):
        p = BASE.replace(eps=float(e))
        below = steady.solve_static(p.replace(Q=float(qs - 1e-3)))
        above = steady.solve_travelling_wave(p.replace(Q=float(qs + 1e-3)))
        assert below.success and 0 < below.length < math.inf
        assert above.success and above.velocity > 0
        cold = steady.stalling_threshold(p)
        assert qs == pytest.approx(cold.Q_s, abs=1e-10)


def test_metamodel_exponent_fitted_to_the_full_boundary():
    eps = np.logspace(-3, 1, 7)
    direct = stalling_boundary(BASE, eps, "full")
    fit = fit_exponent(BASE, eps, direct["Q_s"].values)
    assert fit.status.success and 0.05 < fit.m < 0.6
    assert fit.rms < 0.1 * (BASE.Qc - BASE.Qmu)


@pytest.mark.slow
def test_simulate_method_agrees_with_the_direct_threshold(tmp_path):
    pts = Points(BASE, {"Q": (-0.2, 0.1), "eps": (1.0, 1.0)})
    s = run_sweep(pts, "simulation", tmp_path / "s.zarr", workers=1, chunk_points=1)
    ds = open_dataset(tmp_path / "s.zarr").load()
    assert s.complete
    assert list(ds["state"].values.astype(object)) == ["collapse", "motile"]
    assert ds["velocity"].values[1] > 0 and math.isinf(ds["length"].values[1])
    assert ds["Q_s"].values[1] < 0.1
