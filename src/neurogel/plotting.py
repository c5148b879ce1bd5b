"""The one palette of the states, used by every figure and by the explorer.

Collapse, static and motile (the three states of the paper), undecided (a simulation that
ended before its state was settled) and failed (a numerical failure) have one colour each,
chosen to stay distinct for the common colour-vision deficiencies and to leave black contours
and labels readable on top, and a darker tone of the same hue for lines on white.
Matplotlib helpers import matplotlib only when called, so the explorer (Bokeh) can use the
palette without it.  A command's ``--plot PATH`` is checked before its work by
:func:`check_figure` and written by :func:`save_figure` (PNG or PDF, by the suffix).

Examples
--------
>>> STATE_COLOURS["motile"]
'#91bfdb'
>>> colour_of(State.COLLAPSE) == STATE_COLOURS["collapse"]
True
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from .results import State

__all__ = ["STATE_COLOURS", "STATE_LINE_COLOURS", "STATE_ORDER", "GROUP_LABELS", "colour_of",
           "state_cmap", "state_patches", "legend_below", "cell_edges", "group_label",
           "visible_texts", "overlapping_texts", "FIGURE_FORMATS", "check_figure", "save_figure"]

#: Suffixes of the figures a command's ``--plot`` writes.
FIGURE_FORMATS: tuple[str, ...] = (".png", ".pdf")

#: Colour of each state, by its name (:class:`neurogel.results.State` values).
STATE_COLOURS: dict[str, str] = {
    "collapse": "#d6604d",
    "static": "#fee090",
    "motile": "#91bfdb",
    "undecided": "#bababa",
    "failed": "#4d4d4d",
}

#: Darker tone of each state for lines and markers on a white background.
STATE_LINE_COLOURS: dict[str, str] = {
    "collapse": "#b2182b",
    "static": "#b8860b",
    "motile": "#2166ac",
    "undecided": "#737373",
    "failed": "#252525",
}

#: The states in the order of the paper (collapse, static, motile), then the others.
STATE_ORDER: tuple[str, ...] = ("collapse", "static", "motile", "undecided", "failed")


#: Axis labels of the dimensionless groups (Eq. non_dim), each with its unit.
GROUP_LABELS: dict[str, str] = {
    "a": "a = zeta_c/zeta_mu, friction ratio [1]",
    "eps": "eps = eta/(tau E), viscosity ratio [1]",
    "w": "w, cortex width ratio [1]",
    "Q": "Q = sigma(l)/E, tip load [1]",
    "Qc": "Q_c = chi c/E, contractile load [1]",
    "Qmu": "Q_mu, microtubule stall load [1]",
    "vp": "v_p, polymerisation velocity [1]",
}


def cell_edges(centres: Any, log: bool) -> Any:
    """Cell edges around sorted cell centres: midpoints, geometric ones on a log axis.

    Examples
    --------
    >>> cell_edges([0.0, 1.0, 3.0], log=False).tolist()
    [-0.5, 0.5, 2.0, 4.0]
    """
    import numpy as np

    c = np.log(np.asarray(centres, dtype=float)) if log else np.asarray(centres, dtype=float)
    if c.size == 1:
        e = np.array([c[0] - 0.5, c[0] + 0.5])
    else:
        mid = 0.5 * (c[1:] + c[:-1])
        e = np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]])
    return np.exp(e) if log else e


def group_label(name: str) -> str:
    """Axis label of a dimensionless group, unit included (``[1]``: dimensionless)."""
    return GROUP_LABELS.get(name, f"{name} [1]")


def colour_of(state: State | str) -> str:
    """Colour of a state given as :class:`~neurogel.results.State` or by its name."""
    return STATE_COLOURS[State(state).value]


def state_cmap(states: Sequence[str]) -> tuple[Any, Any]:
    """Matplotlib colormap and norm mapping the integer codes ``0, 1, ...`` to the colours of
    ``states`` (code ``k`` is ``states[k]``)."""
    from matplotlib.colors import BoundaryNorm, ListedColormap

    cmap = ListedColormap([colour_of(s) for s in states])
    return cmap, BoundaryNorm([k - 0.5 for k in range(len(states) + 1)], cmap.N)


def state_patches(states: Sequence[str]) -> list[Any]:
    """Legend handles (edged patches, so a light colour stays visible) for ``states``."""
    from matplotlib.patches import Patch

    return [Patch(facecolor=colour_of(s), edgecolor="0.3", linewidth=0.5, label=s)
            for s in states]


def legend_below(ax: Any, ncol: int = 2, **kwargs: Any) -> Any:
    """The legend of ``ax`` under its x label, outside the axes, where no curve can pass
    (``kwargs`` go to :meth:`matplotlib.axes.Axes.legend`)."""
    kwargs.setdefault("fontsize", 8)
    return ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=ncol, frameon=False,
                     **kwargs)


def _renderer(fig: Any) -> Any:
    """Lay ``fig`` out as a draw does, without rasterising it (on an Agg canvas when it has
    none that renders), and return the renderer whose text extents that layout used."""
    if not hasattr(fig.canvas, "get_renderer"):
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        FigureCanvasAgg(fig)
    fig.draw_without_rendering()
    return fig.canvas.get_renderer()


def visible_texts(fig: Any) -> list[Any]:
    """The visible, non-empty text artists of ``fig`` (titles, axis and tick labels, contour
    labels, annotations, legend entries); ``fig`` must have been drawn."""
    from matplotlib.text import Text

    undrawn = _undrawn_tick_labels(fig)
    return [t for t in fig.findobj(Text)
            if t.get_visible() and t.get_text().strip() and id(t) not in undrawn
            and (t.axes is None or t.axes.get_visible())]


def _undrawn_tick_labels(fig: Any) -> set[int]:
    """Ids of the tick labels an axis holds but does not draw (ticks outside its view)."""
    out: set[int] = set()
    for ax in fig.axes:
        for axis in ax._axis_map.values():
            lo, hi = sorted(axis.get_view_interval())
            span = (hi - lo) * 1e-9
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                loc = tick.get_loc()
                if loc is None or not lo - span <= loc <= hi + span:
                    out.update((id(tick.label1), id(tick.label2)))
    return out


def _extent(text: Any, renderer: Any) -> Any:
    return text.get_window_extent(renderer)


def overlapping_texts(fig: Any, pad: float = 0.0) -> list[tuple[str, str]]:
    """Pairs of visible texts of ``fig`` whose bounding boxes intersect (by more than
    ``pad`` pixels on each side); empty when no label covers another."""
    renderer = _renderer(fig)
    texts = visible_texts(fig)
    boxes = [_extent(t, renderer).padded(-pad) for t in texts]
    out = []
    for i in range(len(texts)):
        for j in range(i + 1, len(texts)):
            if boxes[i].width > 0 and boxes[j].width > 0 and boxes[i].overlaps(boxes[j]):
                out.append((texts[i].get_text(), texts[j].get_text()))
    return out


def check_figure(path: Path | None, *, option: str = "--plot", overwrite: bool = False
                 ) -> Path | None:
    """Check a figure's path before any work: a PNG or PDF suffix, then
    :func:`neurogel.outputs.check_output`; ``None`` (no figure asked for) passes."""
    from .outputs import OutputError, check_output

    if path is None:
        return None
    if path.suffix.lower() not in FIGURE_FORMATS:
        raise OutputError(f"{option} {str(path)!r} must end in "
                          f"{' or '.join(FIGURE_FORMATS)}, got {path.suffix!r}")
    return check_output(path, option=option, overwrite=overwrite)


def save_figure(fig: Any, path: Path, *, option: str = "--plot", overwrite: bool = False
                ) -> Path:
    """Write ``fig`` to ``path`` (format by the suffix) through
    :func:`neurogel.outputs.write_output`; returns the path."""
    from .outputs import write_output

    return write_output(path, lambda tmp: fig.savefig(tmp, dpi=120), option=option,
                        overwrite=overwrite)
