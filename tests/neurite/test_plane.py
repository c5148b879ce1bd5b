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
    assert memory.attrs == stored.attrs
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
