"""The one controller loop of the engine, with pluggable monitors, and what it makes of the
stepper's stop codes.

:func:`run_loop` drives a stepper (:mod:`neurogel.engine.stepper`,
:mod:`neurogel.engine.compiled`) through a run: it asks its monitors where the next steps must
stop (a save time to land on, a check time to pass, the largest step), calls
``stepper.advance``, ends a failure with a status and a message (:func:`stop_outcome`, never
with a state: the scipy ``solve_ivp`` habit), lets every monitor look at the new state (saves,
events, state decisions, progress: py-pde's trackers), ends the run at ``t_end`` and regrids
when the length leaves the mesh's window (:func:`regrid_window`).  The axoplasm's
:func:`neurogel.axoplasm.simulate` and the motor model's :func:`neurogel.motors.simulate` are
this loop with their own monitors and results.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Callable
from typing import Any

from ..results import MESSAGES, Status
from .stepper import (
    ADVANCE_FIXED_FAILED,
    ADVANCE_MAX_STEPS,
    ADVANCE_UNDERFLOW,
    FAILURE_STATUS,
)

__all__ = ["Monitor", "minimum_step", "run_loop", "stop_outcome", "regrid_window"]

_DETAIL = {"non-finite": "non-finite values", "density": "a non-positive density or length",
           "newton": "Newton iterations that do not converge",
           "error": "the local error estimate"}


def minimum_step(t_end: float, time_scale: float) -> float:
    """The step below which a run fails: ``1e-14`` of the shorter of its budget ``t_end`` and
    the model's own ``time_scale`` (a budget of 1e300 must not raise the floor to 1e286).

    Examples
    --------
    >>> minimum_step(2000.0, 2e6), minimum_step(1e300, 2e6)
    (2e-11, 2e-08)
    """
    return 1e-14 * min(t_end, time_scale)


def stop_outcome(code: int, stepper: Any, h_min: float, max_steps: int,
                 fixed_step: float | None) -> tuple[Status, str] | None:
    """``(status, message)`` of the failure that the stop ``code`` of ``stepper.advance``
    reports at ``stepper.t``, or ``None`` when the code is not a failure.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> stop_outcome(-2, SimpleNamespace(t=1.5, reason="newton"), 1e-12, 10, None)[1]
    'The nonlinear iteration did not converge. The step fell below 1e-12 at t = 1.5 \
because of Newton iterations that do not converge.'
    """
    t = stepper.t
    if code == ADVANCE_MAX_STEPS:
        status = Status.MAX_ITERATIONS
        return status, f"{MESSAGES[status]} More than max_steps = {max_steps} steps."
    if code == ADVANCE_FIXED_FAILED:
        status = FAILURE_STATUS[stepper.reason]
        return status, (f"{MESSAGES[status]} The fixed step {fixed_step:.3g} failed at "
                        f"t = {t:.6g} ({stepper.reason}).")
    if code == ADVANCE_UNDERFLOW:
        status = FAILURE_STATUS.get(stepper.reason, Status.STEP_UNDERFLOW)
        return status, (f"{MESSAGES[status]} The step fell below {h_min:.3g} at t = {t:.6g} "
                        f"because of {_DETAIL[stepper.reason]}.")
    return None


def regrid_window(designed_for: float, factor: float, uniform: bool) -> tuple[float, float]:
    """The lengths ``(l_low, l_high)`` between which a mesh designed for the length
    ``designed_for`` is kept: a factor ``factor`` either way (``(0, inf)`` on a uniform mesh
    or with ``factor = inf``: never regrid)."""
    if uniform or factor == float("inf"):
        return 0.0, float("inf")
    return designed_for / factor, designed_for * factor


class Monitor(ABC):
    """What the loop asks of a monitor between two returns of ``stepper.advance``."""

    def bounds(self, stepper: Any) -> tuple[float, float, float]:
        """``(target, next_check, h_max)``: a time the steps must land on, a time whose
        passing returns the loop, the largest step (``inf``: none)."""
        return math.inf, math.inf, math.inf

    @abstractmethod
    def handle(self, code: int, stepper: Any, model: Any) -> Any:
        """Look at the state the loop returned with (``code``: ``ADVANCE_STEP`` or
        ``ADVANCE_COLLAPSE``); a result other than ``None`` ends the run with it."""


def run_loop(stepper: Any, model: Any, monitors: list[Monitor], *, t_end: float,
             collapse: float, h_min: float, max_steps: int, fixed_step: float | None,
             window: Callable[[Any], tuple[float, float]],
             regrid: Callable[[Any, Any], Any],
             fail: Callable[[Status, str], Any], end: Callable[[], Any]) -> Any:
    """Run ``stepper`` (started) on ``model`` until a monitor, a failure or ``t_end`` ends
    it; the result of whichever did.

    Parameters
    ----------
    stepper, model
        A started stepper and the model it runs on.
    monitors : list of Monitor
        Asked in order for their bounds, and to handle every return of the step loop.
    t_end : float
        The run ends (``end()``) at the first return at or after it.
    collapse, h_min, max_steps, fixed_step
        Passed to ``stepper.advance``: the collapse length, the step underflow, the step
        limit and the fixed step (``None``: adaptive).
    window : callable
        ``window(model) -> (l_low, l_high)``: the lengths the model's mesh is kept for.
    regrid : callable
        ``regrid(model, z) -> (model, None)`` with the stepper continued on the new mesh, or
        ``(model, result)`` when that failed (the result ends the run).
    fail : callable
        ``fail(status, message)``: the result of a failed run.
    end : callable
        ``end()``: the result of a run that reached ``t_end``.
    """
    while True:
        target, stop, h_max = t_end, math.inf, math.inf
        for monitor in monitors:
            m_target, m_stop, m_h_max = monitor.bounds(stepper)
            target, stop, h_max = min(target, m_target), min(stop, m_stop), min(h_max, m_h_max)
        l_low, l_high = window(model)
        code = stepper.advance(target, stop, collapse, l_low, l_high, h_min, h_max,
                               fixed_step, max_steps)
        failure = stop_outcome(code, stepper, h_min, max_steps, fixed_step)
        if failure is not None:
            return fail(*failure)
        for monitor in monitors:
            result = monitor.handle(code, stepper, model)
            if result is not None:
                return result
        if stepper.t >= t_end:
            return end()
        if not l_low <= stepper.z[model.il] <= l_high:
            model, result = regrid(model, stepper.z)
            if result is not None:
                return result
