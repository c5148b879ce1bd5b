"""Drawing of a trace calibration: data against the fitted runs, with the posterior band."""

from __future__ import annotations

import xarray as xr
from matplotlib.figure import Figure

__all__ = ["plot_trace_fit"]


def plot_trace_fit(ds: xr.Dataset, title: str = "") -> Figure:
    """One panel per trace of a :func:`~neurogel.uq.traces.trace_curves` dataset.

    The measured lengths (with their sigma as error bars when given), the fitted run as a
    line and, when the dataset has posterior quantiles, the band between them.
    """
    names = list(ds.attrs["traces"])
    fig = Figure(figsize=(4.2 * len(names), 3.6), layout="constrained")
    axes = fig.subplots(1, len(names), squeeze=False)[0]
    for ax, n in zip(axes, names, strict=True):
        t = ds[f"time_{n}"].values
        if f"low_{n}" in ds:
            level = float(ds.attrs.get("level", 0.95))
            ax.fill_between(t, ds[f"low_{n}"].values, ds[f"high_{n}"].values, color="C0",
                            alpha=0.25, lw=0, label=f"{level:.0%} posterior band")
        ax.plot(t, ds[f"fit_{n}"].values, color="C0", lw=1.5, label="fitted run")
        err = ds[f"sigma_{n}"].values if f"sigma_{n}" in ds else None
        ax.errorbar(ds[f"obs_{n}"].values, ds[f"data_{n}"].values, yerr=err, fmt="o",
                    ms=3.5, color="k", capsize=2, label="data")
        ax.set_title(n, fontsize=10)
        ax.set_xlabel("time (h)")
        ax.set_ylabel("length (um)")
    axes[0].legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig
