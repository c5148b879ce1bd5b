"""Fig. 3: velocity-force relations of the solid (w -> 0) and fluid (w -> 1) limits and the
two-threshold relation of the general case (meta-model)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...analytic import metamodel, solid
from ...parameters import Dimensionless
from ...plotting import STATE_COLOURS, STATE_LINE_COLOURS
from .registry import register

CAPTION = ("Velocity-force relations: (a) without cortex (w -> 0), (b) without microtubules "
           "(w -> 1), (c) the general case with the two thresholds Q_mu and Q_s "
           "(meta-model, a = 0.1, w = 0.1, eps = 1e-3, Qc = 0.3, Qmu = 0.03).")


@register("fig3", CAPTION)
def make(quick: bool = False) -> Figure:
    """Draw the three panels of Fig. 3 from the closed forms."""
    p = Dimensionless()
    Q = np.linspace(-0.1, 0.5, 121 if quick else 601)
    fig = Figure(figsize=(11, 3.4))
    axes = fig.subplots(1, 3)

    v_solid = [solid.tip_velocity(p.a, p.eps, q, p.Qmu) for q in Q]
    axes[0].plot(Q, v_solid, color="C0", label="V(Q), growing solid")
    axes[0].axvline(p.Qmu, ls=":", color="k", label="Q = Qmu")
    axes[0].set_title("(a) w -> 0: growing solid")
    axes[0].legend(frameon=False, fontsize=8)

    v_fluid = (Q - p.Qc) / np.sqrt(p.a)
    axes[1].plot(Q[Q >= p.Qc], v_fluid[Q >= p.Qc], color=STATE_LINE_COLOURS["motile"],
                 label="motile")
    axes[1].plot(Q[Q < p.Qc], v_fluid[Q < p.Qc], color=STATE_LINE_COLOURS["collapse"], ls="--",
                 label="collapse")
    axes[1].axvline(p.Qc, ls=":", color="k", label="Q = Qc")
    axes[1].set_title("(b) w -> 1: contractile fluid")
    axes[1].legend(frameon=False)

    Qs = metamodel.threshold(p)
    v_meta = np.array([metamodel.motile_velocity(p.replace(Q=q)) for q in Q])
    collapse = Q < p.Qmu
    axes[2].plot(Q[~collapse], v_meta[~collapse], color=STATE_LINE_COLOURS["motile"],
                 label="V(Q), meta-model")
    axes[2].axvspan(p.Qmu, Qs, color=STATE_COLOURS["static"], label="static")
    axes[2].plot(Q[collapse], 0 * Q[collapse], color=STATE_LINE_COLOURS["collapse"], ls="--",
                 label="collapse")
    axes[2].set_title("(c) general case: two thresholds")
    axes[2].legend(frameon=False)
    for ax in axes:
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xlabel("tip load Q [1]")
    axes[0].set_ylabel("tip velocity V [1]")
    fig.tight_layout()
    return fig
