"""The Bokeh figures of the explorer page; they draw the sources they are given and compute
nothing (the page replaces the sources' data on each change).

State colours are shared by the phase diagram and the load axis.
"""

from __future__ import annotations

from bokeh.models import ColumnDataSource, DataRange1d, LabelSet, LinearAxis, Range1d
from bokeh.plotting import figure

from ..plotting import cell_edges as edges
from ..plotting import colour_of
from ..results import STATE_CODES, State
from .planes import INVALID

__all__ = ["STATE_COLOURS", "LEGEND", "phase_figure", "loads_figure", "track_figure",
           "profile_figure", "edges"]

#: Colours of the states in every view (the package palette, :mod:`neurogel.plotting`).
STATE_COLOURS = {st: colour_of(st) for st in (State.COLLAPSE, State.STATIC, State.MOTILE)}
_INVALID = colour_of(State.FAILED)
_UNDECIDED = colour_of(State.UNDECIDED)
#: Fill colour of each code of a phase diagram (the states' codes, undecided points, failed
#: solves and INVALID inputs; a pending point is not drawn).
CODE_COLOURS = {INVALID: _INVALID, STATE_CODES[State.FAILED]: _INVALID,
                STATE_CODES[State.UNDECIDED]: _UNDECIDED,
                **{STATE_CODES[st]: c for st, c in STATE_COLOURS.items()}}

#: HTML legend of the phase diagram.
LEGEND = " ".join(
    f'<span style="background:{c};padding:0 0.6em;margin-left:0.8em">&nbsp;</span> {n}'
    for n, c in (("collapse", STATE_COLOURS[State.COLLAPSE]),
                 ("static", STATE_COLOURS[State.STATIC]),
                 ("motile", STATE_COLOURS[State.MOTILE]),
                 ("undecided (at a threshold)", _UNDECIDED), ("invalid or failed", _INVALID))
) + " &nbsp; ★ current point (untreated values; drugs act on top)"


def phase_figure(cells: dict[int, ColumnDataSource], point: ColumnDataSource,
                 log_x: bool = False, log_y: bool = False) -> figure:
    """Phase diagram: one source of cells (``left, right, bottom, top``) per state code of
    :data:`~neurogel.results.STATE_CODES` (and :data:`~neurogel.explorer.planes.INVALID`), and
    the current point (``x, y``)."""
    fig = figure(width=520, height=420, title="phase diagram",
                 x_axis_type="log" if log_x else "linear",
                 y_axis_type="log" if log_y else "linear", toolbar_location="above",
                 tools="pan,wheel_zoom,box_zoom,reset,save")
    for code, src in cells.items():
        fig.quad(left="left", right="right", bottom="bottom", top="top", source=src,
                 fill_color=CODE_COLOURS[code], line_color=None)
    fig.scatter("x", "y", source=point, marker="star", size=18, fill_color="black",
                line_color="white")
    return fig


def loads_figure(bands: ColumnDataSource, loads: ColumnDataSource) -> figure:
    """The loads on one axis: coloured state bands (``left, right, colour``) and labelled
    markers (``x, y, name, colour``)."""
    fig = figure(width=520, height=170, title="the three loads", y_range=Range1d(0, 1),
                 x_range=Range1d(0, 1), toolbar_location=None, tools="")
    fig.yaxis.visible = False
    fig.ygrid.visible = False
    fig.quad(left="left", right="right", bottom=0, top=1, source=bands, fill_color="colour",
             fill_alpha=0.35, line_color=None)
    fig.scatter("x", "y", source=loads, size=12, fill_color="colour", line_color="black",
                marker="diamond")
    fig.add_layout(LabelSet(x="x", y="y", text="name", source=loads, x_offset=6,
                            y_offset=-6, text_font_size="10pt"))
    return fig


def track_figure(track: ColumnDataSource) -> figure:
    """Tip position ``l`` against ``t``."""
    fig = figure(width=520, height=230, title="tip position l(t)", toolbar_location=None,
                 tools="")
    fig.line("t", "l", source=track, line_width=2)
    return fig


def profile_figure(profile: ColumnDataSource) -> figure:
    """Density ``rho`` (left axis) and microtubule velocity ``v_mu`` (right axis) against
    ``x``."""
    fig = figure(width=520, height=230, title="microtubule density and velocity along x",
                 toolbar_location=None, tools="")
    fig.line("x", "rho", source=profile, line_width=2, legend_label="ρ")
    v_line = fig.line("x", "v_mu", source=profile, line_width=2, color="#d95f02",
                      legend_label="vμ (right axis)", y_range_name="v")
    fig.extra_y_ranges = {"v": DataRange1d(renderers=[v_line])}
    fig.add_layout(LinearAxis(y_range_name="v", axis_label="vμ"), "right")
    fig.legend.location = "center_left"
    return fig
