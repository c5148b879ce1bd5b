"""Experimental protocols: schedules of parameter changes applied to the whole neurite.

A :class:`Protocol` is what an experimentalist does to a neurite over a time-lapse: drugs of
Table II switched on, off or ramped (:mod:`neurogel.treatments`), a tip force stepped or
ramped (towing, the growth cone lifted: the tip load is then ``F / (E pi d^2/4)``,
:meth:`neurogel.physical.Scales.load_from_force`), and changes of any Table I parameter.
Each change is an :class:`Event` acting on one *target* (a drug, the tip force, or one
parameter) at a time ``at`` in hours, either at once (a step) or linearly over ``over``
hours (a ramp).

Every input carries its unit: times as ``"2 h"`` or ``"30 min"``, forces as ``"10 pN"``,
parameters in any unit of their Table I dimension; a bare number there is an error naming
the quantity and its unit.  Doses are fractions of the drug's maximal effect in [0, 1].

The protocol is piecewise constant: :meth:`Protocol.segments` cuts the run at every step and
cuts each ramp into ``ramp_steps`` equal sub-intervals whose parameters are those of the
ramp at the sub-interval's midpoint (a midpoint staircase, second order in the sub-interval
length: ``tests/neurite/test_protocol_run.py`` measures the order).  Every segment's
parameters are built and validated when the protocol is, before any solve.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import pint

from ..parameters import Dimensionless, ParameterError
from ..physical import PhysicalParameters, check_range
from ..treatments import Treatment, apply_treatments
from ..units import Quantity, parse_quantity

__all__ = ["EVENT_KINDS", "MAX_RAMP_STEPS", "Event", "Protocol", "Segment", "magnitude"]

#: What an event may change.
EVENT_KINDS = ("drug", "force", "parameter")

#: Most constant sub-intervals of one ramp (each is a segment of its own run).
MAX_RAMP_STEPS = 1000

#: Table I entries that cannot be changed by a ``parameter`` event (the tip stress ``Q`` is
#: set by the growth cone or by a ``force`` event).
_NOT_SCHEDULABLE = ("Q",)


def magnitude(name: str, value: Any, unit: str) -> float:
    """The magnitude of ``value`` in ``unit``; ``value`` must carry units (quantity or text).

    Examples
    --------
    >>> magnitude("at", "90 min", "h")
    1.5
    >>> try:
    ...     magnitude("force", 10.0, "pN")
    ... except ParameterError as exc:
    ...     print(exc)
    force must carry units of pN (e.g. '1 pN'), got 10.0 without units
    """
    if isinstance(value, str):
        value = parse_quantity(value, name)
    if not isinstance(value, pint.Quantity) or value.dimensionless and unit != "dimensionless":
        raise ParameterError(f"{name} must carry units of {unit} (e.g. '1 {unit}'), got "
                             f"{value!r} without units")
    try:
        out = float(value.to(unit).magnitude)
    except pint.errors.DimensionalityError:
        raise ParameterError(f"{name} given {value} with wrong units; expected units of "
                             f"{unit}") from None
    if not math.isfinite(out):
        raise ParameterError(f"{name} must be finite, got {value}")
    return out


@dataclass(frozen=True)
class Event:
    """One change of one target: a step at ``start`` or a linear ramp over [start, end].

    Build events with :meth:`drug`, :meth:`force` and :meth:`parameter`.  ``value`` is the
    dose (fraction of the maximal effect) for a drug, the force in pN for the tip force, and
    the value in the unit of Table I for a parameter; ``start`` and ``end`` are in hours.

    Examples
    --------
    >>> Event.drug("Blebbistatin", 0.5, at="2 h").label
    'blebbistatin dose 0.5 at 2 h'
    >>> Event.force("12 pN", at="1 h", over="30 min").label
    'tip force 12 pN, ramp 1-1.5 h'
    """

    kind: str
    name: str
    value: float
    start: float
    end: float

    def __post_init__(self) -> None:
        if self.kind not in EVENT_KINDS:
            raise ParameterError(f"event kind {self.kind!r} must be one of {list(EVENT_KINDS)}")
        if not (math.isfinite(self.start) and math.isfinite(self.end)
                and self.end >= self.start):
            raise ParameterError(f"event {self.name!r}: times must be finite with end >= "
                                 f"start, got {self.start!r} h to {self.end!r} h")

    @staticmethod
    def _times(at: Any, over: Any) -> tuple[float, float]:
        start = magnitude("event time 'at'", at, "h")
        length = 0.0 if over is None else magnitude("event ramp 'over'", over, "h")
        if length < 0.0:
            raise ParameterError(f"event ramp 'over' must be >= 0 h, got {over!r}")
        return start, start + length

    @classmethod
    def drug(cls, name: str, dose: float, at: Any, over: Any = None) -> Event:
        """The drug ``name`` of Table II brought to ``dose`` in [0, 1] (0 washes it out)."""
        treatment = Treatment(name, dose)
        return cls("drug", treatment.drug, treatment.dose, *cls._times(at, over))

    @classmethod
    def force(cls, force: Any, at: Any, over: Any = None) -> Event:
        """The tip towed with ``force`` (a force quantity, e.g. ``"10 pN"``)."""
        return cls("force", "tip force",
                   check_range("force", magnitude("tip force", force, "pN"), "tip force"),
                   *cls._times(at, over))

    @classmethod
    def parameter(cls, name: str, value: Any, at: Any, over: Any = None) -> Event:
        """The Table I parameter ``name`` brought to ``value`` (a quantity with units)."""
        names = [n for n in PhysicalParameters.names() if n not in _NOT_SCHEDULABLE]
        if name not in names:
            hint = " (schedule the tip force with a force event)" if name == "Q" else ""
            raise ParameterError(f"unknown parameter {name!r} for an event{hint}; valid "
                                 f"parameters are {names}")
        unit = str(getattr(PhysicalParameters(), name).units)
        entry = PhysicalParameters(**{name: value})  # validates units and range
        return cls("parameter", name, float(getattr(entry, name).to(unit).magnitude),
                   *cls._times(at, over))

    @property
    def is_ramp(self) -> bool:
        """True for a linear ramp, False for a step."""
        return self.end > self.start

    @property
    def unit(self) -> str:
        """Unit of :attr:`value`."""
        if self.kind == "drug":
            return "dose"
        if self.kind == "force":
            return "pN"
        return f"{getattr(PhysicalParameters(), self.name).units:~P}"

    @property
    def label(self) -> str:
        """Short description, e.g. ``"nocodazole dose 1 at 2 h"``."""
        what = (f"{self.name} dose {self.value:g}" if self.kind == "drug"
                else f"{self.name} {self.value:g} {self.unit}")
        when = (f"ramp {self.start:g}-{self.end:g} h" if self.is_ramp
                else f"at {self.start:g} h")
        return f"{what}, {when}" if self.is_ramp else f"{what} {when}"


@dataclass(frozen=True)
class Segment:
    """A time interval [start, end] (h) of constant parameters.

    ``physical`` holds the Table I values, ``doses`` the drug doses, ``force_pN`` the towing
    force (None while the growth cone pulls the tip), ``params`` the dimensionless groups
    after the drugs (with ``Q`` the towing load when towed); ``in_ramp`` is True for a
    sub-interval of a ramp.
    """

    start: float
    end: float
    physical: PhysicalParameters
    doses: dict[str, float]
    force_pN: float | None
    params: Dimensionless
    in_ramp: bool = False

    @property
    def towed(self) -> bool:
        """True when the tip load is the towing force (growth cone lifted)."""
        return self.force_pN is not None


@dataclass(frozen=True)
class Protocol:
    """A run of the whole neurite through a schedule of events.

    Parameters
    ----------
    duration : quantity or str
        Length of the run (a time, e.g. ``"24 h"``); stored in hours.
    events : iterable of Event
        The changes; two events of the same target may not overlap in time, and every
        event lies inside [0, duration].
    base : PhysicalParameters
        Table I values at the start (the typical values by default).
    initial_force : quantity, str or None
        Towing force from the start (the growth cone lifted); None: the growth cone pulls
        the tip until a force event.  Stored in pN.
    ramp_steps : int
        Number of constant sub-intervals per ramp (>= 1).
    name : str
        A label for outputs.

    Examples
    --------
    >>> prot = Protocol("10 h", [Event.drug("blebbistatin", 1.0, at="2 h"),
    ...                          Event.drug("blebbistatin", 0.0, at="5 h")])
    >>> [(s.start, s.end, round(s.params.Qc, 3)) for s in prot.segments()]
    [(0.0, 2.0, 0.3), (2.0, 5.0, 0.03), (5.0, 10.0, 0.3)]
    """

    duration: Any
    events: Iterable[Event] = ()
    base: PhysicalParameters = field(default_factory=PhysicalParameters)
    initial_force: Any = None
    ramp_steps: int = 16
    name: str = ""

    def __post_init__(self) -> None:
        duration = magnitude("protocol duration", self.duration, "h")
        if not duration > 0.0:
            raise ParameterError(f"protocol duration must be > 0 h, got {self.duration!r}")
        object.__setattr__(self, "duration", duration)
        if not isinstance(self.base, PhysicalParameters):
            raise ParameterError(f"protocol base must be PhysicalParameters, got "
                                 f"{type(self.base)!r}")
        if self.initial_force is not None:
            force = magnitude("initial tip force", self.initial_force, "pN")
            object.__setattr__(self, "initial_force",
                               check_range("force", force, "initial tip force"))
        if (isinstance(self.ramp_steps, bool) or not isinstance(self.ramp_steps, int)
                or not 1 <= self.ramp_steps <= MAX_RAMP_STEPS):
            raise ParameterError(f"ramp_steps must be an integer in [1, {MAX_RAMP_STEPS}], "
                                 f"got {self.ramp_steps!r}")
        events = tuple(sorted(self.events, key=lambda e: (e.start, e.end)))
        for k, e in enumerate(events):
            if not isinstance(e, Event):
                raise ParameterError(f"events must be Event objects, got {e!r}")
            if e.start < 0.0 or e.end > duration or e.start >= duration:
                raise ParameterError(f"event {k + 1} ({e.label}) lies outside the run "
                                     f"[0 h, {duration:g} h]")
        _check_overlaps(events)
        object.__setattr__(self, "events", events)
        object.__setattr__(self, "_segments", tuple(self._build_segments()))

    def segments(self) -> tuple[Segment, ...]:
        """The constant-parameter segments, in time order (validated at construction)."""
        return self._segments  # type: ignore[attr-defined,no-any-return]

    def event_times(self) -> list[float]:
        """Start and end instants of the events, sorted, without repetition (h)."""
        return sorted({t for e in self.events for t in (e.start, e.end)})

    def value_at(self, kind: str, name: str, t: float, initial: float | None) -> float | None:
        """Value of one target at the time ``t`` (h): ``initial`` before its first event."""
        value = initial
        for e in self.events:
            if (e.kind, e.name) != (kind, name) or t < e.start:
                continue
            if t >= e.end:
                value = e.value
            else:
                before = 0.0 if value is None else value
                value = before + (e.value - before) * (t - e.start) / (e.end - e.start)
        return value

    def _breakpoints(self) -> list[float]:
        cuts = {0.0, self.duration}
        for e in self.events:
            cuts.add(e.start)
            if e.is_ramp:
                n = self.ramp_steps
                cuts.update(e.start + (e.end - e.start) * j / n for j in range(1, n + 1))
        return sorted(cuts)

    def _build_segments(self) -> list[Segment]:
        cuts = self._breakpoints()
        out = []
        drugs = sorted({e.name for e in self.events if e.kind == "drug"})
        params = sorted({e.name for e in self.events if e.kind == "parameter"})
        for a, b in zip(cuts[:-1], cuts[1:], strict=True):
            mid = 0.5 * (a + b)
            changes = {}
            for n in params:
                unit = str(getattr(self.base, n).units)
                changes[n] = Quantity(self.value_at("parameter", n, mid,
                                                    getattr(self.base, n).to(unit).magnitude),
                                      unit)
            try:
                physical = self.base.replace(**changes) if changes else self.base
            except ParameterError as exc:
                raise ParameterError(f"between {a:g} h and {b:g} h: {exc}") from None
            doses = {d: float(self.value_at("drug", d, mid, 0.0) or 0.0) for d in drugs}
            force = self.value_at("force", "tip force", mid, self.initial_force)
            groups = apply_treatments(physical.to_dimensionless(),
                                      [Treatment(d, x) for d, x in doses.items() if x > 0.0])
            if force is not None:
                groups = groups.replace(Q=physical.scales.load_from_force(Quantity(force, "pN")))
            in_ramp = any(e.is_ramp and e.start <= a and b <= e.end for e in self.events)
            out.append(Segment(a, b, physical, doses, force, groups, in_ramp))
        return out


def _check_overlaps(events: tuple[Event, ...]) -> None:
    """Refuse two events of one target whose times overlap (or two steps at one instant)."""
    last: dict[tuple[str, str], Event] = {}
    for e in events:
        key = (e.kind, e.name)
        prev = last.get(key)
        if prev is not None and (e.start < prev.end or e.start == prev.start):
            raise ParameterError(f"overlapping events on {e.name!r}: '{prev.label}' and "
                                 f"'{e.label}'")
        last[key] = e
