"""No text of a reproduced figure covers another: checked on every registered figure drawn
as ``neurogel reproduce --quick`` draws it, and the checker itself on known cases."""

from __future__ import annotations

import pytest
from matplotlib.figure import Figure

from neurogel.plotting import overlapping_texts
from neurogel.reproduce.figures import FIGURES


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_no_text_overlaps_another(name, quick_figure):
    fig = quick_figure(name)
    assert overlapping_texts(fig) == []


def test_checker_sees_an_overlap():
    fig = Figure(figsize=(3, 2))
    ax = fig.subplots()
    ax.text(0.5, 0.5, "first label", transform=ax.transAxes)
    extra = ax.text(0.52, 0.5, "second label", transform=ax.transAxes)
    ax.text(0.1, 0.1, "apart", transform=ax.transAxes)
    assert overlapping_texts(fig) == [("first label", "second label")]
    extra.remove()
    assert overlapping_texts(fig) == []


def test_ticks_outside_the_view_are_not_counted():
    fig = Figure(figsize=(3, 2))
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1])
    ax.set_xticks([-5.0, 0.0, 1.0, 7.0])
    ax.set_xlim(0, 1)
    assert overlapping_texts(fig) == []


def test_the_layout_without_rasterising_gives_the_extents_of_a_draw():
    """The checker lays a figure out without drawing its pixels: every text has the extent
    a full Agg draw gives it."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    from neurogel.plotting import _renderer, visible_texts

    def figure() -> Figure:
        fig = Figure(figsize=(4, 3))
        ax = fig.subplots()
        ax.plot([0, 1], [0, 2], label="a line")
        ax.set_title("title")
        ax.legend()
        ax.text(0.3, 0.6, "a label", transform=ax.transAxes)
        fig.tight_layout()
        return fig

    laid_out = figure()
    renderer = _renderer(laid_out)
    drawn = figure()
    FigureCanvasAgg(drawn).draw()
    ours = [(t.get_text(), t.get_window_extent(renderer).bounds)
            for t in visible_texts(laid_out)]
    theirs = [(t.get_text(), t.get_window_extent(drawn.canvas.get_renderer()).bounds)
              for t in visible_texts(drawn)]
    assert ours == theirs and len(ours) > 5
