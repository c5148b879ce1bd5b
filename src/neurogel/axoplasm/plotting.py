"""Drawing of time-dependent runs: l(t) and kymographs of rho and v_mu (computes nothing)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from .. import cf

__all__ = ["plot_run"]


def plot_run(ds: xr.Dataset) -> Figure:
    """Figure with ``l(t)`` and kymographs of ``rho(x, t)`` and ``v_mu(x, t)``.

    The kymographs are drawn on the moving mesh (each saved time at its own cell positions,
    values interpolated between saves, nothing drawn before ``t = 0`` or past the last
    save); the axes carry the units of the dataset (um, h, um/h from
    ``to_xarray(physical=True)``, or the dimensionless scales).  The decision time (the
    ``decision_time_*`` attribute, where the record ends) is marked on ``l(t)`` by a
    labelled vertical line.

    Parameters
    ----------
    ds : xarray.Dataset
        From :meth:`neurogel.axoplasm.SimulationResult.to_xarray`.
    """
    fig = Figure(figsize=(12, 3.6))
    ax_l, ax_rho, ax_vmu = fig.subplots(1, 3)
    t = ds.time.values
    t_label, x_label = _label("t", ds.time), _label("x", ds.x_cell)
    ax_l.plot(t, ds.length.values, label="run")
    if "decided_length" in ds:
        ax_l.axhline(float(ds.decided_length), color="0.4", linestyle="--",
                     label="decided static length")
    t_unit = ds.time.attrs.get("units", "1")
    decision = ds.attrs.get(cf.attribute_name("decision_time", t_unit))
    if decision is not None:
        shown = "" if t_unit == "1" else f" {t_unit}"
        ax_l.axvline(float(decision), color="0.2", linestyle=":",
                     label=f"decided {ds.attrs.get('state', '')} at t = "
                           f"{float(decision):.4g}{shown}")
        ax_l.plot([t[-1]], [ds.length.values[-1]], "o", color="C0", markersize=4)
    if "decided_length" in ds or decision is not None:
        ax_l.legend(loc="best", fontsize="small")
    ax_l.set_xlabel(t_label)
    ax_l.set_ylabel(_label("l(t)", ds.length))
    ax_l.set_title(f"{ds.attrs.get('state', '')}")
    tt_c = t[:, None] * (ds.x_cell.values * 0 + 1)
    tt_f = t[:, None] * (ds.x_face.values * 0 + 1)
    for ax, name, x, tt in ((ax_rho, "rho", ds.x_cell.values, tt_c),
                            (ax_vmu, "v_mu", ds.x_face.values, tt_f)):
        values = ds[name].values
        later = values[1:] if values.shape[0] > 2 else values   # the first state may be far off
        vmin, vmax = np.nanpercentile(later, [1.0, 99.0])
        mesh = ax.pcolormesh(x, tt, values, shading="gouraud", cmap="viridis", vmin=vmin,
                             vmax=vmax)
        fig.colorbar(mesh, ax=ax, label=_label(name, ds[name]))
        ax.set_xlabel(x_label)
        ax.set_ylabel(t_label)
        ax.set_ylim(t[0], t[-1])
        ax.set_title(f"kymograph of {name}")
    fig.tight_layout()
    return fig


def _label(symbol: str, var: xr.DataArray) -> str:
    """Axis label: the symbol and the unit, e.g. ``t (h)``; a pure number has none."""
    units = var.attrs.get("units", "1")
    return symbol if units == "1" else f"{symbol} ({units})"
