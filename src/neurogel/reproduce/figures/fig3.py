"""Fig. 3: velocity-force relations of the solid (w -> 0) and fluid (w -> 1) limits and the
two-threshold relation of the general case (meta-model).

Every branch has the colour of its state (:mod:`neurogel.plotting`).  In (c) a collapse is a
retraction: below Q_mu the neurite shortens at any length, and the branch drawn is the
retraction velocity of a long neurite, the corrected front law (Eq. simplified_front) as
l -> inf, ``V = (1 - w)(1 + f_eff)(Q - Q_s)/sqrt(eta_eff) < 0`` (the motile law continued
below Q_s).  Between Q_mu and Q_s the neurite settles at its static length (V = 0)."""

from __future__ import annotations

import math

import numpy as np
from matplotlib.figure import Figure

from ...analytic import metamodel, solid
from ...equations import eq
from ...parameters import Dimensionless
from ...plotting import STATE_COLOURS, STATE_LINE_COLOURS, legend_below
from .registry import register

CAPTION = ("Velocity-force relations: (a) without cortex (w -> 0), (b) without microtubules "
           "(w -> 1), (c) the general case with the two thresholds Q_mu and Q_s "
           "(meta-model, a = 0.1, w = 0.1, eps = 1e-3, Qc = 0.3, Qmu = 0.03): motile above "
           f"Q_s, static between, and below Q_mu a collapse, the retraction of a long neurite "
           f"({eq('simplified_front')} as l -> inf).")


@register("fig3", CAPTION)
def make(quick: bool = False) -> Figure:
    """Draw the three panels of Fig. 3 from the closed forms."""
    p = Dimensionless()
    Q = np.linspace(-0.1, 0.5, 121 if quick else 601)
    fig = Figure(figsize=(11, 4.2))
    axes = fig.subplots(1, 3)

    v_solid = np.array([solid.tip_velocity(p.a, p.eps, q, p.Qmu) for q in Q])
    grows = Q >= p.Qmu
    axes[0].plot(Q[grows], v_solid[grows], color=STATE_LINE_COLOURS["motile"], label="motile")
    axes[0].plot(Q[~grows], v_solid[~grows], color=STATE_LINE_COLOURS["collapse"], ls="--",
                 label="collapse")
    axes[0].axvline(p.Qmu, ls=":", color="k", label="Q = Qmu")
    axes[0].set_title("(a) w -> 0: growing solid")

    v_fluid = (Q - p.Qc) / np.sqrt(p.a)
    axes[1].plot(Q[Q >= p.Qc], v_fluid[Q >= p.Qc], color=STATE_LINE_COLOURS["motile"],
                 label="motile")
    axes[1].plot(Q[Q < p.Qc], v_fluid[Q < p.Qc], color=STATE_LINE_COLOURS["collapse"], ls="--",
                 label="collapse")
    axes[1].axvline(p.Qc, ls=":", color="k", label="Q = Qc")
    axes[1].set_title("(b) w -> 1: contractile fluid")

    Qs = metamodel.threshold(p)
    v_meta = np.array([metamodel.motile_velocity(p.replace(Q=q)) for q in Q])
    v_retract = np.array([metamodel.front_velocity(math.inf, p.replace(Q=q)) for q in Q])
    collapse, motile = Q < p.Qmu, Q >= Qs
    axes[2].plot(Q[motile], v_meta[motile], color=STATE_LINE_COLOURS["motile"],
                 label="motile, meta-model")
    axes[2].axvspan(p.Qmu, Qs, color=STATE_COLOURS["static"], label="static")
    axes[2].plot([p.Qmu, Qs], [0.0, 0.0], color=STATE_LINE_COLOURS["static"], lw=2.5,
                 label="static: V = 0")
    axes[2].plot(Q[collapse], v_retract[collapse], color=STATE_LINE_COLOURS["collapse"],
                 ls="--", label="collapse: retraction, l -> inf")
    axes[2].set_title("(c) general case: two thresholds")
    for ax in axes:
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel("tip load Q [1]")
        legend_below(ax)
    axes[0].set_ylabel("tip velocity V [1]")
    fig.tight_layout()
    return fig
