"""What a controller makes of the stepper's stop codes: one owner of the failure statuses and
messages of a run, for every model's controller.

A controller (the axoplasm's :func:`neurogel.axoplasm.simulate`, the motor model's
:func:`neurogel.motors.simulate`) calls ``stepper.advance`` between its events (saves, state
checks, regrids) and hands the returned code to :func:`stop_outcome`: a failure ends the run
with a status and a message, never with a state (the scipy ``solve_ivp`` habit).
"""

from __future__ import annotations

from typing import Any

from ..results import MESSAGES, Status
from .stepper import (
    ADVANCE_FIXED_FAILED,
    ADVANCE_MAX_STEPS,
    ADVANCE_UNDERFLOW,
    FAILURE_STATUS,
)

__all__ = ["stop_outcome", "regrid_window"]

_DETAIL = {"non-finite": "non-finite values", "density": "a non-positive density or length",
           "newton": "Newton iterations that do not converge",
           "error": "the local error estimate"}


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
