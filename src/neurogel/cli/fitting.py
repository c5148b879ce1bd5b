"""What ``fit`` and ``fit-traces`` print: fitted values, their uncertainty and the posterior.

One layout for both commands.  In JSON every value is a number: each fitted parameter maps to
``{"value", "std", "low", "high", "unit"}`` (``low``/``high`` the central 95 % interval, ``null``
when the fit failed; ``value`` ``null`` too for a parameter the data do not determine) and
each posterior summary to ``{"mean", "std", "median", "q2.5", "q97.5", "unit"}``; the table
shows the same numbers as text.
"""

from __future__ import annotations

import math
from typing import Any

import xarray as xr

from ..results import Status
from ..uq.calibrate import FitResult

__all__ = ["fit_summary", "fit_table"]


def fit_summary(res: FitResult, post: xr.Dataset | None = None) -> dict[str, Any]:
    """Fitted parameters (and the posterior, when ``post`` is given) as numbers."""
    fitted: dict[str, dict[str, Any]] = {}
    for name, unit, value, std in zip(res.names, res.units, res.values, res.std, strict=True):
        low, high = res.interval(name) if res.success else (math.nan, math.nan)
        if res.status is Status.UNDETERMINED and not math.isfinite(std):
            value = math.nan  # the data do not determine it: the optimiser's end is arbitrary
        fitted[name] = {"value": float(value), "std": float(std), "low": low, "high": high,
                        "unit": unit}
    out: dict[str, Any] = {"parameters": fitted}
    if post is not None:
        out["posterior"] = {}
        for name, unit in zip(res.names, res.units, strict=True):
            c = post.sel(parameter=name)
            q = c["quantile"].values
            out["posterior"][name] = {"mean": float(c["mean"]), "std": float(c["std"]),
                                      "median": float(q[1]), "q2.5": float(q[0]),
                                      "q97.5": float(q[2]), "unit": unit}
        out["acceptance"] = post.attrs["acceptance_fraction"]
    return out


def fit_table(summary: dict[str, Any]) -> dict[str, Any]:
    """The rows of the plain-text table of a :func:`fit_summary` (plus any other keys)."""
    table = {f"{n} ({f['unit']})": (f"{f['value']:.6g} +- {f['std']:.3g} "
                                    f"(95%: {f['low']:.6g} .. {f['high']:.6g})")
             for n, f in summary["parameters"].items()}
    table.update({k: v for k, v in summary.items() if k not in ("parameters", "posterior")})
    for n, c in summary.get("posterior", {}).items():
        table[f"posterior {n} ({c['unit']})"] = (
            f"median {c['median']:.6g}, mean {c['mean']:.6g} +- {c['std']:.3g} "
            f"(95%: {c['q2.5']:.6g} .. {c['q97.5']:.6g})")
    return table
