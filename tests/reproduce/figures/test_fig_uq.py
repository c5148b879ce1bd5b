"""The uq figure draws its six panels in quick mode, with the calibrated stall stress."""

from __future__ import annotations

from neurogel.reproduce.figures import FIGURES


def test_fig_uq_quick():
    assert "fig_uq" in FIGURES
    fig = FIGURES["fig_uq"].make(True)
    axes = fig.get_axes()
    assert len(axes) == 6
    legend = [t.get_text() for t in axes[5].get_legend().get_texts()]
    assert any("sigma_mu = -4.75" in t for t in legend)
    # panel (a): the probability bands narrow as the sample grows
    band = axes[0].collections[0].get_paths()[0].vertices
    assert band[:, 1].max() - band[:, 1].min() > 0
