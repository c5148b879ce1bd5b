"""Whole-neurite planes by the sweep engine: a plane kept in memory is the stored plane."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.neurite.plane import sweep_plane
from neurogel.parameters import PAPER_DEFAULTS


@pytest.mark.parametrize("route", ["full", "metamodel"])
def test_plane_in_memory_equals_the_plane_of_a_zarr_store(tmp_path, route):
    x, y = ("vp", np.linspace(0.0, 0.3, 5)), ("Qc", np.linspace(0.0, 0.5, 4))
    memory = sweep_plane(PAPER_DEFAULTS, x, y, route, workers=1)
    stored = sweep_plane(PAPER_DEFAULTS, x, y, route, store=tmp_path / "plane.zarr", workers=1)
    assert memory.state.dims == stored.state.dims == ("Qc", "vp")
    def stamped(attrs):
        return {k: v for k, v in attrs.items() if k != "created"}  # the second it was made

    assert stamped(memory.attrs) == stamped(stored.attrs)
    assert set(memory.data_vars) == set(stored.data_vars)
    for name in memory.data_vars:
        if name == "wall_time":
            continue
        a, b = memory[name].values, stored[name].values
        if a.dtype.kind in "fiub" and b.dtype.kind in "fiub":
            np.testing.assert_array_equal(a, b)
        else:
            assert [str(v) for v in a.ravel()] == [str(v) for v in b.ravel()], name
        assert memory[name].attrs == stored[name].attrs
    assert set(memory.state.values.ravel()) >= {"collapse", "motile"}


def test_points_sharing_an_axoplasm_continue_their_waves_to_the_same_states(
        collocation_calls):
    """Along vp (the growth cone only) the points of a block share one wave branch: the same
    states and velocities as each point solved alone, with far fewer Newton residuals."""
    from neurogel.neurite.whole import solve_neurite_full

    calls = collocation_calls("residual")
    vp, qc = np.linspace(0.0, 0.3, 49), np.array([0.3])
    plane = sweep_plane(PAPER_DEFAULTS, ("vp", vp), ("Qc", qc), "full", workers=1)
    shared = calls["residual"]
    motile = 0
    for j, c in enumerate(qc):
        for i, v in enumerate(vp):
            alone = solve_neurite_full(PAPER_DEFAULTS.replace(vp=float(v), Qc=float(c)))
            assert str(plane.state.values[j, i]) == alone.state.state.value
            if alone.state.state.value == "motile":
                motile += 1
                assert float(plane.velocity.values[j, i]) == pytest.approx(
                    alone.state.velocity, rel=0.0, abs=1e-10)
    assert motile >= 10
    assert shared < 0.6 * (calls["residual"] - shared)
