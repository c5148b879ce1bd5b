"""Drawing of a trace calibration: data against the fitted runs, with the posterior band."""

from __future__ import annotations

import xarray as xr
from matplotlib.figure import Figure

__all__ = ["plot_trace_fit"]


def plot_trace_fit(ds: xr.Dataset, title: str = "") -> Figure:
    """One panel per condition of a :func:`~neurogel.uq.traces.trace_curves` dataset (three
    panels a row), each with its neurites in their own colours.

    The measured lengths (with their sigma as error bars when given), the fitted run as a
    line and, when the dataset has posterior quantiles, the band between them.
    """
    keys = list(ds.attrs["traces"])
    names = dict(zip(keys, ds.attrs["trace_names"], strict=True))
    panels: dict[str, list[str]] = {}
    for key, condition in zip(keys, ds.attrs["conditions"], strict=True):
        panels.setdefault(condition, []).append(key)
    cols = min(len(panels), 3)
    rows = -(-len(panels) // cols)
    fig = Figure(figsize=(4.2 * cols, 3.6 * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    level = float(ds.attrs.get("level", 0.95))
    for ax, (condition, members) in zip(axes, panels.items(), strict=False):
        for j, k in enumerate(members):
            color = f"C{j % 10}"
            t = ds[f"time_{k}"].values
            if f"low_{k}" in ds:
                ax.fill_between(t, ds[f"low_{k}"].values, ds[f"high_{k}"].values, color=color,
                                alpha=0.25, lw=0,
                                label=f"{level:.0%} posterior band" if j == 0 else None)
            ax.plot(t, ds[f"fit_{k}"].values, color=color, lw=1.5, label=f"{names[k]}: fit")
            err = ds[f"sigma_{k}"].values if f"sigma_{k}" in ds else None
            ax.errorbar(ds[f"obs_{k}"].values, ds[f"data_{k}"].values, yerr=err, fmt="o",
                        ms=3.5, color=color, mec="k", mew=0.5, capsize=2,
                        label=f"{names[k]}: data")
        ax.set_title(condition, fontsize=10)
        ax.set_xlabel("time (h)")
        ax.set_ylabel("length (um)")
        ax.legend(fontsize=7)
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
