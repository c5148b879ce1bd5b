"""Fig. 7: perturbations of the acto-myosin meshwork (cytochalasin, blebbistatin) in the
(v_p, Q_c) plane; whole-neurite states from the three loads (meta-model, Sec. IV.A)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...neurite.trends import DOSES, motile_reference
from ...neurite.whole import phase_grid
from ...parameters import PAPER_DEFAULTS
from ...treatments import Treatment
from .neurite_phase import draw_phase, mark_treatments, overlay_full_boundary, state_legend
from .registry import register

CAPTION = ("Whole-neurite phase diagram in the vp-Qc plane under acto-myosin perturbations "
           "(meta-model): low cytochalasin (vp down), high cytochalasin (vp and Qc down), "
           "blebbistatin (Qc down) and blebbistatin followed by low cytochalasin; (a) at the "
           "paper's defaults (Qmu = 0.03), (b) at the motile reference (Qmu lowered to give "
           "10 um/h). Contours: velocity (um/h, solid), static length (um, dashed); "
           "dash-dotted: static/motile boundary of the full model.")


def _t(key: str) -> Treatment:
    return Treatment(key.removesuffix(" low").removesuffix(" high"), DOSES[key])


@register("fig7", CAPTION)
def make(quick: bool = False) -> Figure:
    """Draw Fig. 7 at the two reference points."""
    n = 41 if quick else 161
    vp = np.linspace(0.0, 0.3, n)
    qc = np.linspace(0.0, 0.5, n)
    fig = Figure(figsize=(10, 4.2))
    for ax, (title, p) in zip(fig.subplots(1, 2), (("(a) paper defaults", PAPER_DEFAULTS),
                                                  ("(b) motile reference", motile_reference())),
                              strict=True):
        draw_phase(ax, phase_grid(p, ("vp", vp), ("Qc", qc)))
        mark_treatments(ax, p, "vp", "Qc", [
            ("cyto low", [_t("cytochalasin low")]), ("cyto high", [_t("cytochalasin high")]),
            ("blebb", [_t("blebbistatin")]),
            ("blebb + cyto low", [_t("blebbistatin"), _t("cytochalasin low")])])
        ax.set_title(f"{title}, Qmu = {p.Qmu:.3g}")
        overlay_full_boundary(ax, p, "vp", np.linspace(0.0, 0.3, 7 if quick else 25), "Qc")
        state_legend(ax)
    fig.tight_layout()
    return fig
