"""Fig. 4: static length-force relations of Eq. eq_integ_length (eps -> 0) for several a and
w, with Qc - Qmu = 5."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...analytic import static_eps0
from ...equations import eq
from ...parameters import Dimensionless
from ...plotting import legend_below
from .registry import register

CAPTION = (f"Length-force relations of the static states ({eq('eq_integ_length')}) for several a "
           "(left, w = 0.1) and w (right, a = 0.1); Qc - Qmu = 5.")


def length_force_curve(p: Dimensionless, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Static lengths on ``n`` loads spread over (Qmu, Qs0) (closer near Qs0)."""
    qs0 = static_eps0.threshold(p)
    s = np.linspace(0.0, 1.0, n + 2)[1:-1]
    Q = p.Qmu + (qs0 - p.Qmu) * (1 - (1 - s) ** 2)
    L = np.array([static_eps0.static_length(p.replace(Q=q)).length for q in Q])
    return Q, L


@register("fig4", CAPTION)
def make(quick: bool = False) -> Figure:
    """Draw Fig. 4 (a) and (b)."""
    n = 25 if quick else 120
    fig = Figure(figsize=(9, 4.2))
    ax_a, ax_w = fig.subplots(1, 2)
    for a in (0.05, 0.1, 0.5, 1.0, 5.0):
        Q, L = length_force_curve(Dimensionless(w=0.1, a=a, Qc=5.0, Qmu=0.0), n)
        ax_a.plot(Q, L, label=f"a = {a:g}")
    for w in (0.05, 0.1, 0.3, 0.5, 0.8):
        Q, L = length_force_curve(Dimensionless(w=w, a=0.1, Qc=5.0, Qmu=0.0), n)
        ax_w.plot(Q, L, label=f"w = {w:g}")
    for ax, title in ((ax_a, "(a) w = 0.1"), (ax_w, "(b) a = 0.1")):
        ax.set_xlabel("Q - Qmu [1]")
        ax.set_ylabel("static length l [1]")
        ax.set_yscale("log")
        ax.set_title(title)
        legend_below(ax, ncol=3)
    fig.tight_layout()
    return fig
