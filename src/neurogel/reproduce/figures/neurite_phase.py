"""Whole-neurite phase diagrams (Figs. 6-8): states, contours and dose paths of the drugs.

The states, static lengths and velocities are computed on the full model (the growth cone
coupled to the steady axoplasm, :func:`neurogel.neurite.whole.solve_neurite_full`) over the
whole plane by the sweep engine (:mod:`neurogel.neurite.plane`: resumable zarr store, local
processes or Dask); the meta-model's boundaries and contours are drawn dashed beside them.
Contour levels follow a 1-3-10 sequence over the range of the computed values, so every part
of the plane where a state is static or motile has contours.

Drugs are drawn as *dose paths*: the treated point as the dose rises from 0 to its top
(:func:`neurogel.neurite.dose_response.treated`), ending in a marker whose fill is the state
the full model gives there; every path, marker, band and line has a legend entry and legends
sit outside the axes.  A state boundary is drawn only where it separates two states by the
state rule (:func:`boundary_lines`: no Q_gc = Q_s line inside the collapse).  The full
model's contours are labelled once the figure is laid out, on its final scales, along their
lines where nothing else crosses the label (:mod:`.contour_labels`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr
from contourpy import contour_generator
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from ...neurite.dose_response import treated
from ...neurite.plane import sweep_plane
from ...neurite.whole import neurite_state
from ...parameters import Dimensionless
from ...physical import PAPER_PHYSICAL
from ...plotting import (
    cell_edges,
    colour_of,
    group_label,
    state_cmap,
    state_patches,
)
from ...results import STATE_CODES, STATE_NAMES, State, classify
from ...treatments import REGIME_SWITCH
from ..pool import sweep_workers
from .contour_labels import Labelling, label_contours

__all__ = ["Path2D", "PhaseAxes", "HIGH", "BOUNDARIES", "grid_size", "phase_sweep",
           "nice_levels", "separates", "boundary_lines", "draw_panel", "phase_panel", "finish"]

#: First dose of the high concentration of the drugs that switch regime.
HIGH = float(np.nextafter(REGIME_SWITCH, 1.0))


def grid_size(quick: bool) -> int:
    """Points per axis of a phase panel: 15 with ``quick``, 49 otherwise."""
    return 15 if quick else 49

_CODE = {s.value: c for s, c in STATE_CODES.items()}
_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "h")
_V_COLOUR, _L_COLOUR = "k", "#2c5d8f"


@dataclass(frozen=True)
class PhaseAxes:
    """The two swept groups of a panel: names, values and whether each axis is logarithmic."""

    x: str
    x_values: np.ndarray
    y: str
    y_values: np.ndarray
    x_log: bool = False
    y_log: bool = False


@dataclass(frozen=True)
class Path2D:
    """A drug regimen drawn as a dose path: ``drugs`` all at each dose of ``[lo, hi]``."""

    label: str
    drugs: tuple[str, ...]
    lo: float = 0.0
    hi: float = 1.0


def phase_sweep(base: Dimensionless, axes: PhaseAxes, route: str = "full",
                store: Path | None = None, workers: int | None = None,
                scheduler: str | None = None, dask_workers: int | None = None) -> xr.Dataset:
    """The plane of ``axes`` by :func:`neurogel.neurite.plane.sweep_plane` (same options)."""
    return sweep_plane(base, (axes.x, axes.x_values), (axes.y, axes.y_values), route, store,
                       workers, scheduler, dask_workers)


def nice_levels(values: np.ndarray, per_decade: Sequence[float] = (1.0, 3.0)) -> list[float]:
    """Levels ``1, 3, 10, 30, ...`` times powers of ten strictly inside the range of the
    finite positive ``values`` (at most eight, thinned evenly).

    Examples
    --------
    >>> nice_levels(np.array([0.05, 2.0, np.inf]))
    [0.1, 0.3, 1.0]
    """
    v = values[np.isfinite(values) & (values > 0)]
    if v.size < 2 or v.min() == v.max():
        return []
    lo, hi = float(v.min()), float(v.max())
    levels = [m * 10.0 ** e for e in range(math.floor(math.log10(lo)) - 1,
                                           math.ceil(math.log10(hi)) + 1)
              for m in per_decade if lo < m * 10.0 ** e < hi]
    if len(levels) > 8:
        levels = levels[::math.ceil(len(levels) / 8)]
    return [float(f"{x:.3g}") for x in levels]


def _codes(ds: xr.Dataset) -> np.ndarray:
    """Codes of :data:`neurogel.results.STATE_CODES` (an unknown name counts as failed)."""
    names = np.asarray(ds.state.values, dtype=object)
    failed = STATE_CODES[State.FAILED]
    return np.vectorize(lambda s: _CODE.get(str(s), failed), otypes=[int])(names)


#: Contoured fields: the state where each is defined, its Table I scale, colour and unit.
_FIELDS = {"velocity": ("motile", "velocity", _V_COLOUR, "um/h"),
           "length": ("static", "length", _L_COLOUR, "um")}


def _physical(ds: xr.Dataset, name: str) -> np.ndarray:
    """``velocity`` (um/h) or ``length`` (um) where its state holds, NaN elsewhere."""
    state, scale, _, _ = _FIELDS[name]
    keep = _codes(ds) == _CODE[state]
    factor = getattr(PAPER_PHYSICAL.scales, scale).magnitude
    return np.where(keep, ds[name].values.astype(float), np.nan) * factor


def _contours(ax: Axes, x: np.ndarray, y: np.ndarray, ds: xr.Dataset, levels: dict[str, list],
              dashed: bool) -> list[Labelling]:
    """Velocity (um/h) and static-length (um) contours (``gid`` ``"velocity, full model"``...);
    returns the full model's, to be labelled by :func:`finish`."""
    jobs = []
    for name, (_, _, colour, unit) in _FIELDS.items():
        field = _physical(ds, name)
        lv = levels[name]
        if not lv or np.isfinite(field).sum() < 4:
            continue
        cs = ax.contour(x, y, field, levels=lv, colors=colour, linewidths=0.8,
                        linestyles="--" if dashed else "-")
        cs.set_gid(f"{name}, {'meta-model' if dashed else 'full model'}")
        if not dashed:
            jobs.append(Labelling(cs, f"%g {unit}"))
    return jobs


#: The state-change lines: the zero line of ``Q_gc - load`` for each load, with the other
#: load, whose crossing along the line is where the line may stop being a boundary.
BOUNDARIES: dict[str, str] = {"Q_mu": "Q_s", "Q_s": "Q_mu"}


def separates(q_mu: np.ndarray, q_s: np.ndarray, q: np.ndarray) -> np.ndarray:
    """True where the state rule (:func:`neurogel.results.classify`, the one owner) gives
    different states just below and just above the load ``q``, the stall loads being
    ``q_mu`` and ``q_s``: where the line ``Q_gc = q`` is a state boundary."""
    out = np.zeros(np.shape(q), dtype=bool)
    for k, (mu, qs, load) in enumerate(zip(q_mu, q_s, q, strict=True)):
        step = 1e-9 * max(1.0, abs(load))
        out[k] = classify(mu, qs, load - step) is not classify(mu, qs, load + step)
    return out


def _crossing(p: np.ndarray, q: np.ndarray, mp: float, mq: float) -> np.ndarray:
    """The point of the segment ``p -> q`` where a margin linear along it, ``mp`` at ``p`` and
    ``mq`` at ``q``, is zero."""
    return p + (q - p) * (mp / (mp - mq))


def _cut(line: np.ndarray, keep: np.ndarray, other: np.ndarray, k: int) -> list[np.ndarray]:
    """Where the segment ``k-1 -> k`` passes from kept to dropped or back: the point where
    the other load's margin ``other`` crosses zero on it (the triple point), if it does."""
    a, b = other[k - 1], other[k]
    if np.isfinite(a) and np.isfinite(b) and a * b < 0:
        return [_crossing(line[k - 1], line[k], a, b)]
    return []


def _clip(line: np.ndarray, keep: np.ndarray, other: np.ndarray) -> list[np.ndarray]:
    """The runs of a polyline's vertices where ``keep`` holds, each end carried to the point
    where ``other`` (a margin linear along each segment) crosses zero next to it."""
    parts, current = [], []
    for k in range(len(line)):
        if keep[k]:
            if not current and k > 0:
                current += _cut(line, keep, other, k)
            current.append(line[k])
        elif current:
            current += _cut(line, keep, other, k)
            parts.append(np.array(current))
            current = []
    if current:
        parts.append(np.array(current))
    return [p for p in parts if len(p) > 1]


def _bilinear(x: np.ndarray, y: np.ndarray, field: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """``field`` (rows along ``y``, columns along ``x``) interpolated bilinearly at ``pts``; on
    a cell edge, where the contour's vertices lie, it is linear along the edge."""
    from scipy.interpolate import RegularGridInterpolator

    f = RegularGridInterpolator((y, x), field, method="linear", bounds_error=False)
    return f(pts[:, ::-1])


def boundary_lines(x: np.ndarray, y: np.ndarray, ds: xr.Dataset
                   ) -> dict[str, list[np.ndarray]]:
    """The state boundaries as polylines in the plane's coordinates (one entry per load of
    :data:`BOUNDARIES`), each only where it is a boundary.

    The zero line of ``Q_gc - load`` is traced on the grid (as ``contour`` traces it); at its
    vertices the loads are interpolated and :func:`separates` keeps those where the states on
    the two sides differ; a kept run ends where the other load crosses the line.  (With
    ``Q_mu < Q_s`` both lines are boundaries; where ``Q_s < Q_mu`` the state rule decides
    which of them still is.)
    """
    q_gc = ds.Q_gc.values.astype(float)
    loads = {name: ds[name].values.astype(float) for name in BOUNDARIES}
    out: dict[str, list[np.ndarray]] = {}
    for load, other in BOUNDARIES.items():
        margin = q_gc - loads[load]
        finite = margin[np.isfinite(margin)]
        out[load] = []
        if not (finite.size and finite.min() < 0 < finite.max()):
            continue
        for line in contour_generator(x, y, np.ma.masked_invalid(margin)).lines(0.0):
            line = np.asarray(line)
            at = {name: _bilinear(x, y, v, line) for name, v in loads.items()}
            keep = separates(at["Q_mu"], at["Q_s"], at[load])
            crossing = _bilinear(x, y, q_gc - loads[other], line)
            out[load] += _clip(line, keep, crossing)
    return out


def _boundaries(ax: Axes, x: np.ndarray, y: np.ndarray, ds: xr.Dataset,
                dashed: bool) -> None:
    """Draw :func:`boundary_lines` (``gid`` ``"boundary Q_s, full model"``...)."""
    route = "meta-model" if dashed else "full model"
    for load, lines in boundary_lines(x, y, ds).items():
        for line in lines:
            ax.plot(line[:, 0], line[:, 1], color="k", lw=1.2 if dashed else 1.8,
                    ls="--" if dashed else "-", gid=f"boundary {load}, {route}")


def draw_panel(ax: Axes, base: Dimensionless, axes: PhaseAxes, full: xr.Dataset,
               meta: xr.Dataset, paths: Sequence[Path2D], title: str) -> list[Labelling]:
    """Draw one panel: full-model states and contours, the meta-model's dashed, the dose
    paths; returns the contour sets :func:`finish` labels."""
    x, y = axes.x_values, axes.y_values
    if axes.x_log:
        ax.set_xscale("log")
    if axes.y_log:
        ax.set_yscale("log")
    codes = _codes(full)
    cmap, norm = state_cmap(STATE_NAMES)
    ax.pcolormesh(cell_edges(x, axes.x_log), cell_edges(y, axes.y_log), codes, cmap=cmap,
                  norm=norm, shading="flat", rasterized=True)
    levels = {name: nice_levels(_physical(full, name)) for name in _FIELDS}
    jobs = _contours(ax, x, y, full, levels, dashed=False)
    _contours(ax, x, y, meta, levels, dashed=True)
    _boundaries(ax, x, y, full, dashed=False)
    _boundaries(ax, x, y, meta, dashed=True)
    xlim, ylim = (x.min(), x.max()), (y.min(), y.max())
    handles = _dose_paths(ax, base, axes, paths)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_xlabel(group_label(axes.x))
    ax.set_ylabel(group_label(axes.y))
    ax.set_title(title, fontsize=9)
    present = [st for st in STATE_NAMES if (_CODE[st] == codes).any()]
    styles = [
        Line2D([], [], color="k", lw=1.8, label="state boundary, full model"),
        Line2D([], [], color="k", lw=1.2, ls="--", label="state boundary, meta-model"),
        Line2D([], [], color=_V_COLOUR, lw=0.8,
               label="velocity (um/h): full solid, meta dashed"),
        Line2D([], [], color=_L_COLOUR, lw=0.8,
               label="static length (um): full solid, meta dashed"),
    ]
    ax.legend(handles=state_patches(present) + styles + handles, fontsize=6, ncol=2,
              loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    return jobs


def _dose_paths(ax: Axes, base: Dimensionless, axes: PhaseAxes,
                paths: Sequence[Path2D]) -> list:
    """Dose paths with their end markers; returns legend handles."""
    bx, by = getattr(base, axes.x), getattr(base, axes.y)
    ax.plot(bx, by, marker="*", color="k", mec="w", ms=12, ls="none", zorder=6)
    handles = [Line2D([], [], marker="*", color="k", mec="w", ms=10, ls="none",
                      label="untreated")]
    for k, path in enumerate(paths):
        doses = np.linspace(path.lo, path.hi, 21)
        pts = [treated(base, path.drugs, float(d)) for d in doses]
        xs, ys = [getattr(p, axes.x) for p in pts], [getattr(p, axes.y) for p in pts]
        end = pts[-1]
        state = neurite_state(end, "full").state
        marker = _MARKERS[k % len(_MARKERS)]
        ax.plot(xs, ys, color="k", lw=0.9, alpha=0.8, zorder=5)
        ax.plot(xs[-1], ys[-1], marker=marker, ms=7, ls="none", mfc=colour_of(state),
                mec="k", zorder=6)
        off = [f"{n} x{getattr(end, n) / getattr(base, n):.2g}" for n in Dimensionless.names()
               if n not in (axes.x, axes.y) and getattr(end, n) != getattr(base, n)
               and getattr(base, n) != 0]
        text = f"{path.label}, dose {path.hi:g}: {state.value}"
        if off:
            text += f" (also {', '.join(off)})"
        handles.append(Line2D([], [], color="k", lw=0.9, marker=marker, mfc=colour_of(state),
                              mec="k", label=text))
    return handles


def phase_panel(ax: Axes, base: Dimensionless, axes: PhaseAxes, paths: Sequence[Path2D],
                title: str, quick: bool) -> list[Labelling]:
    """Sweep both routes over ``axes`` (:func:`neurogel.reproduce.pool.sweep_workers`
    processes) and draw the panel."""
    full = phase_sweep(base, axes, "full", workers=sweep_workers(quick))
    meta = phase_sweep(base, axes, "metamodel", workers=1)
    return draw_panel(ax, base, axes, full, meta, paths, title)


def finish(fig: Figure, jobs: Sequence[Labelling]) -> Figure:
    """Lay out ``fig``, then label the contour sets ``jobs`` on the final scales and sizes
    (:func:`neurogel.reproduce.figures.contour_labels.label_contours`)."""
    fig.tight_layout()
    for ax in fig.axes:
        mine = [job for job in jobs if job.contours.axes is ax]
        if mine:
            label_contours(ax, mine)
    return fig
