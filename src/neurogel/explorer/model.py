"""The explorer's model layer: control values -> parameters -> state, in both views.

Nothing here knows about the page.  :func:`evaluate` turns an :class:`Inputs` (physical
parameters in Table I units, the load mode, the tip force, the drug doses) into an
:class:`Evaluation` that holds either the state of the neurite with its loads or the message
of the input error; the page only formats it.

The chain is the paper's: Table I -> Eq. non_dim (:meth:`PhysicalParameters.to_dimensionless`)
-> drug treatments of Table II (:func:`neurogel.treatments.apply_treatments`) -> the three
loads.  With the growth cone the state is that of the whole neurite (Sec. IV.A); with an
applied tip force it is that of the axoplasm towed by that load.  Both come from a route of
:mod:`neurogel.routes`, the full model (:data:`~neurogel.routes.DEFAULT_ROUTE`: the whole
neurite by :func:`neurogel.neurite.whole.solve_neurite_full`, the towed axoplasm by the full
route's threshold and point evaluators) unless the meta-model of Sec. II.H is asked for by
name (:data:`ROUTES`).  Every :class:`Evaluation` names its route; an approximation's carries
its distance from the full model at the same point
(:func:`neurogel.routes.difference_from_full`).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from ..analytic.neurite import NeuriteState
from ..parameters import Dimensionless, ParameterError
from ..physical import PhysicalParameters
from ..results import MESSAGES, State, Status
from ..routes import (
    DEFAULT_ROUTE,
    FullModelDifference,
    Route,
    Threshold,
    difference_from_full,
    get_route,
    route_names,
    with_approximations,
)
from ..treatments import Treatment, apply_treatments
from .controls import GROWTH_CONE, LOAD_MODES, TIP_FORCE, default_physical

__all__ = ["Inputs", "Evaluation", "evaluate", "towed_state", "state_of", "base_parameters",
           "VIEWS", "ROUTES", "ROUTE_LABELS", "HEADLINE_VALUE"]

#: The two views of the results.
VIEWS = ("physical", "dimensionless")

#: The routes the explorer offers, the default first: the full model and the approximations
#: with both a neurite and a point evaluator (the growth cone and the towing modes).
ROUTES: tuple[str, ...] = tuple(name for name in with_approximations("neurite")
                                if name in route_names("point"))

#: How the page names each route of :data:`ROUTES`.
ROUTE_LABELS = {"full": "full model", "metamodel": "meta-model"}


@dataclass(frozen=True)
class Inputs:
    """Everything the controls set.

    Parameters
    ----------
    physical : mapping of str to float
        Magnitudes of :class:`~neurogel.physical.PhysicalParameters` fields in Table I units
        (missing fields take their typical value).
    load : str
        :data:`~neurogel.explorer.controls.GROWTH_CONE` or ``TIP_FORCE``.
    force_pN : float
        Applied tip force in pN (used with ``TIP_FORCE`` only).
    doses : mapping of str to float
        Drug name -> dose in [0, 1]; zero doses are no treatment.
    route : str
        The route of the state and the phase diagram, one of :data:`ROUTES` (default the
        full model).
    """

    physical: Mapping[str, float] = field(default_factory=default_physical)
    load: str = GROWTH_CONE
    force_pN: float = 10.0
    doses: Mapping[str, float] = field(default_factory=dict)
    route: str = DEFAULT_ROUTE

    def treatments(self) -> list[Treatment]:
        """The non-zero doses as validated treatments, in the order given."""
        return [Treatment(name, dose) for name, dose in self.doses.items() if dose != 0.0]

    def with_changes(self, **changes: object) -> Inputs:
        """Copy with some fields replaced (``physical``/``doses`` are merged, not replaced)."""
        physical = dict(self.physical)
        physical.update(changes.pop("physical", {}))  # type: ignore[call-overload]
        doses = dict(self.doses)
        doses.update(changes.pop("doses", {}))  # type: ignore[call-overload]
        load = changes.pop("load", self.load)
        force = changes.pop("force_pN", self.force_pN)
        route = changes.pop("route", self.route)
        if changes:
            raise ParameterError(f"unknown input(s) {sorted(changes)}; valid are physical, "
                                 "load, force_pN, doses, route")
        return Inputs(physical, load, force, doses, route)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Evaluation:
    """Result of :func:`evaluate`.

    ``ok`` is False when the inputs were rejected or the route's solver failed; ``message``
    then says why and every other field but ``warnings``, ``load`` and ``route`` is None.
    ``base`` holds the untreated groups (with the towing load in ``Q``), ``params`` the
    treated ones, ``state`` the state with its loads, ``route`` the route that gave it and,
    for an approximation, ``comparison`` its distance from the full model.
    """

    ok: bool
    message: str
    warnings: tuple[str, ...] = ()
    physical: PhysicalParameters | None = None
    base: Dimensionless | None = None
    params: Dimensionless | None = None
    state: NeuriteState | None = None
    load: str = GROWTH_CONE
    route: str = DEFAULT_ROUTE
    comparison: FullModelDifference | None = None
    #: True when the inputs were valid but the route's solver gave no answer.
    solver_failed: bool = False

    def loads(self) -> dict[str, float]:
        """The loads on one axis: Q_mu, Q_s, Q_gc and, when towed, the applied Q."""
        if self.state is None:
            return {}
        out = {"Q_mu": self.state.Q_mu, "Q_s": self.state.Q_s, "Q_gc": self.state.Q_gc}
        if self.load == TIP_FORCE:
            out["Q_applied"] = self.state.Q_tip
        elif self.state.state is State.MOTILE:
            out["Q_tip"] = self.state.Q_tip
        return out

    def quantities(self, view: str) -> dict[str, tuple[float, str]]:
        """State quantities as ``name -> (value, unit)`` in the ``"physical"`` or
        ``"dimensionless"`` view: length, velocity and the loads (forces in pN when
        physical)."""
        if self.state is None or self.physical is None:
            if view not in VIEWS:
                raise ParameterError(f"view {view!r} must be one of {VIEWS}")
            return {}
        values = {"length": self.state.length, "velocity": self.state.velocity,
                  **self.loads()}
        return {k: self.shown(k, v, view) for k, v in values.items()}

    def shown(self, name: str, value: float, view: str) -> tuple[float, str]:
        """A dimensionless ``length``, ``velocity`` or load (``Q_*``) of this point as
        ``(value, unit)`` in ``view``: um, um/h and pN when physical (Eq. non_dim)."""
        if view not in VIEWS:
            raise ParameterError(f"view {view!r} must be one of {VIEWS}")
        if view == "dimensionless":
            return value, ""
        um, um_h, pN = self._units
        if name == "length":
            return value * um, "µm"
        if name == "velocity":
            return value * um_h, "µm/h"
        return value * pN, "pN"

    @functools.cached_property
    def _units(self) -> tuple[float, float, float]:
        """Length scale in um, velocity scale in um/h, and pN per unit load (Eq. non_dim)."""
        assert self.physical is not None
        s = self.physical.scales
        return (s.length.to("um").magnitude, s.velocity.to("um/h").magnitude,
                s.force(1.0).to("pN").magnitude)


def towed_state(p: Dimensionless, route: str = DEFAULT_ROUTE, threshold: Threshold | None = None,
                row: object = None) -> NeuriteState:
    """State of the axoplasm alone under the tip load ``p.Q`` (a towing experiment).

    The threshold and point evaluators of ``route`` (:mod:`neurogel.routes`): the order of
    ``Q`` with the stall loads ``Q_mu`` and ``Q_s`` decides the state
    (:func:`~neurogel.results.classify`, called by the point evaluator), which gives the
    static length or the travelling-wave velocity.  ``threshold`` is the route's ``Q_s`` of
    this axoplasm when already known (a row of the phase diagram), ``row`` the route's
    continuation state of the points solved before on the same axoplasm
    (:attr:`~neurogel.routes.Route.continuation`); both change the cost, not the answer.
    A failed solve is a ``failed`` state with NaN values and the solver's message.

    Examples
    --------
    >>> towed_state(Dimensionless(Q=0.045), "metamodel").state.value
    'static'
    """
    r: Route = get_route(route, "point")
    th = threshold if threshold is not None else r.threshold(p)  # type: ignore[misc]
    pt = r.point(p, th) if row is None else r.point(p, th, row=row)  # type: ignore[misc]
    velocity = 0.0 if pt.state is State.COLLAPSE else pt.velocity
    message = "" if pt.message == MESSAGES[Status.SUCCESS] else pt.message
    return NeuriteState(pt.state, pt.length, velocity, pt.Q_mu, pt.Q_s, pt.Q_gc, p.Q,
                        f"{route}, towed", message)


def base_parameters(inputs: Inputs) -> tuple[PhysicalParameters, Dimensionless]:
    """Validated physical parameters and their untreated groups (the towing load in ``Q``).

    Raises
    ------
    ParameterError
        For an invalid parameter, load mode or force, naming it and its allowed range.
    """
    if inputs.load not in LOAD_MODES:
        raise ParameterError(f"load {inputs.load!r} must be one of {LOAD_MODES}")
    phys = PhysicalParameters.from_si(dict(inputs.physical))
    base = phys.to_dimensionless()
    if inputs.load == TIP_FORCE:
        force = inputs.force_pN
        if isinstance(force, bool) or not isinstance(force, int | float) or not math.isfinite(
                force):
            raise ParameterError(f"tip force must be a finite number of pN, got {force!r}")
        base = base.replace(Q=phys.scales.load_from_force_pN(float(force)))
    return phys, base


def state_of(p: Dimensionless, load: str, route: str = DEFAULT_ROUTE) -> NeuriteState:
    """Whole-neurite state (growth cone: the route's neurite evaluator) or towed state (tip
    force: :func:`towed_state`) of the treated groups by ``route``."""
    if load == GROWTH_CONE:
        return get_route(route, "neurite").neurite(p)  # type: ignore[misc]
    return towed_state(p, route)


#: The value the headline gives with a state: the velocity of a motile state, the static
#: length of a static one (a collapse, an undecided or failed state has none).
HEADLINE_VALUE = {State.MOTILE: "velocity", State.STATIC: "length"}


def evaluate(inputs: Inputs) -> Evaluation:
    """Validate the inputs and compute the state, length, velocity and the three loads.

    Invalid input never raises: it gives ``ok=False`` and the library's message (which names
    the parameter and its allowed range).  A failed solve, or a non-finite result, is
    reported the same way with its reason rather than drawn; a state the solver cannot decide
    (near a threshold) is an answer, ``undecided``, with its reason in ``state.message``.
    By an approximation the full model is solved at the same point too, for its distance
    from it (``comparison``, :func:`neurogel.routes.difference_from_full`).

    Examples
    --------
    >>> e = evaluate(Inputs())  # Table I defaults with the growth cone, the full model
    >>> e.ok, e.state.state.value, e.route
    (True, 'static', 'full')
    >>> e = evaluate(Inputs(route="metamodel"))
    >>> e.comparison.quantity, round(e.comparison.relative_difference, 3)
    ('length', -0.188)
    >>> print(evaluate(Inputs(doses={"blebbistatin": 1.5})).message[:62])
    dose of 'blebbistatin' given an invalid value: 1.5; allowed ra
    """
    route = inputs.route
    try:
        if route not in ROUTES:
            raise ParameterError(f"route given an invalid value: {route!r}; valid routes are "
                                 f"{list(ROUTES)}")
        phys, base = base_parameters(inputs)
        params = apply_treatments(base, inputs.treatments())
    except ParameterError as exc:
        return Evaluation(False, str(exc), load=inputs.load, route=route)
    state = state_of(params, inputs.load, route)
    if state.state is State.FAILED:
        return Evaluation(False, f"The {ROUTE_LABELS[route]} could not be solved for these "
                          f"parameters: {state.message}", load=inputs.load, route=route,
                          solver_failed=True)
    values = (state.length, state.velocity, state.Q_s, state.Q_tip)
    if state.state is State.UNDECIDED:
        values = (state.Q_s,)
    if any(math.isnan(v) for v in values) or math.isinf(state.velocity):
        return Evaluation(False, f"The state could not be computed for these parameters "
                          f"(non-finite result {values}).", load=inputs.load, route=route,
                          solver_failed=True)
    warnings = tuple(f"{name}: {text}" for name, text in phys.outside_table_range().items()
                     if name != "Q")
    comparison = difference_from_full(route, state,
                                      lambda name: state_of(params, inputs.load, name))
    return Evaluation(True, "", warnings, phys, base, params, state, inputs.load, route,
                      comparison)
