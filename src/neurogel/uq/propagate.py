"""Propagation of the parameter uncertainty of Table I to the whole-neurite state.

A sample of the physical parameters (:mod:`neurogel.uq.space`) is evaluated through the sweep
engine (:mod:`neurogel.uq.execute`) and summarised (:func:`summarise`) by

* the probability of each state (collapse / static / motile, and failed points), with Wilson
  intervals;
* the distribution of the velocity of the motile neurites (um/h) and of the length of the
  static ones (um): mean, and quantiles 5 %, 25 %, 50 %, 75 %, 95 %, each with its interval.

The intervals assume independent draws (``method="random"``); for ``sobol`` or ``lhs``
samples they are conservative.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..limits import CHUNK_POINTS
from ..results import STATE_NAMES, provenance
from ..routes import DEFAULT_ROUTE
from .execute import evaluate
from .space import ParameterSpace
from .stats import Estimate, mean, proportion, quantile

__all__ = ["QUANTILES", "Propagation", "propagate", "quantile_key", "summarise"]

#: Quantiles reported for velocities and lengths.
QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
_BOUNDS = ("estimate", "low", "high")


@dataclass(frozen=True)
class Propagation:
    """The evaluated sample (dimension ``sample``) and its summary (see :func:`summarise`)."""

    samples: xr.Dataset
    summary: xr.Dataset

    def probability(self, state: str) -> Estimate:
        """Probability of ``state`` with its interval."""
        s = self.summary["probability"].sel(state=state)
        return Estimate(float(s.sel(bound="estimate")), float(s.sel(bound="low")),
                        float(s.sel(bound="high")), int(self.summary.attrs["n_samples"]))

    def numbers(self) -> dict[str, Any]:
        """The summary as numbers, units named in the keys (the ``--json`` layout of ``uq``).

        ``n`` and ``level``; ``probabilities`` of each state; ``velocity_um_per_h`` (motile
        samples) and ``length_um`` (static samples), each with its count ``n``, ``mean`` and
        ``quantiles`` keyed ``q05``, ``q25``, ...  Every estimate reads
        ``{"estimate": x, "interval": [low, high]}`` at confidence ``level`` (``null`` where
        no sample has that state).

        Examples
        --------
        >>> out = propagate(ParameterSpace.table_i(["E"]), 8, route="metamodel").numbers()
        >>> sorted(out), out["probabilities"]["static"]["estimate"]
        (['length_um', 'level', 'n', 'probabilities', 'velocity_um_per_h'], 1.0)
        """
        s = self.summary

        def estimate(row: Any) -> dict[str, Any]:
            value, low, high = (float(x) for x in np.asarray(row))
            return {"estimate": value, "interval": [low, high]}

        def distribution(name: str, count: str) -> dict[str, Any]:
            return {"n": int(s[count]), "mean": estimate(s[f"{name}_mean"].values),
                    "quantiles": {quantile_key(q): estimate(row) for q, row in
                                  zip(QUANTILES, s[f"{name}_quantile"].values, strict=True)}}

        return {"n": int(s.attrs["n_samples"]), "level": float(s.attrs["level"]),
                "probabilities": {state: estimate(s["probability"].sel(state=state).values)
                                  for state in STATE_NAMES},
                "velocity_um_per_h": distribution("velocity", "n_motile"),
                "length_um": distribution("length", "n_static")}


def quantile_key(q: float) -> str:
    """``q05`` for the 5 % quantile."""
    return f"q{int(round(q * 100)):02d}"


def _triple(e: Estimate) -> list[float]:
    return [e.value, e.low, e.high]


def summarise(samples: xr.Dataset, level: float = 0.95) -> xr.Dataset:
    """State probabilities and velocity / length distributions of an evaluated sample.

    Returns
    -------
    xarray.Dataset
        ``probability`` (state, bound); ``velocity_mean`` and ``length_mean`` (bound);
        ``velocity_quantile`` and ``length_quantile`` (quantile, bound); ``n_motile`` and
        ``n_static``.  ``bound`` is (estimate, low, high) at confidence ``level``.
    """
    codes = samples["state"].values.astype(int)
    n = codes.size
    counts = np.bincount(codes, minlength=len(STATE_NAMES))
    prob = [_triple(proportion(int(k), n, level)) for k in counts]
    motile = codes == STATE_NAMES.index("motile")
    static = codes == STATE_NAMES.index("static")
    v = samples["velocity"].values[motile]
    length = samples["length"].values[static]
    data = {
        "probability": (("state", "bound"), np.array(prob),
                        {"units": "1", "long_name": "probability of each state"}),
        "velocity_mean": ("bound", _triple(mean(v, level)),
                          {"units": "um/h", "long_name": "mean velocity of motile neurites"}),
        "length_mean": ("bound", _triple(mean(length, level)),
                        {"units": "um", "long_name": "mean length of static neurites"}),
        "velocity_quantile": (("quantile", "bound"),
                              np.array([_triple(quantile(v, q, level)) for q in QUANTILES]),
                              {"units": "um/h"}),
        "length_quantile": (("quantile", "bound"),
                            np.array([_triple(quantile(length, q, level)) for q in QUANTILES]),
                            {"units": "um"}),
        "n_motile": ((), int(motile.sum()), {"units": "1", "long_name": "motile samples"}),
        "n_static": ((), int(static.sum()), {"units": "1", "long_name": "static samples"}),
    }
    coords = {"state": list(STATE_NAMES), "bound": list(_BOUNDS),
              "quantile": ("quantile", list(QUANTILES),
                           {"units": "1", "long_name": "probability level of the quantile"})}
    attrs = provenance(n_samples=int(n), level=float(level),
                       route=samples.attrs.get("route", ""),
                       space=samples.attrs.get("space", ""))
    return xr.Dataset(data, coords=coords, attrs=attrs)


def propagate(
    space: ParameterSpace, n: int, *, seed: int = 0, method: str = "random",
    route: str = DEFAULT_ROUTE, store: str | Path | None = None,
    chunk_size: int = CHUNK_POINTS, workers: int | None = None, scheduler: str | None = None,
    level: float = 0.95,
) -> Propagation:
    """Sample ``space`` ``n`` times (seeded), evaluate every point by ``route`` (by default
    the full model) and summarise; both datasets carry the route in their attribute
    ``route``.

    ``store``, ``chunk_size``, ``workers`` and ``scheduler`` choose how the sample is run
    (:func:`neurogel.uq.execute.evaluate`; ``workers=None``: local processes on every core);
    a store is resumed.

    Examples
    --------
    >>> space = ParameterSpace.table_i()
    >>> res = propagate(space, 64, seed=3)
    >>> res.summary.attrs["route"]
    'full'
    >>> e = res.probability("motile")
    >>> e.low <= e.value <= e.high
    True
    """
    X = space.sample(n, seed=seed, method=method)
    samples = evaluate(space, X, route, store=store, chunk_size=chunk_size, workers=workers,
                       scheduler=scheduler, attrs={"seed": int(seed), "sampler": method})
    return Propagation(samples, summarise(samples, level))
