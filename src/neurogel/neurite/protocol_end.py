"""Where a protocol run ended: settled on its steady state, or still heading to it.

The last segment of a protocol decides a state (:mod:`neurogel.axoplasm.events`) as soon as
the run points at it, often long before it gets there, and then runs on to the segment's
end.  So the decided state is a prediction: a static one comes with the steady length
``l_s`` it converges to (Eq. eq_integ_length, solved by the polish of the run), a motile one
with its travelling-wave velocity ``V_s``.  At the end of the protocol the neurite is

* **settled** when it is within ``tolerance`` (relative, :data:`SETTLE_TOL` by default) of
  that steady state: for a static state ``|l - l_s| <= tol l_s`` and a tip velocity small
  on the scale of the relaxation, ``|dl/dt| <= tol l_s r`` (``r`` the decay rate of the
  decision, so that ``|dl/dt| / r`` is the change still to come); for a motile state
  ``|V - V_s| <= tol V_s``;
* **heading** to it otherwise, with the distance still to go;
* **collapsed** (the protocol ends there), **undecided** (no state decided in the last
  segment: still changing) or **failed** (a segment failed numerically).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ..results import State

__all__ = ["SETTLE_TOL", "EndState", "end_state"]

#: Relative distance from the steady state within which a neurite has settled.
SETTLE_TOL = 0.01


@dataclass(frozen=True)
class EndState:
    """The end of a protocol run against the steady state its last segment predicted.

    Attributes
    ----------
    predicted : State
        The state decided in the last segment (collapse, static, motile), else undecided or
        failed.
    settled : bool
        Within ``tolerance`` of the predicted steady state (module docstring).
    length_um, velocity_um_per_h : float
        Length and tip velocity at the end.
    steady_length_um : float
        Steady length of a static prediction (0 for a collapse, ``nan`` otherwise).
    steady_velocity_um_per_h : float
        Travelling-wave velocity of a motile prediction (0 for a static one, ``nan``
        otherwise).
    distance : float
        Relative distance to the steady state: ``(l_s - l) / l_s`` for a static prediction,
        ``(V_s - V) / V_s`` for a motile one (positive: short of it); ``nan`` otherwise.
    rate_per_h : float
        Decay rate of a static prediction (``|l_s - l| ~ |dl/dt| / rate`` on the way;
        ``nan`` otherwise).
    tolerance : float
        The relative tolerance of ``settled``.
    """

    predicted: State
    settled: bool
    length_um: float
    velocity_um_per_h: float
    steady_length_um: float = math.nan
    steady_velocity_um_per_h: float = math.nan
    distance: float = math.nan
    rate_per_h: float = math.nan
    tolerance: float = SETTLE_TOL

    @property
    def label(self) -> str:
        """``settled``, ``heading``, ``collapsed``, ``undecided`` or ``failed``."""
        if self.predicted is State.COLLAPSE:
            return "collapsed"
        if self.predicted in (State.STATIC, State.MOTILE):
            return "settled" if self.settled else "heading"
        return str(self.predicted)

    def describe(self) -> str:
        """The end in words, e.g. ``heading to static 2.26 um (now 1.69 um, 25 % short,
        growing at +0.10 um/h)``."""
        now = f"{self.length_um:.3g} um, {self.velocity_um_per_h:+.2g} um/h"
        if self.predicted is State.STATIC:
            target = f"static {self.steady_length_um:.3g} um"
            if self.settled:
                return (f"settled {target} (now {now}, within {self.tolerance:.0%} of its "
                        "steady length)")
            side = "short" if self.distance > 0 else "over"
            moving = "growing" if self.velocity_um_per_h > 0 else "shrinking"
            return (f"heading to {target} (now {self.length_um:.3g} um, "
                    f"{abs(self.distance):.0%} {side}, {moving} at "
                    f"{self.velocity_um_per_h:+.2g} um/h)")
        if self.predicted is State.MOTILE:
            target = f"motile {self.steady_velocity_um_per_h:.3g} um/h"
            if self.settled:
                return (f"settled {target} (now {now}, within {self.tolerance:.0%} of its "
                        "steady velocity)")
            side = "slower" if self.distance > 0 else "faster"
            return (f"heading to {target} (now {self.velocity_um_per_h:.3g} um/h, "
                    f"{abs(self.distance):.0%} {side}, at {self.length_um:.3g} um)")
        if self.predicted is State.COLLAPSE:
            return "collapsed"
        return f"{self.predicted} (still changing: now {now})"

    def to_dict(self) -> dict[str, Any]:
        """The fields of the JSON summary and the dataset's attributes."""
        return {"settled": self.settled, "end_state": self.label,
                "predicted_state": str(self.predicted),
                "steady_length_um": self.steady_length_um,
                "steady_velocity_um_per_h": self.steady_velocity_um_per_h,
                "relative_distance": self.distance, "relaxation_rate_per_h": self.rate_per_h,
                "settle_tolerance": self.tolerance,
                "end": self.describe()}


def end_state(predicted: State, length_um: float, velocity_um_per_h: float,
              steady_length_um: float = math.nan, steady_velocity_um_per_h: float = math.nan,
              rate_per_h: float = math.nan, tolerance: float = SETTLE_TOL) -> EndState:
    """The :class:`EndState` of a run that ends at ``length_um`` moving at
    ``velocity_um_per_h``, after the last segment predicted ``predicted`` with its steady
    length (static) or velocity (motile) and the decay rate ``rate_per_h`` of a static
    decision (``inf``: decided at round-off, no relaxation left).

    Examples
    --------
    >>> end_state(State.STATIC, 1.69, 0.10, 2.26, 0.0, rate_per_h=0.2).describe()
    'heading to static 2.26 um (now 1.69 um, 25% short, growing at +0.1 um/h)'
    >>> end_state(State.STATIC, 2.2599, 1e-5, 2.26, 0.0, rate_per_h=0.2).label
    'settled'
    """
    if predicted is State.STATIC:
        distance = (steady_length_um - length_um) / steady_length_um
        to_come = abs(velocity_um_per_h) / rate_per_h if rate_per_h > 0.0 else math.inf
        settled = abs(distance) <= tolerance and to_come <= tolerance * steady_length_um
        return EndState(predicted, settled, length_um, velocity_um_per_h, steady_length_um,
                        0.0, distance, rate_per_h, tolerance)
    if predicted is State.MOTILE:
        distance = (steady_velocity_um_per_h - velocity_um_per_h) / steady_velocity_um_per_h
        return EndState(predicted, abs(distance) <= tolerance, length_um, velocity_um_per_h,
                        steady_velocity_um_per_h=steady_velocity_um_per_h, distance=distance,
                        tolerance=tolerance)
    if predicted is State.COLLAPSE:
        return EndState(predicted, True, length_um, velocity_um_per_h, steady_length_um=0.0,
                        tolerance=tolerance)
    return EndState(predicted, False, length_um, velocity_um_per_h, tolerance=tolerance)
