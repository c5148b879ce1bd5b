"""Predictions of the observables of :mod:`neurogel.uq.observations` for one parameter set.

* ``velocity`` / ``length``: the axoplasm towed at its tip by a force ``F`` (growth cone
  lifted, :mod:`neurogel.neurite.towing`), at the load ``Q = F / (E pi d^2/4)``, in the state
  that the route's point evaluator finds there: zero velocity and the static length when
  static, the travelling-wave velocity and an infinite length when motile, zero velocity and
  length when collapsed;
* ``neurite_velocity`` / ``neurite_length``: the whole neurite with its growth cone
  (Sec. IV.A).

Both come from a route of :mod:`neurogel.routes`, looked up by name: its threshold (once per
parameter set: ``Q_s`` does not depend on the load), its point evaluator at each force (the
forces in increasing order, continued from one to the next where the route has a
continuation, as :func:`neurogel.neurite.towing.tow_curve` does) and its whole-neurite
evaluator.  The default is the full model (:data:`~neurogel.routes.DEFAULT_ROUTE`); the
meta-model's closed forms, fast enough for a long MCMC run, are asked for by name.  A failed
solve predicts NaN.
"""

from __future__ import annotations

import math

import numpy as np

from ..parameters import Dimensionless
from ..results import State
from ..routes import DEFAULT_ROUTE, Route
from .groups import dimensionless_columns
from .model import check_route
from .observations import Observations
from .space import ParameterSpace

__all__ = ["predict"]

_TOWED = ("velocity", "length")


def _towed(route: Route, p: Dimensionless, g: dict[str, float], obs: Observations,
           out: np.ndarray) -> None:
    """The towed observations, written into ``out`` at their indices."""
    towed = [k for k, kind in enumerate(obs.observable) if kind in _TOWED]
    if not towed:
        return
    assert route.threshold is not None and route.point is not None  # a neurite route has both
    th = route.threshold(p)
    row = route.continuation() if route.continuation is not None else None
    for k in sorted(towed, key=lambda k: obs.force_pN[k]):
        at = p.replace(Q=float(obs.force_pN[k]) / g["force_scale"])
        r = route.point(at, th) if row is None else route.point(at, th, row=row)
        if not r.status.success:
            out[k] = math.nan
        elif obs.observable[k] == "velocity":
            out[k] = (0.0 if r.state is State.COLLAPSE else r.velocity) * g["velocity_scale"]
        else:
            out[k] = r.length * g["length_scale"]


def predict(space: ParameterSpace, x: np.ndarray, obs: Observations,
            route: str = DEFAULT_ROUTE) -> np.ndarray:
    """Predicted value of every observation at the point ``x`` of ``space`` by ``route``.

    Examples
    --------
    >>> space = ParameterSpace.from_specs(["sigma_mu=-90Pa:90Pa"])
    >>> obs = Observations.from_rows([("neurite_velocity", None, 10.0, 1.0)])
    >>> round(float(predict(space, np.array([-4.746]), obs, "metamodel")[0]), 2)
    10.0
    """
    chosen = check_route(route)
    x = np.asarray(x, dtype=float)
    g = {k: float(v[0]) for k, v in dimensionless_columns(space, x[None, :]).items()}
    p = Dimensionless(**{n: g[n] for n in Dimensionless.names()})
    out = np.full(obs.size, math.nan)
    _towed(chosen, p, g, obs, out)
    if any(kind not in _TOWED for kind in obs.observable):
        neurite = chosen.neurite(p)  # type: ignore[misc]
        for k, kind in enumerate(obs.observable):
            if kind not in _TOWED and neurite.state is not State.FAILED:
                out[k] = (neurite.velocity * g["velocity_scale"] if kind == "neurite_velocity"
                          else neurite.length * g["length_scale"])
    return out
