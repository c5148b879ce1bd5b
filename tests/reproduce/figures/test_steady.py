"""The figure of the steady solvers is registered and draws its three panels."""

from __future__ import annotations

import numpy as np

from neurogel.reproduce.figures import FIGURES


def test_steady_figure_draws_three_panels_with_finite_data():
    spec = FIGURES["steady"]
    assert "stalling threshold" in spec.caption
    fig = spec.make(True)
    axes = fig.get_axes()
    assert len(axes) == 3
    for ax in axes:
        lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]
        assert lines and all(np.isfinite(ln.get_ydata()).all() for ln in lines)
    rates = [ln.get_ydata() for ln in axes[2].get_lines()]
    assert all(np.all(r > 0) for r in rates)  # every static state sampled is stable
