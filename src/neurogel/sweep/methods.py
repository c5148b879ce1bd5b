"""Per-point evaluators of a sweep, declared as data in :data:`METHODS`.

A :class:`Method` has two picklable top-level functions: ``threshold(p)``, the stalling load
``Q_s``, which depends on every group except ``Q`` (and the growth-cone groups), and
``point(p, threshold)``, the axoplasm's state at the tip load ``p.Q``.  The engine calls
``threshold`` once per distinct ``(w, a, eps, Qc, Qmu)`` in a block and passes it to every
point of that row, which is what makes a large (Q, eps) sweep of the full model affordable.

Methods
-------
``eps0``       static states of the eps -> 0 limit (Eqs. eq_integ_length, eq_thresh_static);
``metamodel``  the closed forms of Sec. II.H (Eqs. finite_length, velocity_neurite_simplified);
``full``       the direct steady-state solvers of the free-boundary problem
               (``neurogel.axoplasm.steady``: static states and travelling waves);
``simulate``   the time-dependent solver of Appendix B (``neurogel.axoplasm``);
``neurite-full``, ``neurite-metamodel``
               the *whole neurite* (Sec. IV.A: the axoplasm coupled to the growth cone, whose
               stall load sets the tip load; ``p.Q`` is ignored) by the full model and by the
               meta-model (``neurogel.neurite.whole``).

The last two are resolved lazily: :func:`require` raises :class:`MethodUnavailable` with a
clear message when their module is missing, before any work.  A solver failure becomes a
point of state ``failed`` carrying the solver's status and message.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..analytic import metamodel, static_eps0
from ..parameters import Dimensionless
from ..results import MESSAGES, State, Status

__all__ = [
    "METHODS", "Method", "MethodUnavailable", "PointResult", "Threshold", "get_method",
    "require", "threshold_key",
]


class MethodUnavailable(RuntimeError):
    """A sweep method whose solver module is not installed or does not offer the function."""


@dataclass(frozen=True)
class Threshold:
    """Stalling load ``Q_s`` of a row, with the status and message of its computation."""

    Q_s: float
    status: Status
    message: str


@dataclass(frozen=True)
class PointResult:
    """Outcome at one point: the axoplasm's state and the three loads.

    ``length`` is the static length (0 for collapse, ``inf`` for motile), ``velocity`` the
    steady tip velocity (0 when static; NaN where the method gives none).  A failed point has
    ``state = failed``, a negative ``status`` and the reason in ``message``.
    """

    state: State
    length: float
    velocity: float
    Q_mu: float
    Q_s: float
    Q_gc: float
    status: Status
    message: str


@dataclass(frozen=True)
class Method:
    """A sweep method: its name, a one-line description and its two evaluators."""

    name: str
    description: str
    threshold: Callable[[Dimensionless], Threshold]
    point: Callable[[Dimensionless, Threshold], PointResult]


def threshold_key(p: Dimensionless) -> tuple[float, ...]:
    """The groups that ``Q_s`` depends on: ``(w, a, eps, Qc, Qmu)``."""
    return (p.w, p.a, p.eps, p.Qc, p.Qmu)


def _failed(p: Dimensionless, th: Threshold, status: Status, message: str) -> PointResult:
    return PointResult(State.FAILED, math.nan, math.nan, p.Qmu, th.Q_s, p.Q_gc, status, message)


def _by_threshold(p: Dimensionless, th: Threshold) -> State:
    """Collapse below ``Q_mu``, motile from ``Q_s`` on, static in between."""
    if p.Q <= p.Qmu:
        return State.COLLAPSE
    return State.MOTILE if p.Q >= th.Q_s else State.STATIC


# ---------------------------------------------------------------------------------- eps0
def eps0_threshold(p: Dimensionless) -> Threshold:
    """``Qs0 = (Qmu + f0 Qc)/(1 + f0)`` (Eq. eq_thresh_static)."""
    return Threshold(static_eps0.threshold(p), Status.SUCCESS, "closed form")


def eps0_point(p: Dimensionless, th: Threshold) -> PointResult:
    """State in the eps -> 0 limit; the static length solves Eq. eq_integ_length.

    The limit has no travelling wave, so a motile point has ``velocity = NaN``.
    """
    state = _by_threshold(p, th)
    if state is State.STATIC:
        r = static_eps0.static_length(p)
        if not r.success:
            return _failed(p, th, r.status, r.message)
        return PointResult(state, r.length, 0.0, p.Qmu, th.Q_s, p.Q_gc, r.status, r.message)
    length = 0.0 if state is State.COLLAPSE else math.inf
    return PointResult(state, length, math.nan, p.Qmu, th.Q_s, p.Q_gc, Status.SUCCESS,
                       MESSAGES[Status.SUCCESS])


# ----------------------------------------------------------------------------- metamodel
def metamodel_threshold(p: Dimensionless) -> Threshold:
    """Meta-model stall load ``Q_s = (Qmu + f_eff Qc)/(1 + f_eff)`` with n = 2, m = 1/5."""
    return Threshold(metamodel.threshold(p), Status.SUCCESS, "closed form")


def metamodel_point(p: Dimensionless, th: Threshold) -> PointResult:
    """State, static length (Eq. finite_length) and velocity (Eq.
    velocity_neurite_simplified) of the meta-model."""
    state = _by_threshold(p, th)
    if state is State.STATIC:
        length, velocity = metamodel.static_length(p), 0.0
    elif state is State.MOTILE:
        length, velocity = math.inf, metamodel.motile_velocity(p)
    else:
        length, velocity = 0.0, math.nan
    return PointResult(state, length, velocity, p.Qmu, th.Q_s, p.Q_gc, Status.SUCCESS,
                       MESSAGES[Status.SUCCESS])


# ------------------------------------------------------------------------ full / simulate
_STEADY = "neurogel.axoplasm.steady"
_AXOPLASM = "neurogel.axoplasm"


def require(module: str, name: str) -> Callable[..., object]:
    """Import ``module.name`` or raise :class:`MethodUnavailable` saying what is missing."""
    try:
        mod = importlib.import_module(module)
    except ImportError as exc:
        raise MethodUnavailable(
            f"this method needs {module}.{name}, but {module} cannot be imported ({exc})"
        ) from None
    func = getattr(mod, name, None)
    if func is None:
        raise MethodUnavailable(f"this method needs {module}.{name}, which does not exist")
    return func


def _as_status(code: object) -> Status:
    try:
        return Status(int(code))  # type: ignore[call-overload]
    except (TypeError, ValueError):
        return Status.CONVERGENCE_FAILURE


def full_threshold(p: Dimensionless) -> Threshold:
    """``Q_s`` of the full model: the root of the travelling-wave velocity ``V(Q) = 0``."""
    r = require(_STEADY, "stalling_threshold")(p)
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


def full_point(p: Dimensionless, th: Threshold) -> PointResult:
    """State from the direct steady solvers, given the row's ``Q_s``.

    A failed threshold makes every point of its row ``failed`` with the threshold's reason.
    """
    if not th.status.success:
        return _failed(p, th, th.status, f"stalling threshold failed: {th.message}")
    r = require(_STEADY, "classify_steady")(p, Q_s=th.Q_s)
    return _from_solver(p, th, r)


def simulate_threshold(p: Dimensionless) -> Threshold:
    """``Q_s`` recorded beside the simulations: that of the full model (direct solver)."""
    return full_threshold(p)


def simulate_point(p: Dimensionless, th: Threshold) -> PointResult:
    """State from the long-time limit of the time-dependent solver (Appendix B).

    The state does not use ``th``; ``Q_s`` is only recorded.
    """
    r = require(_AXOPLASM, "classify_by_simulation")(p)
    return _from_solver(p, th, r)


def neurite_full_point(p: Dimensionless, th: Threshold) -> PointResult:
    """Whole-neurite state of the full model (growth cone coupled), given the row's ``Q_s``."""
    if not th.status.success:
        return _failed(p, th, th.status, f"stalling threshold failed: {th.message}")
    r = require("neurogel.neurite.whole", "solve_neurite_full")(p, Q_s=th.Q_s)
    st = r.state
    if not r.status.success:
        return _failed(p, th, r.status, r.message)
    return PointResult(st.state, st.length, st.velocity, st.Q_mu, st.Q_s, st.Q_gc, r.status,
                       r.message)


def neurite_metamodel_point(p: Dimensionless, th: Threshold) -> PointResult:
    """Whole-neurite state of the meta-model (closed forms of Secs. II.H and IV.A)."""
    from ..analytic.neurite import neurite_state_metamodel

    st = neurite_state_metamodel(p)
    return PointResult(st.state, st.length, st.velocity, st.Q_mu, st.Q_s, st.Q_gc,
                       Status.SUCCESS, MESSAGES[Status.SUCCESS])


METHODS: dict[str, Method] = {
    "eps0": Method("eps0", "eps -> 0 static states (closed form)", eps0_threshold, eps0_point),
    "metamodel": Method("metamodel", "meta-model of Sec. II.H (closed form)",
                        metamodel_threshold, metamodel_point),
    "full": Method("full", "direct steady-state solvers of the full model",
                   full_threshold, full_point),
    "simulate": Method("simulate", "time-dependent solver, long-time limit",
                       simulate_threshold, simulate_point),
    "neurite-full": Method("neurite-full", "whole neurite, full model with growth cone",
                           full_threshold, neurite_full_point),
    "neurite-metamodel": Method("neurite-metamodel", "whole neurite, meta-model",
                                metamodel_threshold, neurite_metamodel_point),
}


def get_method(name: str, check: bool = True) -> Method:
    """The method called ``name``; with ``check``, verify that its solvers can be imported.

    Raises
    ------
    ValueError
        For an unknown name, listing the valid ones.
    MethodUnavailable
        When the method's solver module is missing.

    Examples
    --------
    >>> get_method("eps0").name
    'eps0'
    """
    if name not in METHODS:
        raise ValueError(f"unknown sweep method {name!r}; valid methods are {list(METHODS)}")
    method = METHODS[name]
    if check and name in ("full", "neurite-full"):
        require(_STEADY, "classify_steady")
        require(_STEADY, "stalling_threshold")
    elif check and name == "simulate":
        require(_AXOPLASM, "classify_by_simulation")
        require(_STEADY, "stalling_threshold")
    return method
