"""Fig. 5(b): typical profiles of the microtubule velocity and density in the three phases
(collapse, static, motile) at eps = 0.001, a = 0.1, w = 0.1, Qc - Qmu = 0.3, computed with
the time-dependent solver of :mod:`neurogel.axoplasm`."""

from __future__ import annotations

from matplotlib.figure import Figure

from ...analytic import static_eps0
from ...axoplasm import AxoplasmProblem, SimulationResult, simulate
from ...parameters import Dimensionless
from ...plotting import STATE_LINE_COLOURS
from .registry import register

CAPTION = ("Profiles of the microtubule velocity v_mu and density rho against x/l in the three "
           "phases at eps = 0.001 (a = 0.1, w = 0.1, Qc - Qmu = 0.3): collapse (Q - Qmu = "
           "-0.02, during the retraction), static (Q - Qmu = 0.015, converged) and motile "
           "(Q - Qmu = 0.07, converged travelling front).")

BASE = Dimensionless(w=0.1, a=0.1, eps=1e-3, Qc=0.3, Qmu=0.0)
PHASES = {"collapse": -0.02, "static": 0.015, "motile": 0.07}


def phase_runs(n_cells: int) -> dict[str, SimulationResult]:
    """The three runs: collapse from l0 = 100 over 2/eps, static from the eps -> 0 static
    profile, motile from l0 = 100 until its velocity has converged."""
    out = {}
    p = BASE.replace(Q=PHASES["collapse"])
    out["collapse"] = simulate(AxoplasmProblem(p, l0=100.0, t_end=2.0 / p.eps),
                               n_cells=n_cells, n_saves=2, decide=False)
    p = BASE.replace(Q=PHASES["static"])
    s0 = static_eps0.static_length(p).length
    out["static"] = simulate(
        AxoplasmProblem(p, l0=s0, t_end=2e3 / p.eps,
                        rho0=lambda x: static_eps0.density(x, s0, p)),
        n_cells=n_cells, n_saves=2)
    # the figure draws the run's own converged front: the run waits for its transient (the
    # wave polish would decide, and stop, with V still 0.8 % below the wave)
    p = BASE.replace(Q=PHASES["motile"])
    out["motile"] = simulate(AxoplasmProblem(p, l0=100.0, t_end=500.0 / p.eps),
                             n_cells=n_cells, n_saves=2, polish=False)
    return out


@register("fig5b", CAPTION, cost=1.5, kernels=True)
def make(quick: bool = False) -> Figure:
    """Draw Fig. 5(b) from the final saved state of each run."""
    runs = phase_runs(48 if quick else 200)
    fig = Figure(figsize=(9, 3.6))
    ax_v, ax_r = fig.subplots(1, 2)
    for name, res in runs.items():
        ds = res.to_xarray().isel(time=-1)
        length = float(ds.length)
        label = f"{name} (l = {length:.3g})"
        colour = STATE_LINE_COLOURS[name]
        ax_v.plot(ds.x_face / length, ds.v_mu, label=label, color=colour)
        ax_r.plot(ds.x_cell / length, ds.rho, label=label, color=colour)
    ax_v.set_ylabel("microtubule velocity v_mu [1]")
    ax_r.set_ylabel("density rho [1]")
    for ax in (ax_v, ax_r):
        ax.set_xlabel("x / l [1]")
        ax.axhline(0.0 if ax is ax_v else 1.0, color="0.7", lw=0.8,
                   label="v_mu = 0" if ax is ax_v else "rho = 1")
        ax.legend(frameon=False, fontsize=7)
    fig.suptitle("eps = 0.001, a = 0.1, w = 0.1, Qc - Qmu = 0.3")
    fig.tight_layout()
    return fig
