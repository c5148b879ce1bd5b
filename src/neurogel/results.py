"""States, solver statuses and the provenance every result carries.

A solver never raises on numerical failure: it returns a result whose ``status`` is negative
and whose ``message`` says why (the convention of ``scipy.integrate.solve_ivp``).  Invalid
input, on the other hand, raises :class:`neurogel.parameters.ParameterError` before any work.
"""

from __future__ import annotations

import enum
import platform
from datetime import UTC, datetime
from typing import Any

from ._version import __version__

__all__ = ["State", "Status", "MESSAGES", "provenance"]


class State(str, enum.Enum):
    """Mechanical state of a neurite or of the axoplasm under a load."""

    COLLAPSE = "collapse"
    STATIC = "static"
    MOTILE = "motile"
    UNDECIDED = "undecided"
    FAILED = "failed"

    def __str__(self) -> str:  # so that f-strings and JSON print "static", not "State.STATIC"
        return self.value


class Status(enum.IntEnum):
    """Return code of a solver; ``status >= 0`` means success."""

    SUCCESS = 0
    EVENT = 1
    MAX_TIME = 2
    MAX_ITERATIONS = -1
    CONVERGENCE_FAILURE = -2
    NON_FINITE = -3
    STEP_UNDERFLOW = -4
    DENSITY_OUT_OF_RANGE = -5
    NO_SOLUTION = -6

    @property
    def success(self) -> bool:
        """True for non-negative codes."""
        return self >= 0


MESSAGES: dict[Status, str] = {
    Status.SUCCESS: "The solver converged to the requested tolerance.",
    Status.EVENT: "A termination event occurred.",
    Status.MAX_TIME: "The time budget ended before the state was decided.",
    Status.MAX_ITERATIONS: "The iteration limit was reached before convergence.",
    Status.CONVERGENCE_FAILURE: "The nonlinear iteration did not converge.",
    Status.NON_FINITE: "A non-finite value appeared in the solution.",
    Status.STEP_UNDERFLOW: "The step size fell below its minimum.",
    Status.DENSITY_OUT_OF_RANGE: "The microtubule density left (0, inf).",
    Status.NO_SOLUTION: "No solution exists for these parameters.",
}


def provenance(**extra: Any) -> dict[str, Any]:
    """Attributes stored on every dataset: package version, time, platform, plus ``extra``.

    Examples
    --------
    >>> provenance(method="eps0")["neurogel_version"] == __version__
    True
    """
    out: dict[str, Any] = {
        "neurogel_version": __version__,
        "created": datetime.now(UTC).isoformat(timespec="seconds"),
        "python": platform.python_version(),
    }
    out.update(extra)
    return out
