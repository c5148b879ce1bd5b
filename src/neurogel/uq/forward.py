"""Predictions of the observables of :mod:`neurogel.uq.observations` for one parameter set.

* ``velocity`` / ``length``: the axoplasm towed at its tip by a force ``F`` (growth cone
  lifted, :mod:`neurogel.neurite.towing`), at the load ``Q = F / (E pi d^2/4)``: zero velocity and
  the static length of Eq. finite_length for ``Q_mu < Q < Q_s``, the velocity of Eq.
  velocity_neurite_simplified and an infinite length for ``Q > Q_s``, zero length (collapse)
  for ``Q < Q_mu``;
* ``neurite_velocity`` / ``neurite_length``: the whole neurite with its growth cone
  (Sec. IV.A, :func:`neurogel.analytic.neurite.neurite_state_metamodel`).

Route ``metamodel`` uses the closed forms directly (fast enough for MCMC); route ``full``
calls :func:`neurogel.neurite.towing.tow` and :func:`neurogel.neurite.whole.solve_neurite_full` with
the free-boundary solvers, where a failed solve predicts NaN.
"""

from __future__ import annotations

import math

import numpy as np

from ..analytic import metamodel
from ..analytic.neurite import neurite_state_metamodel
from ..parameters import Dimensionless
from .groups import dimensionless_columns
from .model import check_route
from .observations import Observations
from .space import ParameterSpace

__all__ = ["predict"]


def _metamodel(p: Dimensionless, g: dict[str, float], obs: Observations) -> np.ndarray:
    out = np.empty(obs.size)
    neurite = None
    slope, Q_s = metamodel.axoplasm_slope(p), metamodel.threshold(p)  # independent of Q
    for k, kind in enumerate(obs.observable):
        Q = obs.force_pN[k] / g["force_scale"]
        if kind == "velocity":  # Eq. velocity_neurite_simplified
            out[k] = slope * max(Q - Q_s, 0.0) * g["velocity_scale"]
        elif kind == "length":
            out[k] = metamodel.static_length(p.replace(Q=Q)) * g["length_scale"]
        else:
            neurite = neurite or neurite_state_metamodel(p)
            out[k] = (neurite.velocity * g["velocity_scale"] if kind == "neurite_velocity"
                      else neurite.length * g["length_scale"])
    return out


def _full(space: ParameterSpace, x: np.ndarray, p: Dimensionless,
          obs: Observations) -> np.ndarray:
    from ..neurite.towing import tow
    from ..neurite.whole import solve_neurite_full

    phys = space.point(x)
    scales = phys.scales
    out = np.empty(obs.size)
    neurite = None
    for k, kind in enumerate(obs.observable):
        if kind in ("velocity", "length"):
            r = tow(p, float(obs.force_pN[k]), "full", phys)
            ok = r.status.success
            value = r.velocity_um_per_h if kind == "velocity" else r.length_um
        else:
            neurite = neurite or solve_neurite_full(p)
            ok = neurite.success
            value = (neurite.state.velocity * scales.velocity.magnitude
                     if kind == "neurite_velocity"
                     else neurite.state.length * scales.length.magnitude)
        out[k] = value if ok else math.nan
    return out


def predict(space: ParameterSpace, x: np.ndarray, obs: Observations,
            route: str = "metamodel") -> np.ndarray:
    """Predicted value of every observation at the point ``x`` of ``space``.

    Examples
    --------
    >>> space = ParameterSpace.from_specs(["sigma_mu=-90Pa:90Pa"])
    >>> obs = Observations.from_rows([("neurite_velocity", None, 10.0, 1.0)])
    >>> round(float(predict(space, np.array([-4.746]), obs)[0]), 2)
    10.0
    """
    check_route(route)
    x = np.asarray(x, dtype=float)
    g = {k: float(v[0]) for k, v in dimensionless_columns(space, x[None, :]).items()}
    p = Dimensionless(**{n: g[n] for n in Dimensionless.names()})
    if route == "metamodel":
        return _metamodel(p, g, obs)
    return _full(space, x, p, obs)
