"""The quantities of interest of one physical parameter set: whole-neurite state, velocity,
static length and the margins of the state boundaries.

The state of the whole neurite (Sec. IV.A) is the route's: the steady routes decide it from
the three stall loads ``Q_mu``, ``Q_s`` (axoplasm) and ``Q_gc`` (growth cone) by the rule of
:func:`neurogel.results.classify` at ``Q = Q_gc``, the time-dependent run by where it ends.
The two margins ``Q_gc - Q_s`` and ``Q_gc - Q_mu`` are the smooth functions whose signs
separate the states at the Table I ranges, and they are what a sensitivity analysis of the
boundaries looks at.

A sample is evaluated by a route of :mod:`neurogel.routes` with a whole-neurite evaluator
(:func:`~neurogel.routes.route_names` ``("neurite")``), looked up there by name: by default
the full model (:data:`~neurogel.routes.DEFAULT_ROUTE`, the free-boundary solvers of
:func:`neurogel.neurite.whole.solve_neurite_full`); the meta-model (closed forms, Eqs.
finite_length and velocity_total_neurite as corrected in docs/errata.md) and the
time-dependent run when asked for by name.  Velocities are returned in um/h and lengths in
um with the scales of each parameter set (Eq. non_dim).
"""

from __future__ import annotations

import math

import numpy as np

from ..analytic.neurite import NeuriteState
from ..cf import state_flags
from ..parameters import Dimensionless, ParameterError
from ..physical import PhysicalParameters
from ..results import STATE_CODES, State, Status
from ..routes import DEFAULT_ROUTE, Route, get_route
from .groups import dimensionless_columns
from .space import ParameterSpace

__all__ = ["OUTPUTS", "evaluate_point", "evaluate_sample", "check_route"]


#: Outputs of :func:`evaluate_point`, with units and meaning (dataset attributes).
OUTPUTS: dict[str, dict[str, str]] = {
    "state": {"long_name": "whole-neurite state code", **state_flags()},
    "velocity": {"units": "um/h", "long_name": "steady velocity of the neurite tip"},
    "length": {"units": "um", "long_name": "static length (NaN unless static)"},
    "Q_mu": {"units": "1", "long_name": "microtubule stall load sigma_mu/E"},
    "Q_s": {"units": "1", "long_name": "axoplasm stalling threshold"},
    "Q_gc": {"units": "1", "long_name": "growth-cone stall load"},
    "margin_s": {"units": "1", "long_name": "Q_gc - Q_s (its sign separates motile from the "
                                            "other states)"},
    "margin_mu": {"units": "1", "long_name": "Q_gc - Q_mu (where Q_gc < Q_s, its sign "
                                             "separates static from collapse)"},
    "status": {"units": "1", "long_name": "solver status (neurogel.results.Status)"},
}


def check_route(route: str) -> Route:
    """The route called ``route`` of :mod:`neurogel.routes`, before any work.

    Raises
    ------
    ParameterError
        When no route of that name has a whole-neurite evaluator (the message lists those
        that have one).
    """
    return get_route(route, "neurite")


def _solve(p: Dimensionless, route: Route) -> NeuriteState | None:
    """The whole-neurite state by ``route``; a solver that raises counts as a failed point
    (None)."""
    try:
        return route.neurite(p)  # type: ignore[misc]
    except ParameterError:
        raise
    except Exception:  # a solver bug must not take a whole sample down
        return None


def _failed(status: Status) -> dict[str, float]:
    out = {k: math.nan for k in OUTPUTS}
    out["state"] = float(STATE_CODES[State.FAILED])
    out["status"] = float(status)
    return out


def _outputs(p: Dimensionless, route: Route, velocity_scale: float,
             length_scale: float) -> dict[str, float]:
    result = _solve(p, route)
    if result is None or result.state is State.FAILED:
        return _failed(Status.CONVERGENCE_FAILURE)
    state = State(result.state)
    length = result.length if state is State.STATIC else math.nan
    velocity = math.nan if state is State.UNDECIDED else result.velocity
    return {
        "state": float(STATE_CODES[state]),
        "velocity": float(velocity) * velocity_scale,
        "length": float(length) * length_scale,
        "Q_mu": float(result.Q_mu),
        "Q_s": float(result.Q_s),
        "Q_gc": float(result.Q_gc),
        "margin_s": float(result.Q_gc - result.Q_s),
        "margin_mu": float(result.Q_gc - result.Q_mu),
        "status": float(Status.SUCCESS),
    }


def evaluate_point(phys: PhysicalParameters, route: str = DEFAULT_ROUTE) -> dict[str, float]:
    """Outputs of :data:`OUTPUTS` for one parameter set by ``route``, as floats.

    A failed solve gives state ``failed``, NaNs and a negative ``status``
    (``CONVERGENCE_FAILURE``).  An ``undecided`` point (its growth cone's stall load within
    the solver's accuracy of ``Q_s``, or a time-dependent run that ended undecided) keeps
    its loads and margins, with NaN velocity and length.

    Examples
    --------
    >>> from neurogel.results import STATE_NAMES
    >>> out = evaluate_point(PhysicalParameters())   # Table I: a static neurite
    >>> STATE_NAMES[int(out["state"])], round(out["length"], 3)
    ('static', 0.407)
    >>> round(evaluate_point(PhysicalParameters(), "metamodel")["length"], 3)
    0.33
    """
    chosen = check_route(route)
    s = phys.scales
    return _outputs(phys.to_dimensionless(), chosen, float(s.velocity.magnitude),
                    float(s.length.magnitude))


def evaluate_sample(
    space: ParameterSpace, X: np.ndarray, route: str = DEFAULT_ROUTE
) -> dict[str, np.ndarray]:
    """Outputs by ``route`` at every point of ``X`` (shape ``(n, d)``), a dict of arrays of
    length ``n``.

    The groups come from the vectorised map :mod:`neurogel.uq.groups`; each point is then
    validated as :class:`~neurogel.parameters.Dimensionless` and solved.
    """
    chosen = check_route(route)
    g = dimensionless_columns(space, X)
    names = Dimensionless.names()
    rows = []
    for k in range(np.asarray(X).shape[0]):
        p = Dimensionless(**{n: float(g[n][k]) for n in names})
        rows.append(_outputs(p, chosen, float(g["velocity_scale"][k]),
                             float(g["length_scale"][k])))
    return {k: np.array([r[k] for r in rows], dtype=float) for k in OUTPUTS}
