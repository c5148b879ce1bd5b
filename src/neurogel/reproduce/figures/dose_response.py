"""Dose-response of the whole neurite to each drug of Table II: one panel per drug.

Velocity (um/h, left axis) and static length (um, right axis) along the dose, full model
solid and meta-model dashed (:func:`neurogel.neurite.dose_response.dose_response`); the
background is coloured by the full model's state, the strip along the top by the
meta-model's, and each located change of state is a vertical line (full solid, meta dashed)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ...neurite.dose_response import dose_response
from ...parameters import PAPER_DEFAULTS
from ...plotting import colour_of, state_patches
from ...treatments import drug_names
from .registry import register

__all__ = ["CAPTION", "draw_dose_response", "make"]

CAPTION = ("Dose-response of the neurite at the paper's defaults to each drug of Table II, "
           "dose 0 (untreated) to 1 (the full effect of neurogel.treatments): velocity (um/h, "
           "black) and static length (um, blue), full model solid and meta-model dashed; "
           "background: the full model's state, top strip: the meta-model's; vertical lines: "
           "the doses of the changes of state, located by root finding.")

_STRIP = 0.9  # the meta-model's strip starts at this fraction of the axes height
_L_COLOUR = "#2c5d8f"


def _bands(ax: Axes, ds: xr.Dataset, route: str, ymin: float, ymax: float) -> set[str]:
    """Colour the dose intervals between the route's state changes by their state."""
    r = ds.sel(route=route)
    cuts = [float(d) for d in r.change_dose.values if np.isfinite(d)]
    edges = [0.0, *sorted(cuts), 1.0]
    doses, names = r.dose.values, [str(s) for s in r.state_name.values]
    seen = set()
    for lo, hi in zip(edges, edges[1:], strict=False):
        inside = [n for d, n in zip(doses, names, strict=True) if lo <= d <= hi]
        mid = 0.5 * (lo + hi)
        state = inside[len(inside) // 2] if inside else names[int(np.argmin(abs(doses - mid)))]
        ax.axvspan(lo, hi, ymin=ymin, ymax=ymax, color=colour_of(state), lw=0)
        seen.add(state)
    for d in cuts:
        ax.axvline(d, color="k", lw=0.9, ls="-" if route == "full" else "--")
    return seen


def draw_dose_response(ax: Axes, ds: xr.Dataset, title: str) -> set[str]:
    """One panel; returns the states shown."""
    states = _bands(ax, ds, "full", 0.0, _STRIP) | _bands(ax, ds, "metamodel", _STRIP, 1.0)
    twin = ax.twinx()
    for route, ls in (("full", "-"), ("metamodel", "--")):
        r = ds.sel(route=route)
        ax.plot(r.dose, r.velocity_um_per_h, color="k", ls=ls, lw=1.3)
        length = np.where(np.isfinite(r.length_um), r.length_um, np.nan)
        twin.plot(r.dose, length, color=_L_COLOUR, ls=ls, lw=1.3)
    top = float(np.nanmax(np.where(np.isfinite(ds.velocity_um_per_h), ds.velocity_um_per_h,
                                   np.nan), initial=0.0))
    ax.set_ylim(0.0, (top if top > 0 else 1.0) / _STRIP * 1.02)
    ax.plot([0.0, 1.0], [_STRIP, _STRIP], transform=ax.transAxes, color="0.3", lw=0.6)
    ltop = float(np.nanmax(np.where(np.isfinite(ds.length_um), ds.length_um, np.nan),
                           initial=0.0))
    twin.set_ylim(0.0, (ltop if ltop > 0 else 1.0) / _STRIP * 1.02)
    ax.set_xlim(0.0, 1.0)
    ax.set_title(title, fontsize=8)
    ax.set_xlabel("dose [1]", fontsize=7)
    ax.set_ylabel("velocity [um/h]", fontsize=7)
    twin.set_ylabel("static length [um]", fontsize=7, color=_L_COLOUR)
    for a in (ax, twin):
        a.tick_params(labelsize=6)
    return states


@register("dose_response", CAPTION, cost=7)
def make(quick: bool = False) -> Figure:
    """Draw one dose-response panel per drug of Table II (21 doses with ``quick``, 101
    otherwise)."""
    doses = np.linspace(0.0, 1.0, 21 if quick else 101)
    names = drug_names()
    fig = Figure(figsize=(13, 7.2))
    axes = fig.subplots(2, 4).ravel()
    states: set[str] = set()
    for ax, name in zip(axes, names, strict=True):
        ds = dose_response(name, PAPER_DEFAULTS, doses, continued=True)
        changes = [f"{float(d):.3g}" for d in ds.change_dose.sel(route="full").values
                   if np.isfinite(d)]
        title = f"{name}: changes at dose {', '.join(changes)}" if changes else \
            f"{name}: no change of state"
        states |= draw_dose_response(ax, ds, title)
    order = [s for s in ("collapse", "static", "motile", "undecided", "failed") if s in states]
    handles = state_patches(order) + [
        Patch(facecolor="w", edgecolor="0.3", label="top strip: meta-model state"),
        Line2D([], [], color="k", lw=1.3, label="velocity, full model"),
        Line2D([], [], color="k", lw=1.3, ls="--", label="velocity, meta-model"),
        Line2D([], [], color=_L_COLOUR, lw=1.3, label="static length, full model"),
        Line2D([], [], color=_L_COLOUR, lw=1.3, ls="--", label="static length, meta-model"),
        Line2D([], [], color="k", lw=0.9, label="change of state, full model"),
        Line2D([], [], color="k", lw=0.9, ls="--", label="change of state, meta-model")]
    fig.legend(handles=handles, loc="lower center", ncol=6, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
    return fig
