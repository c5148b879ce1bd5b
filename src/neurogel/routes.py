"""The registry of routes: a name -> the evaluators of the threshold, the point and the neurite.

A *route* is one way of computing the model's answers.  It offers up to three evaluators:

``threshold(p, guess=None) -> Threshold``
    the axoplasm's stalling load ``Q_s``, which depends on ``(w, a, eps, Qc, Qmu)`` only;
    ``guess`` is a starting value that iterative routes use (continuation in a sweep);
``point(p, threshold) -> PointResult``
    the axoplasm's state at the tip load ``p.Q`` with its static length or velocity, given the
    threshold of its row (a sweep computes it once per row);
``neurite(p) -> NeuriteState``
    the whole neurite's state, the growth cone setting the tip load (Sec. IV.A).

Routes
------
``eps0``        the eps -> 0 closed forms (Eqs. eq_integ_length, eq_thresh_static);
``metamodel``   the meta-model of Sec. II.H (Eqs. finite_length, velocity_neurite_simplified),
                the paper's route;
``full``        the direct steady solvers of the free-boundary problem
                (:mod:`neurogel.axoplasm.steady`: static states, travelling waves);
``simulation``  the time-dependent solver of Appendix B, to its long-time limit;
``motors``      the three-field model with motor dynamics (:mod:`neurogel.motors`), at the
                default :class:`~neurogel.motors.MotorParameters`.

The full model is the route of every answer (:data:`DEFAULT_ROUTE`); ``eps0`` and
``metamodel`` approximate it (:data:`APPROXIMATIONS`) and are asked for by name.  An answer
of an approximation comes with its distance from the full model at the same point,
:func:`difference_from_full`.

The sweep, the uncertainty propagation, towing, the trends, the explorer and the CLI look
routes up here with :func:`get_route`; an unknown name, or a route without the evaluator
asked for, raises :class:`~neurogel.parameters.ParameterError` listing the valid names.  A
solver failure is a result with a negative status, never an exception.

Examples
--------
>>> get_route("metamodel", "neurite").neurite(Dimensionless()).state.value
'static'
>>> route_names("neurite")
('metamodel', 'full', 'simulation')
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from .analytic import metamodel
from .analytic.neurite import NeuriteState, neurite_state_metamodel
from .parameters import Dimensionless, ParameterError
from .results import (
    MESSAGES,
    SolverResult,
    State,
    StateLoads,
    Status,
    bistable,
    bistable_note,
    classify,
    physical_kinds,
)

__all__ = ["APPROXIMATIONS", "DEFAULT_ROUTE", "EVALUATORS", "ROUTES", "FullModelDifference",
           "PointResult", "Route", "Threshold", "difference_from_full", "get_route",
           "route_names", "static_state", "with_approximations"]

#: The route of every answer unless another is asked for by name: the full model.
DEFAULT_ROUTE = "full"

#: The routes that approximate the full model (asked for by name only).
APPROXIMATIONS = ("eps0", "metamodel")

#: The evaluators a route may offer.
EVALUATORS = ("threshold", "point", "neurite")


@dataclass(frozen=True)
class Threshold(SolverResult):
    """Stalling load ``Q_s`` of a row, with the status and message of its computation."""

    PHYSICAL = physical_kinds(loads=("Q_s",))

    Q_s: float
    status: Status
    message: str


@dataclass(frozen=True)
class PointResult(StateLoads, SolverResult):
    """Outcome at one point: the axoplasm's state and the three loads.

    ``length`` is the static length (0 for collapse, ``inf`` for motile), ``velocity`` the
    steady tip velocity (0 when static; NaN where the route gives none).  A failed point has
    ``state = failed``, a negative ``status`` and the reason in ``message``.
    """

    status: Status
    message: str


@dataclass(frozen=True)
class Route:
    """A route: its name, a one-line description and the evaluators it offers (or None)."""

    name: str
    description: str
    threshold: Callable[..., Threshold] | None = None
    point: Callable[..., PointResult] | None = None
    neurite: Callable[[Dimensionless], NeuriteState] | None = None
    #: The static state at ``p.Q`` wherever it exists, stable or not: ``(length, status,
    #: message)``; :func:`static_state` uses it where the state is :func:`bistable`.
    static: Callable[[Dimensionless], tuple[float, Status, str]] | None = None
    #: A factory of the state that carries the solutions of one row (one
    #: ``(w, a, eps, Qc, Qmu)``) from point to point; the point evaluator then takes it as
    #: ``row=`` at every point of that row (continuation in ``Q``: a nearer start, the same
    #: answer).  None for a route whose points are independent.
    continuation: Callable[[], Any] | None = None

    def offers(self, evaluator: str) -> bool:
        """True when the route has the evaluator ``evaluator`` (one of :data:`EVALUATORS`)."""
        return getattr(self, evaluator) is not None


def _as_status(code: object) -> Status:
    try:
        return Status(int(code))  # type: ignore[call-overload]
    except (TypeError, ValueError):
        return Status.CONVERGENCE_FAILURE


def _failed(p: Dimensionless, th: Threshold, status: Status, message: str) -> PointResult:
    return PointResult(State.FAILED, math.nan, math.nan, p.Qmu, th.Q_s, p.Q_gc, status, message)


# ---------------------------------------------------------------------------------- eps0
def eps0_threshold(p: Dimensionless, guess: float | None = None) -> Threshold:
    """``Qs0 = (Qmu + f0 Qc)/(1 + f0)`` (Eq. eq_thresh_static); ``guess`` is not needed."""
    from .analytic import static_eps0  # numpy: loaded by this route only

    return Threshold(static_eps0.threshold(p), Status.SUCCESS, "closed form")


def eps0_point(p: Dimensionless, th: Threshold) -> PointResult:
    """State in the eps -> 0 limit; the static length solves Eq. eq_integ_length.

    The limit has no travelling wave, so a motile point has ``velocity = NaN``.
    """
    from .analytic import static_eps0  # numpy: loaded by this route only

    state = classify(p.Qmu, th.Q_s, p.Q)
    if state is State.STATIC:
        r = static_eps0.static_length(p)
        if not r.success:
            return _failed(p, th, r.status, r.message)
        return PointResult(state, r.length, 0.0, p.Qmu, th.Q_s, p.Q_gc, r.status, r.message)
    if state is State.COLLAPSE:
        return PointResult(state, 0.0, math.nan, p.Qmu, th.Q_s, p.Q_gc, Status.SUCCESS,
                           MESSAGES[Status.SUCCESS])
    note = f" {bistable_note(eps0_static(p)[0])}" if bistable(p.Qmu, th.Q_s, p.Q) else ""
    return PointResult(state, math.inf, math.nan, p.Qmu, th.Q_s, p.Q_gc, Status.SUCCESS,
                       "motile; the eps -> 0 limit has no travelling wave, so no velocity" + note)


def eps0_static(p: Dimensionless) -> tuple[float, Status, str]:
    """The root of Eq. eq_integ_length, for ``Q`` between ``Qmu`` and ``Qs0``."""
    from .analytic import static_eps0  # numpy: loaded by this route only

    r = static_eps0.static_length(p)
    return r.length, r.status, r.message


# ----------------------------------------------------------------------------- metamodel
def metamodel_threshold(p: Dimensionless, guess: float | None = None) -> Threshold:
    """``Q_s = (Qmu + f_eff Qc)/(1 + f_eff)`` (Eq. expan_phase, paper's n = 2, m = 1/5)."""
    return Threshold(metamodel.threshold(p), Status.SUCCESS, "closed form")


def metamodel_point(p: Dimensionless, th: Threshold) -> PointResult:
    """State, static length (Eq. finite_length) and velocity (Eq.
    velocity_neurite_simplified) of the meta-model."""
    state = classify(p.Qmu, th.Q_s, p.Q)
    message = MESSAGES[Status.SUCCESS]
    if state is State.STATIC:
        length, velocity = metamodel.static_length(p), 0.0
    elif state is State.MOTILE:
        length, velocity = math.inf, metamodel.motile_velocity(p)
        if bistable(p.Qmu, th.Q_s, p.Q):
            message = f"{message} {bistable_note(metamodel_static(p)[0])}"
    else:
        length, velocity = 0.0, math.nan
    return PointResult(state, length, velocity, p.Qmu, th.Q_s, p.Q_gc, Status.SUCCESS,
                       message)


def metamodel_static(p: Dimensionless) -> tuple[float, Status, str]:
    """Eq. finite_length, for ``Q`` between ``Qmu`` and ``Q_s``."""
    return metamodel.static_state_length(p), Status.SUCCESS, "Closed form (Eq. finite_length)."


# ------------------------------------------------------------------------ full / simulation
def full_threshold(p: Dimensionless, guess: float | None = None) -> Threshold:
    """``Q_s`` of the full model: the root of the travelling-wave velocity ``V(Q) = 0``,
    started from ``guess`` when one is given."""
    from .axoplasm.steady import stalling_threshold

    start = guess if guess is not None and math.isfinite(guess) else None
    r = stalling_threshold(p, Q_guess=start)
    return Threshold(float(r.Q_s), _as_status(r.status), str(r.message))


def _from_solver(p: Dimensionless, th: Threshold, r: Any) -> PointResult:
    """Map a solver result to a point; lengths follow the store's convention (0 for a
    collapse, ``inf`` for a motile state, whatever length a run had reached)."""
    status = _as_status(r.status)
    state = State(r.state)
    message = str(r.message)
    if not status.success or state is State.FAILED:
        return _failed(p, th, status if not status.success else Status.CONVERGENCE_FAILURE,
                       message)
    length = {State.COLLAPSE: 0.0, State.MOTILE: math.inf}.get(state, float(r.length))
    return PointResult(state, length, float(r.velocity), p.Qmu, th.Q_s, p.Q_gc, status,
                       message)


def full_point(p: Dimensionless, th: Threshold, row: Any = None) -> PointResult:
    """State from the direct steady solvers, given the row's ``Q_s``.

    A failed threshold makes every point of its row ``failed`` with the threshold's reason.
    ``row``, the :class:`~neurogel.sweep.continuation.RowContinuation` of the point's row
    (:func:`full_row`), starts each solve from the solutions of the points before it;
    without it the point is solved alone (:func:`~neurogel.axoplasm.steady.classify_steady`).
    Both give the same state, and the same length or velocity to the solver tolerance.
    """
    from .axoplasm.steady import classify_steady, steady_rule, with_bistable_note

    if not th.status.success:
        return _failed(p, th, th.status, f"stalling threshold failed: {th.message}")
    if row is not None and steady_rule(p, th.Q_s) is not State.UNDECIDED:
        return _from_solver(p, th, with_bistable_note(row.classify(p, th.Q_s), p))
    return _from_solver(p, th, classify_steady(p, Q_s=th.Q_s))


def full_row() -> Any:
    """A fresh :class:`~neurogel.sweep.continuation.RowContinuation`: the continuation state
    of one row of the full route."""
    from .sweep.continuation import RowContinuation

    return RowContinuation()


def full_static(p: Dimensionless) -> tuple[float, Status, str]:
    """The static state of the steady solver (:func:`~neurogel.axoplasm.steady.solve_static`)."""
    from .axoplasm.steady import solve_static

    s = solve_static(p)
    return s.length, s.status, s.message


def simulation_point(p: Dimensionless, th: Threshold) -> PointResult:
    """State from the long-time limit of the time-dependent solver (Appendix B).

    The state does not use ``th``; ``Q_s`` (that of the full model) is only recorded.
    """
    from .axoplasm.timestep import classify_by_simulation

    return _from_solver(p, th, classify_by_simulation(p))


def full_neurite(p: Dimensionless) -> NeuriteState:
    """Whole-neurite state by the steady coupled route (:mod:`neurogel.neurite.whole`)."""
    from .neurite.whole import neurite_state_full

    return neurite_state_full(p)


def simulation_neurite(p: Dimensionless) -> NeuriteState:
    """Whole-neurite state by the coupled time-dependent run (:mod:`neurogel.neurite.dynamics`)."""
    from .neurite.dynamics import simulate_neurite

    return simulate_neurite(p).state


# -------------------------------------------------------------------------------- motors
def motors_threshold(p: Dimensionless, guess: float | None = None) -> Threshold:
    """``Q_s`` of the three-field model (its ``V = 0`` travelling wave) at the default
    motor parameters; ``guess`` is not used (the root is bracketed upwards from ``Qmu``)."""
    from .motors import MotorParameters
    from .motors.waves import stalling_threshold

    r = stalling_threshold(p, MotorParameters())
    return Threshold(float(r.Q_s), _as_status(r.status), str(r.message))


ROUTES: dict[str, Route] = {
    "eps0": Route("eps0", "eps -> 0 static states (closed form)", eps0_threshold, eps0_point,
                  static=eps0_static),
    "metamodel": Route("metamodel", "meta-model of Sec. II.H (closed form)",
                       metamodel_threshold, metamodel_point, neurite_state_metamodel,
                       static=metamodel_static),
    "full": Route("full", "direct steady-state solvers of the full model",
                  full_threshold, full_point, full_neurite, static=full_static,
                  continuation=full_row),
    "simulation": Route("simulation", "time-dependent solver, long-time limit",
                        full_threshold, simulation_point, simulation_neurite,
                        static=full_static),
    "motors": Route("motors", "three-field model with motor dynamics (travelling waves)",
                    motors_threshold),
}


def route_names(evaluator: str | None = None) -> tuple[str, ...]:
    """Names of the routes, all or those offering ``evaluator``, in registry order."""
    if evaluator is not None and evaluator not in EVALUATORS:
        raise ParameterError(f"unknown evaluator {evaluator!r}; valid names are "
                             f"{list(EVALUATORS)}")
    return tuple(n for n, r in ROUTES.items() if evaluator is None or r.offers(evaluator))


def with_approximations(evaluator: str) -> tuple[str, ...]:
    """:data:`DEFAULT_ROUTE` and then the approximations offering ``evaluator``: the routes
    of a computation that sets the approximations beside the full model (a dose-response,
    a plane of whole-neurite states).

    Examples
    --------
    >>> with_approximations("neurite")
    ('full', 'metamodel')
    >>> with_approximations("point")
    ('full', 'eps0', 'metamodel')
    """
    offering = route_names(evaluator)
    return (DEFAULT_ROUTE, *(name for name in APPROXIMATIONS if name in offering))


def get_route(name: str, evaluator: str | None = None) -> Route:
    """The route called ``name``; with ``evaluator``, one that offers it.

    Raises
    ------
    ParameterError
        For an unknown name, or a route without ``evaluator``, listing the valid names.

    Examples
    --------
    >>> get_route("eps0").name
    'eps0'
    >>> try:
    ...     get_route("eps0", "neurite")
    ... except ParameterError as exc:
    ...     print(exc)
    route 'eps0' has no neurite evaluator; valid routes are ['metamodel', 'full', 'simulation']
    """
    valid = route_names(evaluator)
    if name not in ROUTES:
        raise ParameterError(f"unknown route {name!r}; valid routes are {list(valid)}")
    if name not in valid:
        raise ParameterError(f"route {name!r} has no {evaluator} evaluator; valid routes are "
                             f"{list(valid)}")
    return ROUTES[name]


def static_state(p: Dimensionless, name: str) -> PointResult:
    """The static state of the axoplasm at the load ``p.Q`` by the route ``name``.

    Where the route finds the axoplasm collapsed or motile there is no static length: the
    result keeps that state with a NaN length and the status ``NO_SOLUTION``, its message
    saying why.  Where the static state exists but is unstable (:func:`bistable`: motile
    for long neurites, collapse for short ones) the result keeps the state ``motile`` and
    gives that static state's length, the length that separates the two.

    Examples
    --------
    >>> round(static_state(Dimensionless(Q=0.04), "eps0").length, 4)
    0.4353
    >>> r = static_state(Dimensionless(Q=0.2), "metamodel")
    >>> r.state.value, r.status.name
    ('motile', 'NO_SOLUTION')
    """
    route = get_route(name, "point")
    r = route.point(p, route.threshold(p))  # type: ignore[misc]
    if r.state in (State.STATIC, State.FAILED):
        return r
    if route.static is not None and bistable(r.Q_mu, r.Q_s, p.Q):
        length, status, message = route.static(p)
        return replace(r, length=length, status=status,
                       message=f"{message} {bistable_note(length)}")
    why = (f"{MESSAGES[Status.NO_SOLUTION]} A static state needs Qmu < Q < Q_s = {r.Q_s:.6g} "
           f"({name} route); got Q = {p.Q:.6g}, where the axoplasm is {r.state}.")
    return replace(r, length=math.nan, status=Status.NO_SOLUTION, message=why)


# --------------------------------------------------- an approximation against the full model
@dataclass(frozen=True)
class FullModelDifference:
    """How far the answer of an approximation is from the full model's at the same point.

    The *deciding value* is the one the state is answered with: the static length when the
    full model finds the point static, the velocity when it finds it motile, the stalling
    threshold ``Q_s`` for a threshold.  ``relative_difference`` is ``(approximation - full) /
    |full|`` of that value; it is None, with the reason in ``reason``, where the two answers
    have no common value (different states, a collapse, a value the approximation does not
    give) or the full model's solve failed.
    """

    route: str
    quantity: str
    full_state: str | None
    same_state: bool | None
    value: float | None
    full_value: float | None
    relative_difference: float | None
    reason: str

    def to_dict(self) -> dict[str, Any]:
        """The keys an output adds beside the approximation's answer (a threshold has no
        state keys)."""
        states = ({} if self.quantity == "Q_s" else
                  {"full_model_state": self.full_state, "same_state_as_full": self.same_state})
        return {**states, "compared_quantity": self.quantity or None,
                "full_model_value": self.full_value,
                "relative_difference_from_full": self.relative_difference,
                "not_compared_because": self.reason or None}

    def describe(self) -> str:
        """One line, e.g. ``metamodel vs the full model (static): length 0.739 against
        0.91, relative difference -18.8 %``."""
        head = f"{self.route} vs the full model"
        if self.full_state is not None:
            head += f" ({self.full_state})"
        if self.relative_difference is None:
            return f"{head}: relative difference not computed: {self.reason}"
        return (f"{head}: {self.quantity} {self.value:.6g} against {self.full_value:.6g}, "
                f"relative difference {100 * self.relative_difference:+.3g} %")


def _succeeded(answer: Any) -> tuple[bool, str]:
    """Whether an answer (a state, a point, a threshold) was computed, and its message.

    :func:`static_state` marks a collapsed or motile point ``NO_SOLUTION`` (it has no static
    length), yet its state is an answer."""
    status = getattr(answer, "status", None)
    state = getattr(answer, "state", None)
    ok = state is not State.FAILED and (status is None or _as_status(status).success
                                       or state in (State.COLLAPSE, State.MOTILE))
    return ok, str(getattr(answer, "message", ""))


def _deciding_value(answer: Any, quantity: str) -> float:
    value = getattr(answer, quantity)
    return float(value) if value is not None else math.nan


def difference_from_full(route: str, answer: Any,
                         solve: Callable[[str], Any]) -> FullModelDifference | None:
    """The distance of ``answer``, computed by the route ``route``, from the full model's.

    Parameters
    ----------
    route : str
        The route that gave ``answer``; the comparison is made for the approximations
        (:data:`APPROXIMATIONS`) only.
    answer : object
        A state (an object with ``state``, ``length`` and ``velocity``: a
        :class:`~neurogel.analytic.neurite.NeuriteState`, a :class:`PointResult`, a towing
        response) or a threshold (an object with ``Q_s`` and no ``state``).
    solve : callable
        ``solve(name)`` gives the same answer by the route ``name``; called once, with
        :data:`DEFAULT_ROUTE`.

    Returns
    -------
    FullModelDifference or None
        None when ``route`` is not an approximation (the answer is the full model's, or a
        route of its own such as the simulation).

    Examples
    --------
    >>> p = Dimensionless(Q=0.04)
    >>> d = difference_from_full("eps0", static_state(p, "eps0"),
    ...                          lambda name: static_state(p, name))
    >>> d.full_state, d.quantity, f"{d.relative_difference:.1e}"
    ('static', 'length', '-6.8e-06')
    """
    if route not in APPROXIMATIONS:
        return None
    full = solve(DEFAULT_ROUTE)
    is_state = hasattr(answer, "state")
    full_state = getattr(full, "state", None)
    full_name = full_state.value if isinstance(full_state, State) else None
    ok, message = _succeeded(full)
    if not ok:
        return FullModelDifference(route, "" if is_state else "Q_s", full_name, None, None,
                                   None, None, f"the full model's solve failed: {message}")
    same = answer.state is full_state if is_state else None
    quantity = ("Q_s" if not is_state else
                {State.STATIC: "length", State.MOTILE: "velocity"}.get(full_state, ""))

    def result(value: float | None, full_value: float | None, rel: float | None,
               reason: str = "") -> FullModelDifference:
        return FullModelDifference(route, quantity, full_name, same, value, full_value, rel,
                                   reason)

    if is_state and not _succeeded(answer)[0]:
        return result(None, None, None, f"the {route} answer failed: {answer.message}")
    if same is False:
        return result(None, None, None, f"the states differ: {route} {answer.state.value}, "
                      f"full model {full_name}")
    if not quantity:
        return result(None, None, None, f"both {full_name}: no length or velocity to compare")
    value, full_value = _deciding_value(answer, quantity), _deciding_value(full, quantity)
    if not math.isfinite(value):
        return result(None, full_value, None, f"the {route} route gives no {quantity} here")
    if not math.isfinite(full_value) or full_value == 0.0:
        return result(value, full_value, None, f"the full model's {quantity} is {full_value}")
    return result(value, full_value, (value - full_value) / abs(full_value))
