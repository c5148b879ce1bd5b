"""Every figure colours its states from the one palette, and no legend sits on a curve."""

from __future__ import annotations

import re

import numpy as np
import pytest
from matplotlib.collections import QuadMesh
from matplotlib.colors import to_hex
from matplotlib.lines import Line2D
from matplotlib.path import Path

from neurogel.plotting import STATE_COLOURS, STATE_LINE_COLOURS, _renderer
from neurogel.reproduce.figures import FIGURES

#: A legend entry about a state names it, not as "static length" (a quantity).
_STATE = re.compile(r"\b(collapse|static|motile|undecided|failed)\b(?! length)")


def _palette(state: str) -> set[str]:
    return {STATE_COLOURS[state], STATE_LINE_COLOURS[state]}


def _handle_colours(handle) -> set[str]:
    """The colours a legend handle shows (line, marker face, patch face), alpha left out."""
    if isinstance(handle, Line2D):
        colours = [handle.get_color(), handle.get_markerfacecolor()]
    else:
        colours = [handle.get_facecolor()]
    return {to_hex(c, keep_alpha=False) for c in colours if c is not None and c != "none"}


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_states_have_the_palette_colours(name, quick_figure):
    fig = quick_figure(name)
    named = 0
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend()] + list(fig.legends)
    for legend in legends:
        for handle, text in zip(legend.legend_handles, legend.get_texts(), strict=True):
            states = set(_STATE.findall(text.get_text()))
            if len(states) == 1:
                state = states.pop()
                assert _handle_colours(handle) & _palette(state), (text.get_text(), state)
                named += 1
    for ax in fig.axes:
        for mesh in (c for c in ax.collections if isinstance(c, QuadMesh)):
            if mesh.get_cmap().N <= len(STATE_COLOURS):   # a map of state codes
                colours = {to_hex(mesh.get_cmap()(k)) for k in range(mesh.get_cmap().N)}
                assert colours <= set(STATE_COLOURS.values()), name
    if name in ("fig3", "fig5a", "fig6", "fig7", "fig8", "fig_motors", "fig_uq", "towing",
                "dose_response"):
        assert named, f"{name} names its states in a legend"


def test_uq_histograms_and_probabilities_in_the_palette(quick_figure):
    fig = quick_figure("fig_uq")
    probabilities, motile, static = fig.axes[:3]
    lines = {ln.get_label(): to_hex(ln.get_color()) for ln in probabilities.lines}
    assert lines == {s: STATE_LINE_COLOURS[s] for s in ("collapse", "static", "motile")}
    for ax, state in ((motile, "motile"), (static, "static")):
        bars = {to_hex(p.get_facecolor(), keep_alpha=False) for p in ax.patches}
        assert bars == {STATE_COLOURS[state]}


def _crossed_legends(fig) -> list[tuple[str, str]]:
    """(figure axes title, line label) of every line whose drawn path enters a legend's box."""
    renderer = _renderer(fig)
    out = []
    for ax in fig.axes:
        legend = ax.get_legend()
        if legend is None:
            continue
        box = legend.get_window_extent(renderer)
        for line in ax.lines:
            if line.get_linestyle() in ("None", "", " ") or len(line.get_xdata()) < 2:
                continue
            xy = line.get_transform().transform(
                np.column_stack(line.get_data()).astype(float))
            clip = ax.get_window_extent(renderer)   # what the axes show of the line
            inside = ((xy[:, 0] >= clip.x0) & (xy[:, 0] <= clip.x1)
                      & (xy[:, 1] >= clip.y0) & (xy[:, 1] <= clip.y1))
            if inside.sum() > 1 and Path(xy[inside]).intersects_bbox(box, filled=False):
                out.append((ax.get_title(), line.get_label()))
    return out


@pytest.mark.parametrize("name", ["fig3", "fig4", "fig_uq"])
def test_no_legend_box_is_crossed_by_a_curve(name, quick_figure):
    assert _crossed_legends(quick_figure(name)) == []


def test_the_crossing_check_sees_a_legend_on_a_curve():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(4, 3))
    ax = fig.subplots()
    ax.plot([0, 1], [0.9, 0.9], label="through the legend")
    ax.plot([0, 1], [0.1, 0.1], label="below it")
    ax.set_ylim(0, 1)
    ax.legend(loc="upper center")
    assert _crossed_legends(fig) == [("", "through the legend")]


def test_fig3c_collapse_is_a_retraction(quick_figure):
    """Below Q_mu the neurite shortens: the collapse branch has V < 0, the static one V = 0,
    the motile one V > 0."""
    from neurogel.analytic import metamodel
    from neurogel.parameters import Dimensionless

    ax = quick_figure("fig3").axes[2]
    branch = {ln.get_label().split(":")[0].split(",")[0]: ln for ln in ax.lines
              if not ln.get_label().startswith("_")}
    q, v = (np.asarray(a, dtype=float) for a in branch["collapse"].get_data())
    p = Dimensionless()
    assert q.size > 2 and (q < p.Qmu).all() and (v < 0).all()
    # the long-neurite retraction: the front law's slope continued below Q_s
    np.testing.assert_allclose(v, metamodel.axoplasm_slope(p) * (q - metamodel.threshold(p)),
                               rtol=1e-12)
    assert (np.asarray(branch["static"].get_ydata()) == 0).all()
    assert (np.asarray(branch["motile"].get_ydata())[1:] > 0).all()
