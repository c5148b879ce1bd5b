"""Comparison of the routes to the whole-neurite state: meta-model, steady full model and
coupled simulation, in state, static length and velocity.

The meta-model's velocity law (Eq. velocity_neurite_simplified) depends on eps only through
``eta_eff = (1 + eps)^(-1/5)``, whereas the travelling waves of the full model speed up
roughly like ``sqrt(eps)`` (:mod:`neurogel.analytic.large_eps`); the comparison is therefore
made at eps = 1e-3 (the paper's value) and at eps = 1, across the three states.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import xarray as xr
from scipy.optimize import brentq

from ..analytic import growth_cone, metamodel
from ..analytic.neurite import NeuriteState
from ..parameters import PAPER_DEFAULTS, Dimensionless, ParameterError
from ..physical import PAPER_PHYSICAL
from ..results import STATE_CODES, State, provenance
from ..routes import DEFAULT_ROUTE, FullModelDifference, difference_from_full, get_route
from .whole import neurite_state, phase_grid, solve_neurite_full

__all__ = ["RouteComparison", "comparison_points", "compare_routes", "threshold_comparison",
           "motility_boundary", "compare_grid", "summarize_grid", "to_dataset"]


@dataclass(frozen=True)
class RouteComparison:
    """The states of one parameter point by the routes compared."""

    label: str
    params: Dimensionless
    metamodel: NeuriteState
    full: NeuriteState
    full_message: str
    simulation: NeuriteState | None = None

    @property
    def same_state(self) -> bool:
        """True when the meta-model and the full route agree on the state."""
        return self.metamodel.state is self.full.state

    def ratio(self, key: str, route: str = DEFAULT_ROUTE) -> float:
        """``route / metamodel`` of ``length`` or ``velocity`` (NaN where not comparable)."""
        other = getattr(self, route)
        a, b = getattr(other, key) if other is not None else math.nan, getattr(self.metamodel,
                                                                               key)
        if not (math.isfinite(a) and math.isfinite(b)) or b == 0.0:
            return math.nan
        return a / b

    @property
    def difference(self) -> FullModelDifference:
        """The meta-model's distance from the full model at this point: the relative
        difference of the static length (static) or the velocity (motile), or why there is
        none (:func:`neurogel.routes.difference_from_full`)."""
        d = difference_from_full("metamodel", self.metamodel, lambda name: self.full)
        assert d is not None  # the meta-model is an approximation
        return d

    def row(self) -> str:
        """One line: states, lengths (um) and velocities (um/h) by route (the simulation's
        when it ran), then the meta-model's relative difference from the full model."""
        L, V = PAPER_PHYSICAL.scales.length.magnitude, PAPER_PHYSICAL.scales.velocity.magnitude

        def cell(s: NeuriteState) -> str:
            if s.state.value == "motile":
                return f"motile {s.velocity * V:.4g} um/h"
            if s.state.value == "static":
                return f"static {s.length * L:.4g} um"
            return s.state.value

        d = self.difference
        versus = (f"{d.quantity} {100 * d.relative_difference:+.3g} %"
                  if d.relative_difference is not None else f"n/a: {d.reason}")
        sim = f" | sim: {cell(self.simulation):20s}" if self.simulation is not None else ""
        return (f"{self.label:20s} | meta: {cell(self.metamodel):20s} | full: "
                f"{cell(self.full):20s}{sim} | meta vs full: {versus}")


def comparison_points() -> dict[str, Dimensionless]:
    """Points across the phase diagram at eps = 1e-3 and eps = 1 (paper's other defaults).

    ``Qmu`` is varied across the three states (Q_gc = 0.0443 at the defaults) and ``Qc``
    lowered for a motile point with strong contractility inhibition.
    """
    points: dict[str, Dimensionless] = {}
    for eps in (1e-3, 1.0):
        for qmu in (0.05, 0.03, 0.0, -0.02, -0.05):
            points[f"eps={eps:g} Qmu={qmu:g}"] = PAPER_DEFAULTS.replace(eps=eps, Qmu=qmu)
        points[f"eps={eps:g} Qc=0.1"] = PAPER_DEFAULTS.replace(eps=eps, Qc=0.1)
    return points


def compare_routes(points: Mapping[str, Dimensionless], simulate: bool = False,
                   **sim_options: object) -> list[RouteComparison]:
    """States of every point by the meta-model and the full route (and the simulation).

    ``sim_options`` are passed to :func:`neurogel.neurite.dynamics.simulate_neurite`.
    """
    out = []
    for label, p in points.items():
        if not isinstance(p, Dimensionless):
            raise ParameterError(f"point {label!r} must be a Dimensionless instance")
        full = solve_neurite_full(p)
        sim = None
        if simulate:
            from .dynamics import simulate_neurite

            sim = simulate_neurite(p, **sim_options).state  # type: ignore[arg-type]
        out.append(RouteComparison(label, p, neurite_state(p, "metamodel"), full.state,
                                   full.message, sim))
    return out


def threshold_comparison(p: Dimensionless, eps: np.ndarray) -> xr.Dataset:
    """Stalling threshold ``Q_s`` of the meta-model and of the full model against ``eps``
    (the threshold evaluators of the two routes, :mod:`neurogel.routes`)."""
    eps = np.asarray(eps, dtype=float)
    if eps.ndim != 1 or eps.size == 0 or np.any(eps <= 0):
        raise ParameterError("eps must be a non-empty 1-D array of positive values")
    meta_threshold = get_route("metamodel", "threshold").threshold
    full_threshold = get_route("full", "threshold").threshold
    meta = np.array([meta_threshold(p.replace(eps=float(e))).Q_s for e in eps])
    results = [full_threshold(p.replace(eps=float(e))) for e in eps]
    full = np.array([r.Q_s if r.success else math.nan for r in results])
    return xr.Dataset({"Q_s_metamodel": ("eps", meta), "Q_s_full": ("eps", full),
                       "status": ("eps", [int(r.status) for r in results])},
                      coords={"eps": eps},
                      attrs=provenance(**{f"param_{k}": str(v) for k, v in p.to_dict().items()}))


def to_dataset(comparisons: list[RouteComparison]) -> xr.Dataset:
    """Comparisons as a Dataset over ``point`` (states as strings, lengths um, velocities um/h)."""
    L, V = PAPER_PHYSICAL.scales.length.magnitude, PAPER_PHYSICAL.scales.velocity.magnitude
    data: dict[str, tuple[str, list[object]]] = {}
    for route in ("metamodel", "full", "simulation"):
        states = [getattr(c, route) for c in comparisons]
        if all(s is None for s in states):
            continue
        data[f"state_{route}"] = ("point", [s.state.value if s else "" for s in states])
        data[f"length_um_{route}"] = ("point", [s.length * L if s else math.nan for s in states])
        data[f"velocity_um_per_h_{route}"] = ("point", [s.velocity * V if s else math.nan
                                                        for s in states])
        data[f"Q_tip_{route}"] = ("point", [s.Q_tip if s else math.nan for s in states])
    differences = [c.difference for c in comparisons]
    data["relative_difference_metamodel_from_full"] = (
        "point", [math.nan if d.relative_difference is None else d.relative_difference
                  for d in differences])
    data["compared_quantity"] = ("point", [d.quantity for d in differences])
    data["not_compared_because"] = ("point", [d.reason for d in differences])
    routes = ", ".join(r for r in ("metamodel", "full", "simulation") if f"state_{r}" in data)
    return xr.Dataset(data, coords={"point": [c.label for c in comparisons]},
                      attrs=provenance(route=routes))


def motility_boundary(p: Dimensionless, x_name: str, x_values: np.ndarray,
                      y_name: str = "Qmu", width: float = 0.01) -> np.ndarray:
    """Value of ``y_name`` at which the full-model neurite starts to move, on a line in x.

    The boundary is ``Q_gc = Q_s`` with the full model's stalling threshold.  For
    ``y_name = "vp"`` it is explicit, ``vp = Q_s / (sqrt(a) T)``
    (:func:`~neurogel.analytic.growth_cone.stalling_polymerisation`; ``Q_s`` does not depend on
    vp).  For ``"Qmu"`` and ``"Qc"`` the root is bracketed within ``width`` (in Q_s units) of
    the meta-model's boundary ``Qmu = (1 + f) Q_gc - f Qc``.  NaN where the bracket holds no
    root, a threshold solve fails, the root is negative (``Qc``) or exceeds ``Q_gc`` (``Qmu``:
    the neurite collapses there whatever Q_s).
    """
    from ..axoplasm.steady import stalling_threshold

    if not (math.isfinite(width) and width > 0):
        raise ParameterError(f"width must be finite and > 0, got {width!r}")
    if y_name not in ("Qmu", "Qc", "vp"):
        raise ParameterError(f"y_name must be 'Qmu', 'Qc' or 'vp', got {y_name!r}")

    def threshold(q: Dimensionless) -> float:
        r = stalling_threshold(q)
        if int(r.status) < 0:
            raise ArithmeticError(r.message)
        return float(r.Q_s)

    out = np.full(np.shape(x_values), math.nan)
    for i, x in enumerate(np.asarray(x_values, dtype=float)):
        q = p.replace(**{x_name: float(x)})
        try:
            if y_name == "vp":
                out[i] = growth_cone.stalling_polymerisation(q, threshold(q))
                continue
            f = metamodel.f_eff(q)
            if y_name == "Qmu":
                guess, half = (1.0 + f) * q.Q_gc - f * q.Qc, width
            else:
                guess, half = ((1.0 + f) * q.Q_gc - q.Qmu) / f, width / f

            def excess(y: float, q: Dimensionless = q) -> float:
                return q.Q_gc - threshold(q.replace(**{y_name: y}))

            lo = guess - half if y_name == "Qmu" else max(guess - half, 0.0)
            root = brentq(excess, lo, guess + half, xtol=1e-7)
        except (ValueError, ArithmeticError):
            continue
        if y_name == "Qmu" and root >= q.Q_gc:
            continue  # above Q_gc the neurite collapses
        out[i] = root
    return out


def compare_grid(base: Dimensionless, x: tuple[str, np.ndarray], y: tuple[str, np.ndarray]
                 ) -> xr.Dataset:
    """Both routes on a grid of two parameters (see :func:`neurogel.neurite.whole.phase_grid`).

    Variables carry the suffixes ``_metamodel`` and ``_full``; ``agree`` is True where the
    states coincide, ``velocity_ratio`` and ``length_ratio`` are full / meta-model where both
    are motile (static).
    """
    meta, full = phase_grid(base, x, y, "metamodel"), phase_grid(base, x, y, "full")
    ds = xr.merge([meta.rename({k: f"{k}_metamodel" for k in meta.data_vars}),
                   full.rename({k: f"{k}_full" for k in full.data_vars})],
                  combine_attrs="drop_conflicts")
    both_motile = (ds.state_metamodel == 2) & (ds.state_full == 2)
    both_static = (ds.state_metamodel == 1) & (ds.state_full == 1)
    ds["agree"] = ds.state_metamodel == ds.state_full
    ds["velocity_ratio"] = (ds.velocity_um_per_h_full / ds.velocity_um_per_h_metamodel
                            ).where(both_motile)
    ds["length_ratio"] = (ds.length_um_full / ds.length_um_metamodel).where(both_static)
    ds.attrs.update(meta.attrs)
    ds.attrs["method"] = "metamodel vs full"
    return ds


def summarize_grid(ds: xr.Dataset) -> dict[str, float]:
    """Fraction of agreeing states and the ranges of the velocity and length ratios."""
    def span(v: xr.DataArray) -> tuple[float, float]:
        vals = v.values[np.isfinite(v.values)]
        return (float(vals.min()), float(vals.max())) if vals.size else (math.nan, math.nan)

    v_lo, v_hi = span(ds.velocity_ratio)
    l_lo, l_hi = span(ds.length_ratio)
    return {"points": int(ds.agree.size), "agree_fraction": float(ds.agree.mean()),
            "failed_full": int((ds.state_full == STATE_CODES[State.FAILED]).sum()),
            "velocity_ratio_min": v_lo, "velocity_ratio_max": v_hi,
            "length_ratio_min": l_lo, "length_ratio_max": l_hi}
