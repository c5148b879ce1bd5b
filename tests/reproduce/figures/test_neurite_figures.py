"""Figures 6-8 and the towing figure: registered, drawn quickly, with the marked points."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.reproduce.figures import FIGURES


@pytest.mark.parametrize("name", ["fig6", "fig7", "fig8", "towing"])
def test_registered_and_drawn_quickly(name):
    spec = FIGURES[name]
    fig = spec.make(True)
    axes = fig.get_axes()
    assert len(axes) == 2 and spec.caption
    if name != "towing":
        for ax in axes:
            mesh = ax.collections[0].get_array()
            assert {1, 2} <= set(np.unique(mesh))  # static and motile regions present
            texts = [t.get_text() for t in ax.texts]
            assert "default" in texts
    else:
        assert "F_mu = 7.07 pN" in axes[0].get_title()
