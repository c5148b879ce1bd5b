"""Drawing of whole-neurite phase diagrams (Figs. 6-8): states, contours and treated points.

The numbers come from :func:`neurogel.neurite.whole.phase_grid`; this module only draws.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.patches import Patch

from ...parameters import Dimensionless
from ...results import STATE_CODES, State
from ...treatments import Treatment, apply_treatments

__all__ = ["STATE_COLORS", "draw_phase", "mark_treatments", "state_legend",
           "overlay_full_boundary"]

#: Colours of collapse, static and motile (failed points are grey).
STATE_COLORS = {"failed": "0.6", "collapse": "#d9544d", "static": "#f2c85b", "motile": "#5aa469"}


def draw_phase(ax: Axes, ds: xr.Dataset, xlog: bool = False, ylog: bool = False,
               v_levels: Sequence[float] = (1, 3, 10, 30),
               l_levels: Sequence[float] = (0.1, 0.3, 1.0, 3.0)) -> None:
    """Colour ``ax`` by state and add velocity (um/h) and length (um) contours."""
    x, y = ds.x.values, ds.y.values
    codes = sorted((STATE_CODES[State(name)], colour) for name, colour in STATE_COLORS.items())
    cmap = ListedColormap([colour for _, colour in codes])
    norm = BoundaryNorm([code - 0.5 for code, _ in codes] + [codes[-1][0] + 0.5], cmap.N)
    shown = np.where(ds.state.values == STATE_CODES[State.UNDECIDED], STATE_CODES[State.FAILED],
                     ds.state.values)
    ax.pcolormesh(x, y, shown, cmap=cmap, norm=norm, shading="nearest")
    vel = np.where(ds.state.values == STATE_CODES[State.MOTILE], ds.velocity_um_per_h.values,
                   np.nan)
    length = np.where(ds.state.values == STATE_CODES[State.STATIC], ds.length_um.values, np.nan)
    if np.isfinite(vel).sum() > 3:
        cs = ax.contour(x, y, vel, levels=list(v_levels), colors="k", linewidths=0.7)
        ax.clabel(cs, fmt="%g um/h", fontsize=6)
    if np.isfinite(length).sum() > 3:
        cs = ax.contour(x, y, length, levels=list(l_levels), colors="0.35", linewidths=0.7,
                        linestyles="--")
        ax.clabel(cs, fmt="%g um", fontsize=6)
    if xlog:
        ax.set_xscale("log")
    if ylog:
        ax.set_yscale("log")
    ax.set_xlabel(ds.x.attrs["name"])
    ax.set_ylabel(ds.y.attrs["name"])


def mark_treatments(ax: Axes, base: Dimensionless, xname: str, yname: str,
                    regimens: Sequence[tuple[str, Sequence[Treatment]]]) -> None:
    """Mark the default point and the treated points, with arrows from the default.

    A treated point that also changes parameters outside the plane is drawn hollow and its
    label lists those changes.
    """
    ax.plot(getattr(base, xname), getattr(base, yname), marker="*", color="k", ms=11,
            ls="none", zorder=5)
    ax.annotate("default", (getattr(base, xname), getattr(base, yname)), fontsize=7,
                xytext=(4, 4), textcoords="offset points")
    offsets = ((4, -10), (4, 6), (4, -10), (-4, 6))
    for k, (label, treatments) in enumerate(regimens):
        q = apply_treatments(base, treatments)
        xq, yq = getattr(q, xname), getattr(q, yname)
        hidden = [k for k in Dimensionless.names()
                  if k not in (xname, yname) and getattr(q, k) != getattr(base, k)]
        extra = ", ".join(f"{k} x{getattr(q, k) / getattr(base, k):.2g}" for k in hidden)
        ax.annotate("", (xq, yq), (getattr(base, xname), getattr(base, yname)),
                    arrowprops=dict(arrowstyle="->", color="k", lw=0.8))
        ax.plot(xq, yq, marker="o", ls="none", ms=6, zorder=5,
                markerfacecolor="none" if hidden else "k", markeredgecolor="k")
        text = label + (f" ({extra})" if extra else "")
        dx, dy = offsets[k % len(offsets)]
        ax.annotate(text, (xq, yq), fontsize=6.5, xytext=(dx, dy), textcoords="offset points",
                    ha="left" if dx > 0 else "right")


def state_legend(ax: Axes) -> None:
    """Legend of the three state colours."""
    handles = [Patch(color=STATE_COLORS[k], label=k) for k in ("collapse", "static", "motile")]
    lines = ax.get_legend_handles_labels()[0]
    ax.legend(handles=handles + lines, fontsize=7, loc="upper right", framealpha=0.8)


def overlay_full_boundary(ax: Axes, base: Dimensionless, xname: str, x: np.ndarray,
                          yname: str = "Qmu") -> bool:
    """Draw the full model's static/motile boundary (in ``yname``) over ``x``; False if the
    steady solvers are unavailable."""
    try:
        from ...neurite.compare import motility_boundary

        y = motility_boundary(base, xname, x, yname)
    except ImportError:
        return False
    xlim, ylim = ax.get_xlim(), ax.get_ylim()
    ax.plot(x, y, color="k", ls="-.", lw=1.2, label="full model: static/motile")
    ax.set_xlim(xlim)
    ax.set_ylim(ylim)
    return True
