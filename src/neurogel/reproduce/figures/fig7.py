"""Fig. 7: perturbations of the acto-myosin meshwork (cytochalasin, blebbistatin) in the
(v_p, Q_c) plane, at the paper's defaults and at the motile reference; whole-neurite states
from the full model (sweep engine), the meta-model's dashed beside them."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...neurite.trends import reference_points
from .neurite_phase import HIGH, Path2D, PhaseAxes, finish, grid_size, phase_panel
from .registry import register

CAPTION = ("Whole-neurite phase diagram in the vp-Qc plane under acto-myosin perturbations, "
           "full model (colours, solid lines) with the meta-model dashed: dose paths of low "
           "cytochalasin (vp down), high cytochalasin (Qc down as well), blebbistatin (Qc "
           "down) and blebbistatin with low cytochalasin at the same dose; (a) at the paper's "
           "defaults, (b) at the motile reference of neurogel.neurite.trends. Contours: "
           "velocity (um/h) and static length (um).")


@register("fig7", CAPTION, cost=30)
def make(quick: bool = False) -> Figure:
    """Draw Fig. 7 at the two reference points."""
    n = grid_size(quick)
    plane = PhaseAxes("vp", np.linspace(0.0, 0.3, n), "Qc", np.linspace(0.0, 0.5, n))
    paths = [Path2D("cytochalasin low", ("cytochalasin",), 0.0, 0.5),
             Path2D("cytochalasin high", ("cytochalasin",), HIGH),
             Path2D("blebbistatin", ("blebbistatin",)),
             Path2D("blebbistatin + cytochalasin low", ("blebbistatin", "cytochalasin"), 0.0,
                    0.5)]
    fig = Figure(figsize=(11, 6.2))
    texts = []
    for ax, (tag, (name, p)) in zip(fig.subplots(1, 2), zip("ab", reference_points().items(),
                                                            strict=True), strict=True):
        texts += phase_panel(ax, p, plane, paths, f"({tag}) {name}, Qmu = {p.Qmu:.3g}", quick)
    return finish(fig, texts)
