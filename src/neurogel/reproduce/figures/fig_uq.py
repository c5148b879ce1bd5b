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
from ...routes import DEFAULT_ROUTE, get_route
from ...uq.calibrate import CalibrationProblem, fit
from ...uq.forward import predict
from ...uq.model import check_route
from ...uq.observations import Observations
from ...uq.plots import draw_distributions, draw_sobol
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
    draw_distributions(axes[0, 1], axes[0, 2], samples,
                       ("(b) motile neurites", "(c) static neurites"))
    ds = sobol_indices(space, 64 if quick else 1024, seed=1, route=route,
                       workers=sweep_workers())
    draw_sobol(axes[1, 0], ds, "ST", "(d) total Sobol' indices")
    draw_sobol(axes[1, 1], ds, "S1", "(e) first-order Sobol' indices")
    _calibration(axes[1, 2], quick, route)
    fig.suptitle(f"Uncertainty over the Table I ranges, route {route} "
                 f"({get_route(route).description})", fontsize=11)
    fig.tight_layout()
    return fig
