"""Fig. 5(a): the (Q, eps) phase diagram of the axoplasm from the full model.

The grid is classified by a sweep (:mod:`neurogel.sweep`, method ``full``) at a = 0.1,
w = 0.1, Qc - Qmu = 0.3; the solid line is the stalling threshold ``Q_s(eps)`` computed
directly (one threshold solve per eps, recorded in the store), the dashed line the meta-model
threshold of Sec. II.H (n = 2, m = 1/5), and the exponent ``m`` fitted to the computed
boundary is shown beside the paper's 1/5.
"""

from __future__ import annotations

import json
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
from ..pool import sweep_workers
from .registry import register

if TYPE_CHECKING:
    import xarray as xr

    from ...sweep import Grid

__all__ = ["PHASES", "PhaseDiagramData", "phase_diagram_data", "plot_phase_diagram",
           "compute_store", "compute_dataset", "make"]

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
    from ...sweep.boundaries import fit_exponent

    if set(ds["state"].dims) != {"Q", "eps"}:
        raise ValueError(f"a phase diagram needs a sweep over exactly Q and eps, got dims "
                         f"{ds['state'].dims}")
    ds = ds.transpose("eps", "Q").load()
    base = base_from_attrs(ds.attrs)
    names = list(PHASES)
    state = np.asarray(ds["state"].values, dtype=object)
    codes = np.vectorize(lambda s: names.index(s) if s in names else names.index("failed"),
                         otypes=[int])(state)
    eps = np.asarray(ds["eps"].values, dtype=float)
    Q_s = _row_value(np.where(np.asarray(ds["done"].values), ds["Q_s"].values, np.nan))
    meta = np.array([metamodel.threshold(base.replace(eps=float(e))) for e in eps])
    fit = fit_exponent(base, eps, Q_s)
    return PhaseDiagramData(np.asarray(ds["Q"].values, dtype=float), eps, codes, base.Qmu, Q_s,
                            meta, fit.m, fit.rms, ds["eps"].attrs.get("scale") == "log")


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


def compute_dataset(n_Q: int, n_eps: int, workers: int | None = None) -> xr.Dataset:
    """Sweep Fig. 5(a)'s grid with the full model, the store kept in memory: the dataset
    of :func:`compute_store`'s store, without its writes and reads."""
    from ...sweep import run_sweep

    summary = run_sweep(_grid(n_Q, n_eps), "full", None, workers=workers)
    assert summary.store is not None  # a store in memory is handed back in the summary
    return summary.store.open_dataset()


@register("fig5a", CAPTION, cost=30)
def make(quick: bool = False) -> Figure:
    """Draw Fig. 5(a): 200 x 100 cells, or 21 x 6 with ``quick``."""
    ds = compute_dataset(21, 6, workers=1) if quick \
        else compute_dataset(200, 100, workers=sweep_workers())
    data = phase_diagram_data(ds)
    from ..paper_comparison.full_model import EXPONENT_EPS, full_model_exponent

    fig = Figure(figsize=(5.5, 4.2))
    ax = plot_phase_diagram(data, fig.subplots())
    fit, reason = full_model_exponent()
    ax.set_title(f"fitted m = {fit.m:.3f} on {len(EXPONENT_EPS)} eps in [1e-3, 10], as in the "
                 "report (paper: m = 1/5)" if fit is not None else f"m not fitted: {reason}",
                 fontsize=8)
    fig.tight_layout()
    return fig
