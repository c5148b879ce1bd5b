"""Whole-neurite phase diagrams (Figs. 6-8): states, contours and dose paths of the drugs.

The states, static lengths and velocities are computed on the full model (the growth cone
coupled to the steady axoplasm, :func:`neurogel.neurite.whole.solve_neurite_full`) over the
whole plane by the sweep engine (:mod:`neurogel.neurite.plane`: resumable zarr store, local
processes or Dask); the meta-model's boundaries and contours are drawn dashed beside them.
Contour levels follow a 1-3-10 sequence over the range of the computed values, so every part
of the plane where a state is static or motile has contours.

Drugs are drawn as *dose paths*: the treated point as the dose rises from 0 to its top
(:func:`neurogel.neurite.dose_response.treated`), ending in a marker whose fill is the state
the full model gives there; every path, marker, band and line has a legend entry, legends sit
outside the axes, and contour labels that would cover another text are dropped
(:func:`neurogel.plotting.drop_overlapping`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr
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
    drop_overlapping,
    group_label,
    state_cmap,
    state_patches,
)
from ...results import STATE_CODES, STATE_NAMES, State
from ...treatments import REGIME_SWITCH
from ..pool import sweep_workers

__all__ = ["Path2D", "PhaseAxes", "HIGH", "grid_size", "phase_sweep",
           "nice_levels", "draw_panel", "phase_panel", "finish"]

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
              dashed: bool) -> list:
    """Velocity (um/h) and static-length (um) contours; returns the label texts."""
    texts = []
    for name, (_, _, colour, unit) in _FIELDS.items():
        field = _physical(ds, name)
        lv = levels[name]
        if not lv or np.isfinite(field).sum() < 4:
            continue
        cs = ax.contour(x, y, field, levels=lv, colors=colour, linewidths=0.8,
                        linestyles="--" if dashed else "-")
        if not dashed:
            texts += ax.clabel(cs, fmt=f"%g {unit}", fontsize=6)
    return texts


def _boundaries(ax: Axes, x: np.ndarray, y: np.ndarray, ds: xr.Dataset,
                dashed: bool) -> None:
    """The zero lines of the state-change functions ``Q_gc - Q_mu`` (collapse) and
    ``Q_gc - Q_s`` (motility), from the loads stored at every point."""
    q_gc = ds.Q_gc.values.astype(float)
    for other in ("Q_mu", "Q_s"):
        margin = q_gc - ds[other].values.astype(float)
        finite = margin[np.isfinite(margin)]
        if finite.size and finite.min() < 0 < finite.max():
            ax.contour(x, y, margin, levels=[0.0], colors="k",
                       linewidths=1.2 if dashed else 1.8, linestyles="--" if dashed else "-")


def draw_panel(ax: Axes, base: Dimensionless, axes: PhaseAxes, full: xr.Dataset,
               meta: xr.Dataset, paths: Sequence[Path2D], title: str) -> list:
    """Draw one panel: full-model states and contours, the meta-model's dashed, the dose
    paths; returns the contour-label texts (which :func:`finish` may drop)."""
    x, y = axes.x_values, axes.y_values
    codes = _codes(full)
    cmap, norm = state_cmap(STATE_NAMES)
    ax.pcolormesh(cell_edges(x, axes.x_log), cell_edges(y, axes.y_log), codes, cmap=cmap,
                  norm=norm, shading="flat", rasterized=True)
    levels = {name: nice_levels(_physical(full, name)) for name in _FIELDS}
    texts = _contours(ax, x, y, full, levels, dashed=False)
    _contours(ax, x, y, meta, levels, dashed=True)
    _boundaries(ax, x, y, full, dashed=False)
    _boundaries(ax, x, y, meta, dashed=True)
    xlim, ylim = (x.min(), x.max()), (y.min(), y.max())
    handles = _dose_paths(ax, base, axes, paths)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    if axes.x_log:
        ax.set_xscale("log")
    if axes.y_log:
        ax.set_yscale("log")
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
    return texts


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
                title: str, quick: bool) -> list:
    """Sweep both routes over ``axes`` (:func:`neurogel.reproduce.pool.sweep_workers`
    processes) and draw the panel."""
    full = phase_sweep(base, axes, "full", workers=sweep_workers(quick))
    meta = phase_sweep(base, axes, "metamodel", workers=1)
    return draw_panel(ax, base, axes, full, meta, paths, title)


def finish(fig: Figure, texts: list) -> Figure:
    """Lay out ``fig`` and drop the contour labels that cover another text."""
    fig.tight_layout()
    drop_overlapping(fig, texts)
    return fig
