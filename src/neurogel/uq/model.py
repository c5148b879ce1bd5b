"""The quantities of interest of one physical parameter set: whole-neurite state, velocity,
static length and the margins of the state boundaries.

The state of the whole neurite (Sec. IV.A) is decided by the order of the three stall loads
``Q_mu < Q_s`` (axoplasm) and ``Q_gc`` (growth cone): collapse when ``Q_gc < Q_mu``, static
when ``Q_mu < Q_gc < Q_s``, motile when ``Q_gc > Q_s``.  The two margins ``Q_gc - Q_s`` and
``Q_gc - Q_mu`` are therefore the smooth functions whose signs decide the state, and they are
what a sensitivity analysis of the boundaries looks at.

Two routes give the state: ``metamodel`` (closed forms, Eqs. finite_length and
velocity_total_neurite as corrected in docs/errata.md) and ``full`` (the free-boundary model,
``neurogel.neurite.whole.solve_neurite_full``).  Velocities are returned in um/h and lengths
in um with the scales of each parameter set (Eq. non_dim).
"""

from __future__ import annotations

import math

import numpy as np

from ..analytic.neurite import NeuriteState
from ..parameters import Dimensionless, ParameterError
from ..physical import PhysicalParameters
from ..results import STATE_CODES, STATE_NAMES, State, Status
from ..routes import get_route
from .groups import dimensionless_columns
from .space import ParameterSpace

__all__ = ["ROUTES", "OUTPUTS", "evaluate_point", "evaluate_sample", "check_route",
           "RouteUnavailable"]


class RouteUnavailable(RuntimeError):
    """A route whose solver module is not installed."""


#: The routes of :mod:`neurogel.routes` to the whole-neurite state that a sample evaluates
#: (the time-dependent ``simulation`` is too slow for thousands of sets).
ROUTES = ("metamodel", "full")
#: Outputs of :func:`evaluate_point`, with units and meaning (dataset attributes).
OUTPUTS: dict[str, dict[str, str]] = {
    "state": {"units": "1", "long_name": "whole-neurite state code",
              "flag_meanings": " ".join(STATE_NAMES)},
    "velocity": {"units": "um/h", "long_name": "steady velocity of the neurite tip"},
    "length": {"units": "um", "long_name": "static length (NaN unless static)"},
    "Q_mu": {"units": "1", "long_name": "microtubule stall load sigma_mu/E"},
    "Q_s": {"units": "1", "long_name": "axoplasm stalling threshold"},
    "Q_gc": {"units": "1", "long_name": "growth-cone stall load"},
    "margin_s": {"units": "1", "long_name": "Q_gc - Q_s (> 0: motile)"},
    "margin_mu": {"units": "1", "long_name": "Q_gc - Q_mu (< 0: collapse)"},
    "status": {"units": "1", "long_name": "solver status (neurogel.results.Status)"},
}


def check_route(route: str) -> None:
    """Raise before any work if ``route`` is unknown or its solver cannot be imported."""
    get_route(route, "neurite")  # an unknown name: the registry's error lists the routes
    if route not in ROUTES:
        raise ParameterError(
            f"route {route!r} is not evaluated on samples; valid routes are {list(ROUTES)}"
        )
    if route == "full":
        try:
            from ..axoplasm import steady  # noqa: F401
            from ..neurite.whole import solve_neurite_full  # noqa: F401
        except ImportError as exc:
            raise RouteUnavailable(
                f"route 'full' needs neurogel.neurite.whole and neurogel.axoplasm.steady ({exc})"
            ) from None


def _solve(p: Dimensionless, route: str) -> tuple[NeuriteState | None, Status]:
    """The whole-neurite state and status; a solver that raises counts as a failed point."""
    if route == "metamodel":
        return get_route(route, "neurite").neurite(p), Status.SUCCESS  # type: ignore[misc]
    from ..neurite.whole import solve_neurite_full

    try:
        r = solve_neurite_full(p)
    except ParameterError:
        raise
    except Exception:  # a solver bug must not take a whole sample down
        return None, Status.CONVERGENCE_FAILURE
    return r.state, Status(int(r.status))


def _failed(status: Status) -> dict[str, float]:
    out = {k: math.nan for k in OUTPUTS}
    out["state"] = float(STATE_CODES[State.FAILED])
    out["status"] = float(status)
    return out


def _outputs(p: Dimensionless, route: str, velocity_scale: float,
             length_scale: float) -> dict[str, float]:
    result, status = _solve(p, route)
    if result is None or not status.success:
        return _failed(status)
    state = State(result.state)
    if state in (State.FAILED, State.UNDECIDED):
        return _failed(Status.MAX_TIME)
    length = result.length if state is State.STATIC else math.nan
    return {
        "state": float(STATE_CODES[state]),
        "velocity": float(result.velocity) * velocity_scale,
        "length": float(length) * length_scale,
        "Q_mu": float(result.Q_mu),
        "Q_s": float(result.Q_s),
        "Q_gc": float(result.Q_gc),
        "margin_s": float(result.Q_gc - result.Q_s),
        "margin_mu": float(result.Q_gc - result.Q_mu),
        "status": float(status),
    }


def evaluate_point(phys: PhysicalParameters, route: str = "metamodel") -> dict[str, float]:
    """Outputs of :data:`OUTPUTS` for one parameter set, as floats.

    A failed solve (negative status of the full route) gives state ``failed`` and NaNs.

    Examples
    --------
    >>> out = evaluate_point(PhysicalParameters())   # Table I: a static neurite
    >>> STATE_NAMES[int(out["state"])], round(out["length"], 2)
    ('static', 0.33)
    """
    check_route(route)
    s = phys.scales
    return _outputs(phys.to_dimensionless(), route, float(s.velocity.magnitude),
                    float(s.length.magnitude))


def evaluate_sample(
    space: ParameterSpace, X: np.ndarray, route: str = "metamodel"
) -> dict[str, np.ndarray]:
    """Outputs at every point of ``X`` (shape ``(n, d)``), a dict of arrays of length ``n``.

    The groups come from the vectorised map :mod:`neurogel.uq.groups`; each point is then
    validated as :class:`~neurogel.parameters.Dimensionless` and solved.
    """
    check_route(route)
    g = dimensionless_columns(space, X)
    names = Dimensionless.names()
    rows = []
    for k in range(np.asarray(X).shape[0]):
        p = Dimensionless(**{n: float(g[n][k]) for n in names})
        rows.append(_outputs(p, route, float(g["velocity_scale"][k]),
                             float(g["length_scale"][k])))
    return {k: np.array([r[k] for r in rows], dtype=float) for k in OUTPUTS}
