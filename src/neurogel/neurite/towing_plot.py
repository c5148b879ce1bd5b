"""Drawing of a towing result: length and velocity against the tip force (computes nothing).

The markers have the colours of the states (:mod:`neurogel.plotting`); the two thresholds of
the towed axoplasm (:mod:`neurogel.neurite.towing`), ``F_mu`` (retraction below it, elastic
elongation above) and ``F_s`` (growth above it), are dashed and dotted lines.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from matplotlib.figure import Figure

from ..plotting import STATE_COLOURS, STATE_LINE_COLOURS, STATE_ORDER, state_patches

__all__ = ["plot_towing"]


def _finite(x: Any) -> float:
    """A plotted value: NaN for a missing or infinite one (no marker)."""
    return float(x) if x is not None and math.isfinite(float(x)) else math.nan


def plot_towing(result: Mapping[str, Any]) -> Figure:
    """Figure of the result of ``neurogel tow`` (its ``--json`` mapping).

    Two panels over the tip force (pN): the static length (um) and the growth velocity
    (um/h) of each response, one marker per force in the colour of its state, with the
    thresholds ``F_mu_pN`` and ``F_s_pN`` marked.
    """
    responses = sorted(result["responses"], key=lambda r: r["force_pN"])
    force = [r["force_pN"] for r in responses]
    fig = Figure(figsize=(6.5, 6.0), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for ax, key, label in ((axes[0], "length_um", "static length (um)"),
                           (axes[1], "velocity_um_per_h", "growth velocity (um/h)")):
        values = [_finite(r[key]) for r in responses]
        ax.plot(force, values, color="0.6", lw=0.8, zorder=1)
        for f, v, r in zip(force, values, responses, strict=True):
            ax.plot(f, v, "o", ms=9, mfc=STATE_COLOURS[r["state"]],
                    mec=STATE_LINE_COLOURS[r["state"]], mew=1.0, zorder=2)
        for name, ls in (("F_mu_pN", "--"), ("F_s_pN", ":")):
            threshold = _finite(result.get(name))
            if not math.isnan(threshold):
                ax.axvline(threshold, color="k", lw=0.9, ls=ls,
                           label=f"{name[:-3]} = {threshold:.3g} pN")
        ax.set_ylabel(label)
    axes[1].set_xlabel("tip force (pN)")
    present = [s for s in STATE_ORDER if any(r["state"] == s for r in responses)]
    lines, _ = axes[0].get_legend_handles_labels()
    axes[0].legend(handles=state_patches(present) + lines, fontsize=8, frameon=False)
    fig.suptitle(f"towing, route {result['route']}, diameter {result['diameter_um']:.3g} um",
                 fontsize=10)
    return fig
