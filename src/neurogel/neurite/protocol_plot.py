"""Drawing of a protocol run: length, tip velocity and tip force over time (computes nothing)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure

__all__ = ["plot_protocol", "mark_events"]


def mark_events(ax: Axes, ds: xr.Dataset) -> None:
    """Mark the events of ``ds`` on ``ax``: a line at a step, a shaded span over a ramp."""
    for start, end in zip(ds.event_start.values, ds.event_end.values, strict=True):
        if end > start:
            ax.axvspan(start, end, color="0.85", lw=0)
        else:
            ax.axvline(start, color="0.5", lw=0.8, ls="--")


def plot_protocol(ds: xr.Dataset) -> Figure:
    """Figure of a :func:`~neurogel.neurite.protocol_run.run_protocol` dataset.

    Three panels over time (h): length (um), tip velocity (um/h) and tip force (pN), with
    the events marked (:func:`mark_events`) and listed in the legend of the first panel.
    """
    fig = Figure(figsize=(7.5, 7.0), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    t = ds.time.values
    for ax, name in zip(axes, ("length", "velocity", "tip_force"), strict=True):
        da = ds[name]
        mark_events(ax, ds)
        ax.plot(t, da.values, color="C0", lw=1.5)
        ax.set_ylabel(f"{da.attrs.get('long_name', name)} ({da.attrs.get('units', '')})")
    for k, label in enumerate(ds.event_label.values):
        axes[0].plot([], [], ls="none", marker=f"${k + 1}$", color="k",
                     label=f"{k + 1}: {label}")
        axes[0].annotate(str(k + 1), (float(ds.event_start.values[k]), 1.0),
                         xycoords=("data", "axes fraction"), ha="center", va="bottom",
                         fontsize=8)
    if ds.event_label.size:
        axes[0].legend(fontsize=7, loc="best", handlelength=1.0)
    axes[-1].set_xlabel("time (h)")
    axes[-1].set_xlim(0.0, float(ds.attrs.get("duration_h", np.max(t) if t.size else 1.0)))
    title = ds.attrs.get("title", "protocol")
    fig.suptitle(f"{title}: {ds.attrs.get('state', '')}", fontsize=10)
    return fig
