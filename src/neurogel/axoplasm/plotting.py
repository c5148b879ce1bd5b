"""Drawing of time-dependent runs: l(t) and kymographs of rho and v_mu (computes nothing)."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

__all__ = ["plot_run"]


def plot_run(ds: xr.Dataset) -> Figure:
    """Figure with ``l(t)`` and kymographs of ``rho(x, t)`` and ``v_mu(x, t)``.

    Parameters
    ----------
    ds : xarray.Dataset
        From :meth:`neurogel.axoplasm.SimulationResult.to_xarray`.
    """
    fig = Figure(figsize=(12, 3.6))
    ax_l, ax_rho, ax_vmu = fig.subplots(1, 3)
    t = ds.time.values
    ax_l.plot(t, ds.length.values)
    ax_l.set_xlabel("t")
    ax_l.set_ylabel("l(t)")
    ax_l.set_title(f"{ds.attrs.get('state', '')}")
    tt_c = t[:, None] * (ds.x_cell.values * 0 + 1)
    tt_f = t[:, None] * (ds.x_face.values * 0 + 1)
    for ax, values, x, tt, label in (
            (ax_rho, ds.rho.values, ds.x_cell.values, tt_c, "rho"),
            (ax_vmu, ds.v_mu.values, ds.x_face.values, tt_f, "v_mu")):
        later = values[1:] if values.shape[0] > 2 else values   # the first state may be far off
        vmin, vmax = np.nanpercentile(later, [1.0, 99.0])
        mesh = ax.pcolormesh(x, tt, values, shading="nearest", cmap="viridis", vmin=vmin,
                             vmax=vmax)
        fig.colorbar(mesh, ax=ax, label=label)
        ax.set_xlabel("x")
        ax.set_ylabel("t")
        ax.set_title(f"kymograph of {label}")
    fig.tight_layout()
    return fig
