"""The paper's Figs. 3-8: labels, captions and the claims they support."""

from __future__ import annotations

import re
from dataclasses import dataclass

from ...equations import eq

__all__ = ["PaperFigure", "PAPER_FIGURES", "paper_figure", "cited_figures"]


@dataclass(frozen=True)
class PaperFigure:
    """A figure of the paper: its number, LaTeX label, caption and the claim it supports."""

    number: int
    label: str
    caption: str
    claim: str


#: Figures 3-8 of the paper, as printed (captions shortened to their content).
PAPER_FIGURES: dict[int, PaperFigure] = {f.number: f for f in (
    PaperFigure(3, "fig:Scheme_VQ",
                "(a) Velocity-force relation in the absence of a cortical acto-myosin network. "
                "(b) Velocity-force relation in the absence of a microtubule network. "
                "(c) Two-threshold velocity-force relation in the general case.",
                "Without cortex the neurite grows for Q > Qmu and collapses below, with "
                "V = p sqrt(eps(1 + 1/a))/sqrt(1 + p); without microtubules it moves at "
                "(Q - Qc)/sqrt(a) for Q >= Qc and collapses below; in general there are two "
                "thresholds, Qmu and Q_s, with static states between them."),
    PaperFigure(4, "fig:lengthstatic",
                f"Length-force relations for the static solutions given by {eq('eq_integ_length')} "
                "for different values of a (a) and w (b). Parameter Qc - Qmu = 5.",
                "The static length increases monotonically from 0 to infinity between Qmu and "
                "Qs0."),
    PaperFigure(5, "fig:phasediag",
                "(a) Numerically constructed phase diagram of the axoplasm, a = 0.1, w = 0.1, "
                "Qc - Qmu = 0.3; dashed: the meta-model. (b) Typical steady profiles of the "
                "microtubule velocity and density in the three phases for eps = 0.001.",
                "In the (Q, eps) plane: collapse for Q < Qmu, static for Qmu <= Q <= Q_s, "
                "motile for Q > Q_s, with Qmu < Q_s < Qs0; collapse comes with a backward "
                "microtubule flow along the whole axoplasm, motion with a flow increasing "
                "towards the tip and a boundary layer there."),
    PaperFigure(6, "fig:phasedrugs1",
                "Perturbation of the microtubule network by nocodazole, taxol (inset: "
                "latrunculin and BDM reducing Qc): whole-neurite phase diagrams from Qmu, Q_s "
                "and Q_gc at the default parameters.",
                "Nocodazole (Qmu up) stops or collapses the neurite, a collapse rescued by "
                "latrunculin or BDM (Qc down); high taxol (eps down) slows elongation."),
    PaperFigure(7, "fig:phasedrugs2",
                "Perturbations of the acto-myosin meshwork by cytochalasin and blebbistatin: "
                "whole-neurite phase diagram from Qmu, Q_s and Q_gc.",
                "Low cytochalasin (vp down) reduces the velocity, high cytochalasin (Qc down) "
                "increases it; blebbistatin (Qc down) initiates motility, which cytochalasin "
                "abolishes."),
    PaperFigure(8, "fig:phaseadhe",
                "Perturbations of the substrate adhesion by trypsin, blebbistatin and "
                "cytochalasin: whole-neurite phase diagrams from Qmu, Q_s and Q_gc.",
                "Trypsin (a down) leads to collapse or stall; blebbistatin lowers motility on "
                "less adherent substrates; the slowing by cytochalasin is attenuated on more "
                "adhesive substrates."),
)}


def paper_figure(name: str) -> PaperFigure | None:
    """The paper's figure a registered figure name refers to (``"fig5"``, ``"fig5b"``...).

    Examples
    --------
    >>> paper_figure("fig4").label
    'fig:lengthstatic'
    >>> paper_figure("convergence") is None
    True
    """
    match = re.match(r"fig(\d+)", name)
    return PAPER_FIGURES.get(int(match.group(1))) if match else None


def cited_figures(source: str) -> set[int]:
    """Numbers of the figures a row's ``source`` cites (``"Fig. 5(a)"``, ``"Figs. 6-8"``).

    Examples
    --------
    >>> sorted(cited_figures("Sec. IV.C, Table II, Figs. 6-8"))
    [6, 7, 8]
    >>> sorted(cited_figures("Fig. 4, Sec. II.F")), cited_figures("Table I")
    ([4], set())
    """
    out: set[int] = set()
    for first, last in re.findall(r"Figs?\. (\d+)(?:\(\w\))?(?:-(\d+))?", source):
        out.update(range(int(first), int(last or first) + 1))
    return out
