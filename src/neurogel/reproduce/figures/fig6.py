"""Fig. 6: perturbations of the microtubule network (nocodazole, taxol, epothilone B) in the
(eps, Q_mu) plane, with the contractility inset (latrunculin, BDM) in the (Q_c, Q_mu) plane.

Whole-neurite states from the three loads Q_mu, Q_s and Q_gc (meta-model, Sec. IV.A)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...neurite.trends import DOSES
from ...neurite.whole import phase_grid
from ...parameters import PAPER_DEFAULTS
from ...treatments import Treatment
from .neurite_phase import draw_phase, mark_treatments, overlay_full_boundary, state_legend
from .registry import register

CAPTION = ("Whole-neurite phase diagrams under microtubule perturbations (meta-model): "
           "(a) eps-Qmu plane with nocodazole (Qmu up), epothilone B (Qmu down) and taxol "
           "(low: Qmu down; high: eps down); (b) Qc-Qmu plane with BDM and latrunculin "
           "(Qc down) after nocodazole. Colours: collapse/static/motile; solid contours: "
           "velocity (um/h); dashed: static length (um); dash-dotted: static/motile boundary "
           "of the full model (steady coupled route). Doses of neurogel.neurite.trends.DOSES.")


def _t(key: str) -> Treatment:
    return Treatment(key.removesuffix(" low").removesuffix(" high"), DOSES[key])


@register("fig6", CAPTION)
def make(quick: bool = False) -> Figure:
    """Draw Fig. 6 (a) and its inset (b)."""
    n = 41 if quick else 161
    p = PAPER_DEFAULTS
    fig = Figure(figsize=(10, 4.2))
    ax_a, ax_b = fig.subplots(1, 2)
    eps = np.logspace(-6, 1, n)
    qmu = np.linspace(-0.06, 0.1, n)
    draw_phase(ax_a, phase_grid(p, ("eps", eps), ("Qmu", qmu)), xlog=True)
    mark_treatments(ax_a, p, "eps", "Qmu", [
        ("nocodazole", [_t("nocodazole")]), ("epothilone B", [_t("epothilone B")]),
        ("taxol low", [_t("taxol low")]), ("taxol high", [_t("taxol high")])])
    ax_a.set_title("(a) microtubule perturbations")
    overlay_full_boundary(ax_a, p, "eps", np.logspace(-6, 1, 8 if quick else 22))
    state_legend(ax_a)
    qc = np.linspace(0.0, 0.5, n)
    draw_phase(ax_b, phase_grid(p, ("Qc", qc), ("Qmu", qmu)))
    mark_treatments(ax_b, p, "Qc", "Qmu", [
        ("nocodazole low", [_t("nocodazole low")]),
        ("+BDM", [_t("nocodazole low"), _t("BDM")]),
        ("+latrunculin", [_t("nocodazole low"), _t("latrunculin")])])
    ax_b.set_title("(b) inset: contractility (latrunculin, BDM)")
    overlay_full_boundary(ax_b, p, "Qc", np.linspace(0.0, 0.5, 6 if quick else 21))
    state_legend(ax_b)
    fig.tight_layout()
    return fig
