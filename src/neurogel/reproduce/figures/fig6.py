"""Fig. 6: perturbations of the microtubule network (nocodazole, taxol, epothilone B) in the
(eps, Q_mu) plane, with the contractility inset (latrunculin, BDM) in the (Q_c, Q_mu) plane.

States, velocities and static lengths of the whole neurite from the full model (sweep engine),
the meta-model's dashed beside them (:mod:`.neurite_phase`)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...parameters import PAPER_DEFAULTS
from .neurite_phase import HIGH, Path2D, PhaseAxes, finish, grid_size, phase_panel
from .registry import register

CAPTION = ("Whole-neurite phase diagrams under microtubule perturbations, full model (colours, "
           "solid lines) with the meta-model dashed: (a) eps-Qmu plane with the dose paths of "
           "nocodazole (Qmu up), epothilone B (Qmu down) and taxol (low: Qmu down; high: eps "
           "down); (b) inset, Qc-Qmu plane, with BDM and latrunculin (Qc down) alone and after "
           "nocodazole at the same dose. Contours: velocity (um/h) and static length (um); "
           "markers: the full dose, filled with the full model's state there.")


@register("fig6", CAPTION, cost=33)
def make(quick: bool = False) -> Figure:
    """Draw Fig. 6 (a) and its inset (b)."""
    n = grid_size(quick)
    p = PAPER_DEFAULTS
    qmu = np.linspace(-0.06, 0.1, n)
    fig = Figure(figsize=(11, 6.2))
    ax_a, ax_b = fig.subplots(1, 2)
    texts = phase_panel(ax_a, p, PhaseAxes("eps", np.logspace(-6, 1, n), "Qmu", qmu,
                                           x_log=True), [
        Path2D("nocodazole", ("nocodazole",)), Path2D("epothilone B", ("epothilone B",)),
        Path2D("taxol low", ("taxol",), 0.0, 0.5), Path2D("taxol high", ("taxol",), HIGH)],
        "(a) microtubule perturbations", quick)
    texts += phase_panel(ax_b, p, PhaseAxes("Qc", np.linspace(0.0, 0.5, n), "Qmu", qmu), [
        Path2D("nocodazole", ("nocodazole",)), Path2D("BDM", ("BDM",)),
        Path2D("latrunculin", ("latrunculin",)),
        Path2D("nocodazole + BDM", ("nocodazole", "BDM")),
        Path2D("nocodazole + latrunculin", ("nocodazole", "latrunculin"))],
        "(b) inset: contractility (latrunculin, BDM)", quick)
    return finish(fig, texts)
