"""Fig. 8: perturbations of the substrate adhesion in the paper's order: (a) trypsin and
blebbistatin in the (a, Q_c) plane, (b) cytochalasin against the adhesivity in the (a, v_p)
plane; whole-neurite states from the full model (sweep engine), the meta-model's dashed."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...parameters import PAPER_DEFAULTS
from .neurite_phase import Path2D, PhaseAxes, finish, grid_size, phase_panel
from .registry import register

CAPTION = ("Whole-neurite phase diagrams under adhesion perturbations at the paper's "
           "defaults, full model (colours, solid lines) with the meta-model dashed: (a) a-Qc "
           "plane with the dose paths of trypsin (a down), blebbistatin (Qc down) and "
           "blebbistatin with the adhesion loss speculated for laminin (trypsin at the same "
           "dose); (b) a-vp plane with low cytochalasin (vp down) alone and with trypsin. "
           "Contours: velocity (um/h) and static length (um).")


@register("fig8", CAPTION, cost=33)
def make(quick: bool = False) -> Figure:
    """Draw Fig. 8 (a) and (b)."""
    n = grid_size(quick)
    p = PAPER_DEFAULTS
    a = np.logspace(np.log10(5e-3), 1, n)
    fig = Figure(figsize=(11, 6.2))
    ax_a, ax_b = fig.subplots(1, 2)
    texts = phase_panel(ax_a, p, PhaseAxes("a", a, "Qc", np.linspace(0.0, 0.5, n), x_log=True),
                        [Path2D("trypsin", ("trypsin",)),
                         Path2D("blebbistatin", ("blebbistatin",)),
                         Path2D("blebbistatin + trypsin", ("blebbistatin", "trypsin"))],
                        "(a) adhesion and contractility", quick)
    texts += phase_panel(ax_b, p, PhaseAxes("a", a, "vp", np.linspace(0.0, 0.3, n),
                                            x_log=True),
                         [Path2D("trypsin", ("trypsin",)),
                          Path2D("cytochalasin low", ("cytochalasin",), 0.0, 0.5),
                          Path2D("trypsin + cytochalasin low", ("trypsin", "cytochalasin"),
                                 0.0, 0.5)],
                         "(b) adhesion and polymerisation", quick)
    return finish(fig, texts)
