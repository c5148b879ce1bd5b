"""The one palette: every figure and the explorer draw the states in its colours."""

from __future__ import annotations

import numpy as np
from matplotlib.colors import to_hex

from neurogel.plotting import (
    STATE_COLOURS,
    STATE_LINE_COLOURS,
    STATE_ORDER,
    cell_edges,
    colour_of,
    group_label,
    state_cmap,
    state_patches,
)
from neurogel.results import State


def test_one_colour_per_state_and_distinct():
    assert set(STATE_COLOURS) == set(STATE_ORDER) == {s.value for s in State}
    assert len(set(STATE_COLOURS.values())) == len(STATE_COLOURS)
    assert set(STATE_LINE_COLOURS) == set(STATE_COLOURS)
    assert colour_of(State.STATIC) == colour_of("static") == STATE_COLOURS["static"]


def test_cmap_and_patches_follow_the_palette():
    cmap, norm = state_cmap(("collapse", "static", "motile"))
    assert [to_hex(cmap(norm(k))) for k in range(3)] == [
        STATE_COLOURS[s] for s in ("collapse", "static", "motile")]
    (patch,) = state_patches(["motile"])
    assert to_hex(patch.get_facecolor()) == STATE_COLOURS["motile"]
    assert patch.get_label() == "motile"


def test_explorer_uses_the_palette():
    from neurogel.explorer import plots

    assert {st.value: c for st, c in plots.STATE_COLOURS.items()} == {
        s: STATE_COLOURS[s] for s in ("collapse", "static", "motile")}


def test_figures_use_the_palette():
    from neurogel.reproduce.figures import fig5a

    # every figure's legends and state maps: tests/reproduce/figures/test_palette_and_legends.py
    assert fig5a.PHASES == {s: STATE_COLOURS[s] for s in STATE_ORDER}


def test_edges_and_labels():
    assert np.allclose(cell_edges([1.0, 10.0, 100.0], log=True),
                       [0.316227766, 3.16227766, 31.6227766, 316.227766])
    assert group_label("eps").endswith("[1]") and group_label("Q_gc") == "Q_gc [1]"
