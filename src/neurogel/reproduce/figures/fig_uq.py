"""Uncertainty over the measured ranges of Table I: state probabilities, velocity and length
distributions, Sobol' indices of the velocity and of the state margins, and the calibration
of the microtubule stall stress on a growth velocity of 10 um/h.

Every panel is computed on the default route (:data:`neurogel.routes.DEFAULT_ROUTE`, the full
model), named in the figure's title; the calibration shows the meta-model's curve dashed
beside it.  The states have the colours of :mod:`neurogel.plotting`: its line tones for the
probabilities, its fills for their bands and for the histograms of the motile and static
neurites."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ...plotting import STATE_COLOURS, STATE_LINE_COLOURS, legend_below
from ...results import STATE_NAMES
from ...routes import DEFAULT_ROUTE, get_route
from ...uq.calibrate import CalibrationProblem, fit
from ...uq.forward import predict
from ...uq.model import check_route
from ...uq.observations import Observations
from ...uq.propagate import Propagation, propagate, summarise
from ...uq.sensitivity import sobol_indices
from ...uq.space import ParameterSpace
from ..pool import sweep_workers
from .registry import register

CAPTION = ("Uncertainty over the Table I ranges (E, E tau, zeta_c, chi c_bar, L uniform; "
           f"sigma_mu = 9 Pa; route {DEFAULT_ROUTE}, the full model): (a) state probabilities "
           "with 95 % Wilson intervals "
           "as the sample grows; (b) velocity of the motile and (c) length of the static "
           "neurites; (d) total and (e) first-order Sobol' indices with 95 % intervals of "
           "the velocity and of the margins Q_gc - Q_s and Q_gc - Q_mu; (f) whole-neurite "
           "velocity against the microtubule stall stress, with the values that give "
           "10 um/h (full model, the meta-model dashed).")

_STATES = ("collapse", "static", "motile")


def _probabilities(ax: Axes, space: ParameterSpace, sizes: list[int], route: str
                   ) -> xr.Dataset:
    """Panel (a), from the leading ``n`` points of one sample; returns the whole sample."""
    samples = propagate(space, sizes[-1], seed=1, route=route, workers=sweep_workers()).samples
    results = {n: Propagation(samples, summarise(samples.isel(sample=slice(0, n))))
               for n in sizes}
    for state in _STATES:
        e = [results[n].probability(state) for n in sizes]
        ax.plot(sizes, [x.value for x in e], "o-", color=STATE_LINE_COLOURS[state], ms=3,
                label=state)
        ax.fill_between(sizes, [x.low for x in e], [x.high for x in e],
                        color=STATE_COLOURS[state], alpha=0.5)
    ax.set_xscale("log")
    ax.set_xticks(sizes, [str(n) for n in sizes], fontsize=8)
    ax.minorticks_off()
    ax.set_xlabel("number of samples")
    ax.set_ylabel("probability [1]")
    ax.set_title("(a) state probabilities")
    legend_below(ax, ncol=3)
    return samples


def _histograms(ax_v: Axes, ax_l: Axes, samples: xr.Dataset) -> None:
    state = samples["state"].values
    v = samples["velocity"].values[state == STATE_NAMES.index("motile")]
    length = samples["length"].values[state == STATE_NAMES.index("static")]
    ax_v.hist(v, bins=40, facecolor=STATE_COLOURS["motile"],
              edgecolor=STATE_LINE_COLOURS["motile"], lw=0.4, label=f"motile ({v.size})")
    ax_v.axvline(np.median(v), color="k", ls="--", lw=1, label=f"median {np.median(v):.2g}")
    ax_v.set_xlabel("velocity (um/h)")
    ax_v.set_title("(b) motile neurites")
    ax_v.legend(frameon=False, fontsize=8)
    ax_l.hist(length, bins=40, facecolor=STATE_COLOURS["static"],
              edgecolor=STATE_LINE_COLOURS["static"], lw=0.4, label=f"static ({length.size})")
    ax_l.axvline(np.median(length), color="k", ls="--", lw=1,
                 label=f"median {np.median(length):.2g}")
    ax_l.set_xlabel("static length (um)")
    ax_l.set_title("(c) static neurites")
    ax_l.legend(frameon=False, fontsize=8)
    for ax in (ax_v, ax_l):
        ax.set_ylabel("count")


def _sobol(ax: Axes, ds: xr.Dataset, index: str, title: str) -> None:
    params = list(ds.parameter.values)
    outputs = list(ds.output.values)
    width = 0.8 / len(outputs)
    x = np.arange(len(params))
    labels = {"velocity": "velocity", "margin_s": "Q_gc - Q_s", "margin_mu": "Q_gc - Q_mu"}
    for i, o in enumerate(outputs):
        row = ds.sel(output=o)
        ax.bar(x + (i - (len(outputs) - 1) / 2) * width, row[index].values, width,
               yerr=row[f"{index}_conf"].values, capsize=2, label=labels.get(o, o))
    ax.set_xticks(x, params, fontsize=8)
    ax.set_ylim(-0.05, 1.05)
    ax.set_ylabel(f"{index} [1]")
    ax.set_title(title)
    ax.legend(frameon=False, fontsize=8)


def _calibration(ax: Axes, quick: bool, route: str) -> None:
    space = ParameterSpace.from_specs(["sigma_mu=-90Pa:30Pa"])
    target = Observations.from_rows([("neurite_velocity", None, 10.0, 1.0)])
    sigma = np.linspace(-90.0, 30.0, 25 if quick else 61)
    for name, ls, colour in ((route, "-", "k"), ("metamodel", "--", "0.45")):
        v = [predict(space, np.array([s]), target, name)[0] for s in sigma]
        best = fit(CalibrationProblem(space, target, name))
        ax.plot(sigma, v, ls=ls, color=colour,
                label=f"{name}: sigma_mu = {best.values[0]:.3g} +- {best.std[0]:.2g} Pa")
        ax.axvline(best.values[0], color=colour, ls=":", lw=1,
                   label=f"{name}: fitted sigma_mu")
    ax.axhline(10.0, color="k", lw=0.8, ls="--", label="10 um/h")
    ax.set_ylim(0.0, 25.0)
    ax.axvline(9.0, color="0.5", lw=0.8, label="paper: 9 Pa")
    ax.set_xlabel("microtubule stall stress sigma_mu (Pa)")
    ax.set_ylabel("neurite velocity (um/h)")
    ax.set_title("(f) calibration on 10 um/h")
    legend_below(ax, ncol=2, fontsize=7)


@register("fig_uq", CAPTION, cost=20)
def make(quick: bool = False) -> Figure:
    """Draw the six panels on the default route; ``quick`` uses smaller samples."""
    route = DEFAULT_ROUTE
    check_route(route)
    space = ParameterSpace.table_i()
    sizes = [50, 100, 200, 400, 800] if quick else [50, 100, 200, 400, 800, 1600, 3200, 6400]
    fig = Figure(figsize=(14, 9.5))
    axes = fig.subplots(2, 3)
    samples = _probabilities(axes[0, 0], space, sizes, route)
    _histograms(axes[0, 1], axes[0, 2], samples)
    ds = sobol_indices(space, 64 if quick else 1024, seed=1, route=route,
                       workers=sweep_workers())
    _sobol(axes[1, 0], ds, "ST", "(d) total Sobol' indices")
    _sobol(axes[1, 1], ds, "S1", "(e) first-order Sobol' indices")
    _calibration(axes[1, 2], quick, route)
    fig.suptitle(f"Uncertainty over the Table I ranges, route {route} "
                 f"({get_route(route).description})", fontsize=11)
    fig.tight_layout()
    return fig
