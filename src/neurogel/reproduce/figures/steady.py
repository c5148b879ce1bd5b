"""Steady states of the full model at finite eps: length-force and velocity-force relations
and the relaxation rate of static states (direct steady solvers, :mod:`neurogel.axoplasm`)."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ...analytic import metamodel, static_eps0
from ...axoplasm.stability import static_stability
from ...axoplasm.steady import stalling_threshold, static_branch, velocity_force
from ...parameters import Dimensionless
from .registry import register

CAPTION = ("Full model at finite eps (a = 0.1, w = 0.1, Qc = 0.3, Qmu = 0.03): (a) static "
           "length against the tip load, rising from Q_mu to the stalling threshold Q_s(eps) "
           "(eps -> 0 closed form dashed); (b) travelling-wave velocity V(Q), negative below "
           "Q_s (meta-model dotted); (c) relaxation rate of the slowest mode of the static "
           "state, scaled by eps, vanishing at Q_s.")

EPS = (1e-3, 1e-1, 10.0)


@register("steady", CAPTION, cost=2.5)
def make(quick: bool = False) -> Figure:
    """Draw the three panels from the steady solvers (``quick``: fewer points, n = 32)."""
    p = Dimensionless()
    n_pts, n = (12, 32) if quick else (40, 64)
    fig = Figure(figsize=(11, 3.4))
    ax_l, ax_v, ax_r = fig.subplots(1, 3)
    for k, eps in enumerate(EPS):
        q = p.replace(eps=eps)
        color = f"C{k}"
        br = static_branch(q, n_points=n_pts, n=n)
        ok = br.status.values >= 0
        ax_l.semilogy(br.Q.values[ok], br.length.values[ok], color=color, label=f"eps = {eps:g}")
        ax_l.axvline(br.attrs["Q_s"], color=color, ls=":", lw=0.8)
        Q_s = stalling_threshold(q, n=n).Q_s
        loads = np.linspace(p.Qmu - 0.05, 0.4, n_pts)
        vf = velocity_force(q, loads, n=n)
        ax_v.plot(loads, vf.wave_velocity.values, color=color, label=f"eps = {eps:g}")
        ax_v.plot(loads, [metamodel.motile_velocity(q.replace(Q=x)) for x in loads],
                  color=color, ls=":")
        gaps = Q_s - p.Qmu
        rel = np.linspace(0.05, 0.98, max(n_pts // 2, 5))
        rates = [static_stability(q.replace(Q=p.Qmu + r * gaps), n=min(n, 40)).leading_rate
                 for r in rel]
        ax_r.plot(rel, np.array(rates) / eps, color=color, marker="o", ms=3,
                  label=f"eps = {eps:g}")
    Q0 = np.linspace(p.Qmu + 1e-3, static_eps0.threshold(p) - 1e-4, 2 * n_pts)
    ax_l.semilogy(Q0, [static_eps0.static_length(p.replace(Q=x)).length for x in Q0],
                  color="k", ls="--", lw=1, label="eps -> 0")
    ax_l.set_xlabel("tip load Q [1]")
    ax_l.set_ylabel("static length l_s [1]")
    ax_l.set_title("(a) length-force")
    ax_l.legend(frameon=False, fontsize=8)
    ax_v.axhline(0.0, color="k", lw=0.5)
    ax_v.set_yscale("symlog", linthresh=1e-3)
    ax_v.set_xlabel("tip load Q [1]")
    ax_v.set_ylabel("wave velocity V [1]")
    ax_v.set_title("(b) velocity-force")
    ax_r.set_xlabel("(Q - Q_mu) / (Q_s - Q_mu) [1]")
    ax_r.set_ylabel("leading relaxation rate / eps [1]")
    ax_r.set_title("(c) stability of static states")
    ax_r.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    return fig
