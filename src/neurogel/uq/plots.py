"""Drawing of uncertainty results (computes nothing): state probabilities, the distributions
of the motile velocity and the static length, and Sobol' indices.

The states have the colours of :mod:`neurogel.plotting` (its fills for bars and histograms,
its line tones for their edges).  ``uq --plot`` draws :func:`plot_propagation`,
``sensitivity --plot`` :func:`plot_sobol`; the uncertainty figure of ``neurogel reproduce``
draws its panels with :func:`draw_distributions` and :func:`draw_sobol`.
"""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..plotting import STATE_COLOURS, STATE_LINE_COLOURS
from ..results import STATE_NAMES
from .propagate import Propagation

__all__ = ["draw_distributions", "draw_probabilities", "draw_sobol", "plot_propagation",
           "plot_sobol"]

#: Labels of the outputs of a sensitivity analysis.
_OUTPUT_LABELS = {"velocity": "velocity", "margin_s": "Q_gc - Q_s", "margin_mu": "Q_gc - Q_mu"}


def _histogram(ax: Axes, values: np.ndarray, state: str, xlabel: str, title: str) -> None:
    ax.hist(values, bins=40, facecolor=STATE_COLOURS[state],
            edgecolor=STATE_LINE_COLOURS[state], lw=0.4, label=f"{state} ({values.size})")
    if values.size:
        median = float(np.median(values))
        ax.axvline(median, color="k", ls="--", lw=1, label=f"median {median:.2g}")
    ax.set_xlabel(xlabel)
    ax.set_ylabel("count")
    ax.set_title(title)
    ax.legend(frameon=False, fontsize=8)


def draw_distributions(ax_v: Axes, ax_l: Axes, samples: xr.Dataset,
                       titles: tuple[str, str] = ("motile neurites", "static neurites")
                       ) -> None:
    """Histograms of the velocity (um/h) of the motile samples on ``ax_v`` and of the length
    (um) of the static ones on ``ax_l``, each with its median."""
    state = samples["state"].values
    v = samples["velocity"].values[state == STATE_NAMES.index("motile")]
    length = samples["length"].values[state == STATE_NAMES.index("static")]
    _histogram(ax_v, v, "motile", "velocity (um/h)", titles[0])
    _histogram(ax_l, length, "static", "static length (um)", titles[1])


def draw_probabilities(ax: Axes, res: Propagation, title: str = "state probabilities"
                       ) -> None:
    """Bars of the probability of each state, in its colour, with its interval."""
    states = [s for s in STATE_NAMES
              if s in ("collapse", "static", "motile") or res.probability(s).value > 0]
    est = [res.probability(s) for s in states]
    x = np.arange(len(states))
    err = np.array([[e.value - e.low for e in est], [e.high - e.value for e in est]])
    ax.bar(x, [e.value for e in est], color=[STATE_COLOURS[s] for s in states],
           edgecolor=[STATE_LINE_COLOURS[s] for s in states], yerr=err, capsize=3)
    ax.set_xticks(x, states)
    ax.set_ylim(0.0, 1.0)
    ax.set_ylabel("probability [1]")
    ax.set_title(title)


def plot_propagation(res: Propagation) -> Figure:
    """Figure of ``uq --plot``: the state probabilities with their intervals and the
    distributions of the motile velocity and the static length."""
    s = res.summary
    fig = Figure(figsize=(13.0, 4.0), layout="constrained")
    axes = fig.subplots(1, 3)
    level = float(s.attrs["level"])
    draw_probabilities(axes[0], res, f"state probabilities ({level:.0%} intervals)")
    draw_distributions(axes[1], axes[2], res.samples)
    fig.suptitle(f"{s.attrs['n_samples']} samples, route {s.attrs['route']}", fontsize=10)
    return fig


def draw_sobol(ax: Axes, ds: xr.Dataset, index: str, title: str) -> None:
    """Bars of the Sobol' index ``index`` (``S1`` or ``ST``) of every parameter, one bar per
    output, with the interval ``<index>_conf``."""
    params = list(ds.parameter.values)
    outputs = list(ds.output.values)
    width = 0.8 / len(outputs)
    x = np.arange(len(params))
    for i, o in enumerate(outputs):
        row = ds.sel(output=o)
        ax.bar(x + (i - (len(outputs) - 1) / 2) * width, row[index].values, width,
               yerr=row[f"{index}_conf"].values, capsize=2, label=_OUTPUT_LABELS.get(o, o))
    ax.set_xticks(x, params, fontsize=8)
    ax.set_ylim(-0.05, 1.05)
    ax.set_ylabel(f"{index} [1]")
    ax.set_title(title)
    ax.legend(frameon=False, fontsize=8)


def plot_sobol(ds: xr.Dataset) -> Figure:
    """Figure of ``sensitivity --plot``: total (ST) and first-order (S1) indices."""
    fig = Figure(figsize=(11.0, 4.0), layout="constrained")
    axes = fig.subplots(1, 2)
    draw_sobol(axes[0], ds, "ST", "total Sobol' indices")
    draw_sobol(axes[1], ds, "S1", "first-order Sobol' indices")
    fig.suptitle(f"Sobol' indices, route {ds.attrs.get('route', '')} "
                 f"({ds.attrs.get('n_evaluations', '')} runs)", fontsize=10)
    return fig
