"""Towing figure: length and growth velocity of the axoplasm against the applied tip force
(pN, neurite diameter 1 um), with the retraction and growth thresholds (growth cone lifted)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...neurite.towing import thresholds, tow_curve
from ...parameters import PAPER_DEFAULTS
from ...plotting import STATE_COLOURS
from .registry import register

CAPTION = ("Towing the axoplasm (paper's defaults, diameter 1 um): (a) static length (um) "
           "against tip force (pN) between the thresholds F_mu and F_s, meta-model, exact "
           "eps -> 0 and full model; (b) growth velocity (um/h) above F_s, meta-model and full "
           "model. Below F_mu the neurite retracts.")


@register("towing", CAPTION, cost=4)
def make(quick: bool = False) -> Figure:
    """Draw the towing response."""
    p = PAPER_DEFAULTS
    n = 40 if quick else 400
    meta, eps0 = thresholds(p, "metamodel"), thresholds(p, "eps0")
    F = np.linspace(0.0, 3.0 * meta.F_s_pN, n)
    fig = Figure(figsize=(10, 3.8))
    ax_l, ax_v = fig.subplots(1, 2)
    for method, style, color in (("metamodel", "-", "C0"), ("eps0", "--", "C1"),
                                 ("full", ":", "C2")):
        ds = tow_curve(p, F, method)
        static = ds.state.values == "static"
        ax_l.plot(F[static], ds.length_um.values[static], ls=style, color=color, label=method)
        if method != "eps0":
            motile = ds.state.values == "motile"
            ax_v.plot(F[motile], ds.velocity_um_per_h.values[motile], ls=style, color=color,
                      label=method)
    for ax in (ax_l, ax_v):
        ax.axvline(meta.F_mu_pN, color="k", ls=":", lw=0.8, label="F_mu")
        ax.axvline(meta.F_s_pN, color="C0", ls=":", lw=0.8, label="F_s, metamodel")
        ax.axvline(eps0.F_s_pN, color="C1", ls=":", lw=0.8, label="F_s, eps0")
        ax.axvspan(0.0, meta.F_mu_pN, color=STATE_COLOURS["collapse"], alpha=0.3,
                   label="retraction (collapse)")
        ax.set_xlabel("tip force F (pN)")
        ax.legend(frameon=False, fontsize=7)
    ax_l.set_yscale("log")
    ax_l.set_ylabel("static length (um)")
    ax_l.set_title(f"(a) elastic elongation, F_mu = {meta.F_mu_pN:.3g} pN, "
                   f"F_s = {meta.F_s_pN:.3g} pN", fontsize=9)
    ax_v.set_ylabel("growth velocity (um/h)")
    ax_v.set_title("(b) growth above F_s", fontsize=9)
    fig.tight_layout()
    return fig
