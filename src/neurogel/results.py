"""States, their rule and codes, solver statuses, the result base and provenance.

A solver never raises on numerical failure: it returns a result whose ``status`` is negative
and whose ``message`` says why (the convention of ``scipy.integrate.solve_ivp``).  Invalid
input, on the other hand, raises :class:`neurogel.parameters.ParameterError` before any work.

This module owns four rules that every other module imports:

* :func:`classify`, the collapse / static / motile rule from the order of the loads (with
  :func:`bistable` and :func:`threshold_bounds`, its derived facts);
* :data:`STATE_CODES`, the one table of integer codes of the states in grids and files;
* :class:`SolverResult`, the base of every result with a ``status`` and a ``message``
  (``success`` and the conversion of its outputs to physical units);
* :class:`PhysicalView`, that conversion alone, for results without a solver status, and
  :class:`StateLoads`, a state with its length, velocity and stall loads.
"""

from __future__ import annotations

import enum
import math
import platform
from dataclasses import dataclass
from datetime import UTC, datetime
from typing import TYPE_CHECKING, Any, ClassVar

from ._version import __version__
from .units import SI_UNITS, from_si

if TYPE_CHECKING:
    from .physical import Scales

__all__ = ["State", "Status", "MESSAGES", "STATE_CODES", "STATE_NAMES", "PhysicalView",
           "SolverResult", "StateLoads", "bistable", "bistable_note", "classify",
           "physical_kinds", "provenance", "state_of_code", "threshold_bounds"]


class State(str, enum.Enum):
    """Mechanical state of a neurite or of the axoplasm under a load."""

    COLLAPSE = "collapse"
    STATIC = "static"
    MOTILE = "motile"
    UNDECIDED = "undecided"
    FAILED = "failed"

    def __str__(self) -> str:  # so that f-strings and JSON print "static", not "State.STATIC"
        return self.value


#: Integer code of each state in grids, datasets and files: the states in declaration order
#: (non-negative, so that ``numpy.bincount`` counts them).
STATE_CODES: dict[State, int] = {state: code for code, state in enumerate(State)}

#: The state names in code order: ``STATE_NAMES[STATE_CODES[s]] == s.value``.
STATE_NAMES: tuple[str, ...] = tuple(state.value for state in State)


def state_of_code(code: int) -> State:
    """The state of an integer code of :data:`STATE_CODES`.

    Examples
    --------
    >>> state_of_code(STATE_CODES[State.MOTILE]).value
    'motile'
    """
    return State(STATE_NAMES[int(code)])


def threshold_bounds(Q_mu: float, Q_c: float) -> tuple[float, float]:
    """The interval that holds the stalling load ``Q_s`` at every eps: ``[min, max]`` of
    ``Q_mu`` and ``Q_c``.

    Below both loads the cortex contracts (``Q < Q_c``) and the microtubules shrink
    (``Q < Q_mu``), so even the longest neurite retracts; above both, both networks extend.
    The wave velocity therefore changes sign between them (at eps -> 0, ``Q_s0`` of Eq.
    eq_thresh_static is their weighted mean; as eps -> inf, ``Q_s -> Q_mu``).

    Examples
    --------
    >>> threshold_bounds(0.05, 0.01)
    (0.01, 0.05)
    """
    return (min(Q_mu, Q_c), max(Q_mu, Q_c))


def bistable(Q_mu: float, Q_s: float, Q: float) -> bool:
    """True where the static state exists but is unstable: ``Q_s < Q < Q_mu``.

    Only when ``Q_s < Q_mu`` (equivalently ``Q_c < Q_mu``): a neurite longer than the static
    length moves (its wave velocity is positive), a shorter one collapses (its microtubules
    shrink); see :func:`classify`.

    Examples
    --------
    >>> bistable(0.05, 0.0466, 0.049), bistable(0.03, 0.055, 0.04)
    (True, False)
    """
    return Q_s < Q < Q_mu


def bistable_note(length: float) -> str:
    """The sentence every route adds to a motile state that is :func:`bistable`, with the
    length of its unstable static state (NaN when that solve failed).

    Examples
    --------
    >>> bistable_note(0.316)
    'Bistable: the static state of length 0.316 is unstable; a shorter neurite collapses.'
    """
    if math.isfinite(length):
        return (f"Bistable: the static state of length {length:.6g} is unstable; a shorter "
                "neurite collapses.")
    return ("Bistable: an unstable static state separates collapse (short neurites) from "
            "motion (long ones); its length was not computed.")


def classify(Q_mu: float, Q_s: float, Q: float, tol: float = 0.0) -> State:
    """The state under the load ``Q`` from the two stall loads of the axoplasm, for every
    ordering of ``Q_mu`` and ``Q_s`` (docs/model/state-rule.md).

    ``Q_mu`` decides the short neurite (as ``l -> 0`` the tip moves at the sign of
    ``Q - Q_mu``: Eq. simplified_front with ``tanh -> 0``, and the eps -> 0 mass balance of
    Eq. eq_integ_length), ``Q_s`` the long one (the travelling-wave velocity has the sign of
    ``Q - Q_s``).  The static branch ``Q(l)`` runs monotonically from ``Q_mu`` (``l -> 0``)
    to ``Q_s`` (``l -> inf``), so a static state exists exactly for ``Q`` strictly between
    them.  Hence:

    * ``Q_mu < Q_s`` (``Q_mu < Q_c``): collapse for ``Q <= Q_mu``, static (stable: shorter
      neurites grow, longer ones shrink) for ``Q_mu < Q < Q_s``, motile for ``Q >= Q_s``;
    * ``Q_s < Q_mu`` (``Q_c < Q_mu``): collapse for ``Q <= Q_s``, motile for ``Q > Q_s``.
      For ``Q_s < Q < Q_mu`` the static state is unstable (:func:`bistable`): it separates
      the neurites that collapse (shorter) from those that move (longer).  The state given
      is that of the steady states the model keeps, the travelling wave: motile.

    For the whole neurite ``Q`` is the growth cone's stall load ``Q_gc`` (Sec. IV.A).  A
    load within ``tol`` of ``Q_s`` (the accuracy of a computed ``Q_s``) is ``undecided``:
    the solvers cannot tell on which side it lies.

    Examples
    --------
    >>> classify(0.03, 0.055, 0.044).value
    'static'
    >>> classify(0.03, 0.055, 0.03).value, classify(0.03, 0.055, 0.055).value
    ('collapse', 'motile')
    >>> classify(0.05, 0.0466, 0.049).value, classify(0.05, 0.0466, 0.04).value
    ('motile', 'collapse')
    >>> classify(0.03, 0.055, 0.055 + 1e-12, tol=1e-9).value
    'undecided'
    """
    if tol > 0.0 and abs(Q - Q_s) <= tol:
        return State.UNDECIDED
    if Q > Q_mu:
        return State.STATIC if Q < Q_s else State.MOTILE
    return State.MOTILE if Q > Q_s else State.COLLAPSE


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
    UNDETERMINED = -7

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
    Status.UNDETERMINED: "The data do not determine every fitted parameter.",
}


#: Units of the physical values, by kind of :meth:`neurogel.physical.Scales.to_physical`:
#: (pint unit, suffix of the output key).
_PHYSICAL_UNITS: dict[str, tuple[str, str]] = {
    "length": ("um", "um"), "time": ("s", "s"), "velocity": ("um/h", "um_per_h"),
    "stress": ("Pa", "Pa"), "force": ("pN", "pN"),
}


def physical_kinds(lengths: tuple[str, ...] = (), velocities: tuple[str, ...] = (),
                   loads: tuple[str, ...] = (), times: tuple[str, ...] = (),
                   stresses: tuple[str, ...] = ()) -> dict[str, tuple[str, ...]]:
    """The :attr:`PhysicalView.PHYSICAL` table of a result from its attribute names by kind;
    a load is converted both to a stress (Pa) and to a force (pN).

    Examples
    --------
    >>> physical_kinds(lengths=("length",), loads=("Q_s",))
    {'length': ('length',), 'Q_s': ('stress', 'force')}
    """
    out: dict[str, tuple[str, ...]] = {}
    for names, kinds in ((lengths, ("length",)), (velocities, ("velocity",)),
                         (loads, ("stress", "force")), (times, ("time",)),
                         (stresses, ("stress",))):
        out.update({name: kinds for name in names})
    return out


class PhysicalView:
    """Base of results with dimensionless outputs: their values in physical units.

    A result class names its dimensional outputs in :attr:`PHYSICAL`, attribute -> kinds
    (``"length"``, ``"time"``, ``"velocity"``, ``"stress"``, ``"force"``); a load is usually
    both a stress and a force.  :meth:`physical_values` converts them with the scales of
    Eq. non_dim.
    """

    PHYSICAL: ClassVar[dict[str, tuple[str, ...]]] = {}

    def physical_values(self, scales: Scales | None = None) -> dict[str, float]:
        """Physical values of the outputs, keyed ``<attribute>_<unit>`` (``length_um``,
        ``velocity_um_per_h``, ``Q_s_Pa``, ``Q_s_pN``, ...); NaN outputs are left out.

        ``scales`` defaults to those of Table I (:data:`neurogel.physical.PAPER_PHYSICAL`),
        computed with plain numbers (:meth:`neurogel.physical.Scales.si`).
        """
        if scales is None:
            from .parameters import PAPER_DEFAULTS
            from .physical import Scales

            scales = Scales.at(PAPER_DEFAULTS)  # Table I's scales, computed without pint
        out: dict[str, float] = {}
        for name, kinds in self.PHYSICAL.items():
            value = float(getattr(self, name))
            if math.isnan(value):
                continue
            for kind in kinds:
                unit, suffix = _PHYSICAL_UNITS[kind]
                si = value * scales.si(kind)  # plain numbers: no pint for the closed forms
                out[f"{name}_{suffix}"] = si if unit == SI_UNITS[kind] else from_si(kind, si)
        return out


@dataclass(frozen=True)
class StateLoads(PhysicalView):
    """A state with its length, velocity and the stall loads that decide it (Sec. IV.A).

    ``length`` is the static length (0 for a collapse, ``inf`` when motile), ``velocity`` the
    steady tip velocity, ``Q_mu`` and ``Q_s`` the axoplasm's stall loads and ``Q_gc`` the
    growth cone's.  The base of the axoplasm's point results and of the whole neurite's state.
    """

    PHYSICAL = physical_kinds(lengths=("length",), velocities=("velocity",),
                              loads=("Q_mu", "Q_s", "Q_gc"))

    state: State
    length: float
    velocity: float
    Q_mu: float
    Q_s: float
    Q_gc: float


class SolverResult(PhysicalView):
    """Base of every result that carries a solver ``status`` and a ``message``.

    Subclasses are dataclasses with the fields ``status`` (:class:`Status`) and ``message``
    (or properties of those names); they get :attr:`success` and :meth:`physical_values`.
    """

    status: Status
    message: str

    @property
    def success(self) -> bool:
        """True when the solver succeeded (``status >= 0``)."""
        return int(self.status) >= 0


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
