"""Fig. 5(a): the (Q, eps) phase diagram of the axoplasm from the full model.

The grid at a = 0.1, w = 0.1, Qc - Qmu = 0.3 is classified as a sweep of the ``full`` route
(:mod:`neurogel.sweep`) classifies it: by the full model's stalling threshold ``Q_s(eps)``
of each eps row and the state rule (:func:`classified_grid`).  The solid line is that
threshold, the dashed line the meta-model threshold of Sec. II.H (n = 2, m = 1/5), and the
exponent ``m`` fitted to the computed boundary is shown beside the paper's 1/5.  A store of
such a sweep, with the static lengths and wave velocities of its points, is drawn the same
way (:func:`phase_diagram_data`, ``neurogel sweep --plot``).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure

from ...analytic import metamodel
from ...parameters import Dimensionless
from ...plotting import STATE_COLOURS, STATE_ORDER, cell_edges, group_label, state_patches
from .registry import register

if TYPE_CHECKING:
    from ...sweep import Grid

__all__ = ["PHASES", "PhaseDiagramData", "phase_diagram_data", "classified_grid",
           "plot_phase_diagram", "compute_store", "make"]

CAPTION = ("Phase diagram of the axoplasm in the (Q, eps) plane from the full model, a = 0.1, "
           "w = 0.1, Qc - Qmu = 0.3; solid: computed stalling threshold Q_s(eps), dashed: "
           "meta-model (n = 2, m = 1/5), with the exponent m fitted to the computed boundary.")

#: Phases in drawing order with their colours.
PHASES: dict[str, str] = {s: STATE_COLOURS[s] for s in STATE_ORDER}

#: Fixed groups of Fig. 5(a) (Qc - Qmu = 0.3, Qmu = 0).
FIG5A_BASE = Dimensionless(w=0.1, a=0.1, Qc=0.3, Qmu=0.0)


@dataclass(frozen=True)
class PhaseDiagramData:
    """What Fig. 5(a) draws: the classified grid and the boundaries, ready to plot."""

    Q: np.ndarray
    eps: np.ndarray
    codes: np.ndarray
    Q_mu: float
    Q_s: np.ndarray
    Q_s_meta: np.ndarray
    m_fit: float
    m_rms: float
    log_eps: bool


def base_from_attrs(attrs: dict[str, Any]) -> Dimensionless:
    """The fixed groups of a sweep store, from its ``sweep_spec`` attribute."""
    spec = json.loads(attrs["sweep_spec"])
    return Dimensionless.from_dict(spec["grid"]["base"])


def phase_diagram_data(ds: Any) -> PhaseDiagramData:
    """Extract Fig. 5(a)'s ingredients from a (Q, eps) sweep dataset.

    Raises
    ------
    ValueError
        If the dataset's dimensions are not exactly ``Q`` and ``eps``.
    """
    if set(ds["state"].dims) != {"Q", "eps"}:
        raise ValueError(f"a phase diagram needs a sweep over exactly Q and eps, got dims "
                         f"{ds['state'].dims}")
    ds = ds.transpose("eps", "Q").load()
    names = list(PHASES)
    state = np.asarray(ds["state"].values, dtype=object)
    codes = np.vectorize(lambda s: names.index(s) if s in names else names.index("failed"),
                         otypes=[int])(state)
    Q_s = _row_value(np.where(np.asarray(ds["done"].values), ds["Q_s"].values, np.nan))
    return _diagram(base_from_attrs(ds.attrs), np.asarray(ds["Q"].values, dtype=float),
                    np.asarray(ds["eps"].values, dtype=float), codes, Q_s,
                    ds["eps"].attrs.get("scale") == "log")


def classified_grid(n_Q: int, n_eps: int) -> PhaseDiagramData:
    """Fig. 5(a)'s ``n_Q`` x ``n_eps`` grid classified as a sweep of the ``full`` route
    classifies it, without solving its points.

    Each eps row gets the threshold that sweep computes once per row
    (:func:`neurogel.sweep.boundaries.stalling_boundary`, each eps from the route's own
    first guess), and each point the state of the rule
    :func:`neurogel.results.classify`, which is the sweep's state (the static length or
    wave velocity it then solves for leaves the state as it is:
    :mod:`neurogel.sweep.continuation`).  The figure draws neither, and their solves were
    nine tenths of the sweep's cost.  A row whose threshold fails is ``failed``, as in
    the sweep.
    """
    from ...results import classify
    from ...sweep.boundaries import stalling_boundary

    grid = _grid(n_Q, n_eps)
    Q_axis, eps_axis = grid.axes
    Q = np.asarray(Q_axis.values, dtype=float)
    eps = np.asarray(eps_axis.values, dtype=float)
    boundary = stalling_boundary(grid.base, eps, "full", continued=False)
    names = list(PHASES)
    codes = np.full((eps.size, Q.size), names.index("failed"))
    Q_s = np.full(eps.size, np.nan)
    for i, (q_s, status) in enumerate(zip(boundary.Q_s.values, boundary.status.values,
                                          strict=True)):
        if status >= 0 and math.isfinite(q_s):
            Q_s[i] = q_s
            codes[i] = [names.index(classify(grid.base.Qmu, float(q_s), float(q)).value)
                        for q in Q]
    return _diagram(grid.base, Q, eps, codes, Q_s, eps_axis.scale == "log")


def _diagram(base: Dimensionless, Q: np.ndarray, eps: np.ndarray, codes: np.ndarray,
             Q_s: np.ndarray, log_eps: bool) -> PhaseDiagramData:
    """The :class:`PhaseDiagramData` of classified cells and the threshold of each row, with
    the meta-model's threshold and the exponent fitted to ``Q_s``."""
    from ...sweep.boundaries import fit_exponent

    meta = np.array([metamodel.threshold(base.replace(eps=float(e))) for e in eps])
    fit = fit_exponent(base, eps, Q_s)
    return PhaseDiagramData(Q, eps, codes, base.Qmu, Q_s, meta, fit.m, fit.rms, log_eps)


def _row_value(values: np.ndarray) -> np.ndarray:
    """First finite entry of each row (``Q_s`` is the same along a row), NaN if none."""
    finite = np.isfinite(values)
    first = np.argmax(finite, axis=1)
    out = values[np.arange(values.shape[0]), first]
    return np.where(finite.any(axis=1), out, np.nan)


def plot_phase_diagram(data: PhaseDiagramData, ax: Axes) -> Axes:
    """Draw the classified cells, ``Q_mu``, the computed ``Q_s(eps)`` and the meta-model."""
    cmap = ListedColormap(list(PHASES.values()))
    x = data.Q - data.Q_mu
    ax.pcolormesh(cell_edges(x, False), cell_edges(data.eps, data.log_eps), data.codes, cmap=cmap,
                  vmin=-0.5, vmax=len(PHASES) - 0.5, shading="flat", rasterized=True)
    ax.plot(data.Q_s - data.Q_mu, data.eps, color="k", lw=1.5, label="Q_s (full model)")
    ax.plot(data.Q_s_meta - data.Q_mu, data.eps, color="k", lw=1.5, ls="--",
            label="Q_s (meta-model, m = 1/5)")
    ax.axvline(0.0, color="k", lw=0.8, ls=":", label="Q = Q_mu")
    if data.log_eps:
        ax.set_yscale("log")
    ax.set_xlabel("Q - Q_mu, tip load above the stall load [1]")
    ax.set_ylabel(group_label("eps"))
    present = sorted(set(np.unique(data.codes).tolist()))
    handles = state_patches([list(PHASES)[c] for c in present])
    ax.legend(handles=handles + ax.get_legend_handles_labels()[0], frameon=True, fontsize=8,
              loc="lower left")
    ax.set_title(f"fitted m = {data.m_fit:.3f} on this grid (paper: m = 1/5)", fontsize=9)
    return ax


def _grid(n_Q: int, n_eps: int) -> Grid:
    """Fig. 5(a)'s grid: ``n_Q`` loads by ``n_eps`` values of ``eps``."""
    from ...sweep import Grid, parse_axis

    return Grid(FIG5A_BASE, (parse_axis(f"Q=-0.02:0.06:{n_Q}"),
                             parse_axis(f"eps=1e-3:10:{n_eps}:log")))


def compute_store(path: Path, n_Q: int, n_eps: int, workers: int | None = None) -> Path:
    """Sweep Fig. 5(a)'s grid with the full model into the store ``path`` (resumable)."""
    from ...sweep import run_sweep

    run_sweep(_grid(n_Q, n_eps), "full", path, workers=workers)
    return path


@register("fig5a", CAPTION, cost=30)
def make(quick: bool = False) -> Figure:
    """Draw Fig. 5(a): 200 x 100 cells, or 21 x 6 with ``quick``."""
    data = classified_grid(21, 6) if quick else classified_grid(200, 100)
    from ..paper_comparison.full_model import EXPONENT_EPS, full_model_exponent

    fig = Figure(figsize=(5.5, 4.2))
    ax = plot_phase_diagram(data, fig.subplots())
    fit, reason = full_model_exponent()
    ax.set_title(f"fitted m = {fit.m:.3f} on {len(EXPONENT_EPS)} eps in [1e-3, 10], as in the "
                 "report (paper: m = 1/5)" if fit is not None else f"m not fitted: {reason}",
                 fontsize=8)
    fig.tight_layout()
    return fig
