"""Per-point classification and the velocity-force relation of the full model."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.axoplasm import classify_steady, stalling_threshold, velocity_force
from neurogel.axoplasm.steady import solve_static, solve_travelling_wave
from neurogel.parameters import Dimensionless
from neurogel.results import State


def test_three_states_at_the_paper_defaults():
    p = Dimensionless()
    Q_s = stalling_threshold(p).Q_s
    collapse = classify_steady(p.replace(Q=0.0), Q_s=Q_s)
    static = classify_steady(p.replace(Q=0.04), Q_s=Q_s)
    motile = classify_steady(p.replace(Q=Q_s + 0.01), Q_s=Q_s)
    assert (collapse.state, collapse.length, collapse.velocity) == (State.COLLAPSE, 0.0, 0.0)
    assert static.state is State.STATIC and static.velocity == 0.0
    assert static.length == pytest.approx(solve_static(p.replace(Q=0.04)).length, rel=1e-12)
    assert motile.state is State.MOTILE and motile.length == math.inf
    assert motile.velocity == pytest.approx(
        solve_travelling_wave(p.replace(Q=Q_s + 0.01)).velocity, rel=1e-12)
    assert all(c.success and c.Q_s == Q_s for c in (collapse, static, motile))


def test_threshold_is_computed_when_not_given():
    p = Dimensionless(eps=1.0, Q=0.05)
    c = classify_steady(p)
    assert c.Q_s == pytest.approx(stalling_threshold(p).Q_s, rel=1e-12)
    with pytest.raises(ValueError, match="Q_s"):
        classify_steady(p, Q_s=math.nan)


def test_velocity_force_dataset_has_both_thresholds():
    p = Dimensionless(eps=1e-2)
    Q_s = stalling_threshold(p).Q_s
    loads = np.array([p.Qmu - 0.01, 0.5 * (p.Qmu + Q_s), Q_s + 1e-3, 0.4])
    ds = velocity_force(p, loads)
    assert list(ds.state.values) == ["collapse", "static", "motile", "motile"]
    assert ds.attrs["Q_mu"] == p.Qmu and ds.attrs["Q_s"] == pytest.approx(Q_s, rel=1e-12)
    wave = ds.wave_velocity.values
    assert wave[0] < 0 and wave[1] < 0 and 0 < wave[2] < wave[3]
    assert np.array_equal(ds.velocity.values[2:], wave[2:])
    assert ds.velocity.values[1] == 0.0 and ds.length.values[0] == 0.0
    assert np.isfinite(ds.length.values[1]) and np.isinf(ds.length.values[3])
    assert np.all(ds.status.values >= 0) and "neurogel_version" in ds.attrs
    with pytest.raises(ValueError, match="Q_values"):
        velocity_force(p, [])
