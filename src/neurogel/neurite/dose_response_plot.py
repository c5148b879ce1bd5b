"""Drawing of a dose-response (computes nothing): state bands, velocity and length along the dose.

A dataset of :func:`neurogel.neurite.dose_response.dose_response` is drawn on one panel: the
background coloured by the state of its main route (the full model when it has it), a strip
along the top by the state of a second route (an approximation beside the full model), the
velocity (um/h, black, left axis) and static length (um, blue, right axis) of each route, the
main one solid and the other dashed, and each located change of state as a vertical line.
The figure of every drug of Table II (``neurogel reproduce``) and ``treat --dose-response
--plot`` both draw with :func:`draw_dose_response`.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ..plotting import STATE_ORDER, colour_of, state_patches

__all__ = ["L_COLOUR", "draw_dose_response", "main_route", "plot_dose_response"]

_STRIP = 0.9  # a second route's strip starts at this fraction of the axes height
#: Colour of the static length.
L_COLOUR = "#2c5d8f"


def main_route(ds: xr.Dataset) -> str:
    """The route drawn solid and as the background: the full model when present."""
    routes = [str(r) for r in ds.route.values]
    return "full" if "full" in routes else routes[0]


def _bands(ax: Axes, ds: xr.Dataset, route: str, ls: str, ymin: float, ymax: float
           ) -> set[str]:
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
        ax.axvline(d, color="k", lw=0.9, ls=ls)
    return seen


def draw_dose_response(ax: Axes, ds: xr.Dataset, title: str) -> set[str]:
    """One panel of the dose-response ``ds`` (one or two routes); returns the states shown."""
    main = main_route(ds)
    others = [str(r) for r in ds.route.values if str(r) != main][:1]
    styles = {main: "-", **{r: "--" for r in others}}
    states = _bands(ax, ds, main, "-", 0.0, _STRIP if others else 1.0)
    for r in others:
        states |= _bands(ax, ds, r, "--", _STRIP, 1.0)
    twin = ax.twinx()
    for route, ls in styles.items():
        r = ds.sel(route=route)
        ax.plot(r.dose, r.velocity_um_per_h, color="k", ls=ls, lw=1.3)
        length = np.where(np.isfinite(r.length_um), r.length_um, np.nan)
        twin.plot(r.dose, length, color=L_COLOUR, ls=ls, lw=1.3)
    top = float(np.nanmax(np.where(np.isfinite(ds.velocity_um_per_h), ds.velocity_um_per_h,
                                   np.nan), initial=0.0))
    ax.set_ylim(0.0, (top if top > 0 else 1.0) / _STRIP * 1.02)
    if others:
        ax.plot([0.0, 1.0], [_STRIP, _STRIP], transform=ax.transAxes, color="0.3", lw=0.6)
    ltop = float(np.nanmax(np.where(np.isfinite(ds.length_um), ds.length_um, np.nan),
                           initial=0.0))
    twin.set_ylim(0.0, (ltop if ltop > 0 else 1.0) / _STRIP * 1.02)
    ax.set_xlim(0.0, 1.0)
    ax.set_title(title, fontsize=8)
    ax.set_xlabel("dose [1]", fontsize=7)
    ax.set_ylabel("velocity [um/h]", fontsize=7)
    twin.set_ylabel("static length [um]", fontsize=7, color=L_COLOUR)
    for a in (ax, twin):
        a.tick_params(labelsize=6)
    return states


def plot_dose_response(ds: xr.Dataset) -> Figure:
    """Figure of one dose-response dataset (``treat --dose-response --plot``): the panel of
    :func:`draw_dose_response` titled by the regimen and its changes of state, and a legend
    of the states and lines shown."""
    main = main_route(ds)
    others = [str(r) for r in ds.route.values if str(r) != main][:1]
    changes = [f"{float(d):.3g}" for d in ds.change_dose.sel(route=main).values
               if np.isfinite(d)]
    title = (f"{ds.attrs.get('regimen', '')}, route {main}: "
             + (f"changes of state at dose {', '.join(changes)}" if changes
                else "no change of state"))
    fig = Figure(figsize=(7.0, 5.0), layout="constrained")
    ax = fig.subplots()
    states = draw_dose_response(ax, ds, title)
    handles = state_patches([s for s in STATE_ORDER if s in states])
    for route, ls in ((main, "-"), *((r, "--") for r in others)):
        handles += [Line2D([], [], color="k", lw=1.3, ls=ls, label=f"velocity, {route}"),
                    Line2D([], [], color=L_COLOUR, lw=1.3, ls=ls,
                           label=f"static length, {route}")]
    if others:
        handles.append(Patch(facecolor="w", edgecolor="0.3",
                             label=f"top strip: {others[0]} state"))
    fig.legend(handles=handles, loc="outside lower center", ncol=3, fontsize=7,
               frameon=False)
    return fig
