"""Dose-response of the whole neurite to each drug of Table II: one panel per drug.

Velocity (um/h, left axis) and static length (um, right axis) along the dose, full model
solid and meta-model dashed (:func:`neurogel.neurite.dose_response.dose_response`); the
background is coloured by the full model's state, the strip along the top by the
meta-model's, and each located change of state is a vertical line (full solid, meta dashed):
the panel of :func:`neurogel.neurite.dose_response_plot.draw_dose_response`."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from ...neurite.dose_response import dose_response
from ...neurite.dose_response_plot import L_COLOUR, draw_dose_response
from ...parameters import PAPER_DEFAULTS
from ...plotting import state_patches
from ...treatments import drug_names
from .registry import register

__all__ = ["CAPTION", "make"]

CAPTION = ("Dose-response of the neurite at the paper's defaults to each drug of Table II, "
           "dose 0 (untreated) to 1 (the full effect of neurogel.treatments): velocity (um/h, "
           "black) and static length (um, blue), full model solid and meta-model dashed; "
           "background: the full model's state, top strip: the meta-model's; vertical lines: "
           "the doses of the changes of state, located by root finding.")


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
        Line2D([], [], color=L_COLOUR, lw=1.3, label="static length, full model"),
        Line2D([], [], color=L_COLOUR, lw=1.3, ls="--", label="static length, meta-model"),
        Line2D([], [], color="k", lw=0.9, label="change of state, full model"),
        Line2D([], [], color="k", lw=0.9, ls="--", label="change of state, meta-model")]
    fig.legend(handles=handles, loc="lower center", ncol=6, fontsize=7, frameon=False)
    fig.tight_layout(rect=(0.0, 0.07, 1.0, 1.0))
    return fig
