"""Fig. 8: perturbations of the substrate adhesion (trypsin, blebbistatin, cytochalasin) in
the (a, v_p) and (a, Q_c) planes; whole-neurite states from the three loads (meta-model)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...neurite.trends import DOSES
from ...neurite.whole import phase_grid
from ...parameters import PAPER_DEFAULTS
from ...treatments import Treatment
from .neurite_phase import draw_phase, mark_treatments, overlay_full_boundary, state_legend
from .registry import register

CAPTION = ("Whole-neurite phase diagrams under adhesion perturbations (meta-model, paper's "
           "defaults): (a) a-vp plane with trypsin (a down) and low cytochalasin (vp down); "
           "(b) a-Qc plane with blebbistatin (Qc down) and blebbistatin with the coupled "
           "adhesion loss speculated for laminin. Contours: velocity (um/h, solid), static "
           "length (um, dashed); dash-dotted: static/motile boundary of the full model.")


def _t(key: str) -> Treatment:
    return Treatment(key.removesuffix(" low").removesuffix(" high"), DOSES[key])


@register("fig8", CAPTION)
def make(quick: bool = False) -> Figure:
    """Draw Fig. 8 (a) and (b)."""
    n = 41 if quick else 161
    p = PAPER_DEFAULTS
    a = np.logspace(-2, 1, n)
    fig = Figure(figsize=(10, 4.2))
    ax_a, ax_b = fig.subplots(1, 2)
    draw_phase(ax_a, phase_grid(p, ("a", a), ("vp", np.linspace(0.0, 0.3, n))), xlog=True)
    mark_treatments(ax_a, p, "a", "vp", [
        ("trypsin", [_t("trypsin")]), ("cyto low", [_t("cytochalasin low")]),
        ("trypsin + cyto low", [_t("trypsin"), _t("cytochalasin low")])])
    ax_a.set_title("(a) adhesion and polymerisation")
    a_line = np.logspace(-2, 1, 7 if quick else 25)
    overlay_full_boundary(ax_a, p, "a", a_line, "vp")
    state_legend(ax_a)
    draw_phase(ax_b, phase_grid(p, ("a", a), ("Qc", np.linspace(0.0, 0.5, n))), xlog=True)
    mark_treatments(ax_b, p, "a", "Qc", [
        ("trypsin", [_t("trypsin")]), ("blebb", [_t("blebbistatin")]),
        ("blebb + a loss", [_t("blebbistatin"), Treatment("trypsin", DOSES["blebbistatin"])])])
    ax_b.set_title("(b) adhesion and contractility")
    overlay_full_boundary(ax_b, p, "a", a_line, "Qc")
    state_legend(ax_b)
    fig.tight_layout()
    return fig
