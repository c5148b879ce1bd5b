"""The explorer's model layer: control values -> parameters -> state, in both views.

Nothing here knows about the page.  :func:`evaluate` turns an :class:`Inputs` (physical
parameters in Table I units, the load mode, the tip force, the drug doses) into an
:class:`Evaluation` that holds either the state of the neurite with its loads or the message
of the input error; the page only formats it.

The route is the paper's: Table I -> Eq. non_dim (:meth:`PhysicalParameters.to_dimensionless`)
-> drug treatments of Table II (:func:`neurogel.treatments.apply_treatments`) -> the three
loads.  With the growth cone the state is that of the whole neurite
(:func:`neurogel.analytic.neurite.neurite_state_metamodel`, Eqs. finite_length_axon and
velocity_total_neurite); with an applied tip force it is that of the axoplasm towed by that
load (the meta-model Eqs. finite_length and velocity_neurite_simplified).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from ..analytic.neurite import NeuriteState
from ..parameters import Dimensionless, ParameterError
from ..physical import PhysicalParameters
from ..results import State
from ..routes import get_route
from ..treatments import Treatment, apply_treatments
from .controls import GROWTH_CONE, LOAD_MODES, TIP_FORCE, default_physical

__all__ = ["Inputs", "Evaluation", "evaluate", "towed_state", "base_parameters", "VIEWS"]

#: The two views of the results.
VIEWS = ("physical", "dimensionless")

#: The route of :mod:`neurogel.routes` that the explorer evaluates (the paper's, instant).
ROUTE = "metamodel"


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
    """

    physical: Mapping[str, float] = field(default_factory=default_physical)
    load: str = GROWTH_CONE
    force_pN: float = 10.0
    doses: Mapping[str, float] = field(default_factory=dict)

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
        if changes:
            raise ParameterError(f"unknown input(s) {sorted(changes)}; valid are physical, "
                                 "load, force_pN, doses")
        return Inputs(physical, load, force, doses)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Evaluation:
    """Result of :func:`evaluate`.

    ``ok`` is False when the inputs were rejected; ``message`` then says why and every other
    field but ``warnings`` is None.  ``base`` holds the untreated groups (with the towing load
    in ``Q``), ``params`` the treated ones, ``state`` the state with its loads.
    """

    ok: bool
    message: str
    warnings: tuple[str, ...] = ()
    physical: PhysicalParameters | None = None
    base: Dimensionless | None = None
    params: Dimensionless | None = None
    state: NeuriteState | None = None
    load: str = GROWTH_CONE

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
        if view not in VIEWS:
            raise ParameterError(f"view {view!r} must be one of {VIEWS}")
        if self.state is None or self.physical is None:
            return {}
        length, velocity = self.state.length, self.state.velocity
        if view == "dimensionless":
            out = {"length": (length, ""), "velocity": (velocity, "")}
            out.update({k: (v, "") for k, v in self.loads().items()})
            return out
        um, um_h, pN = self._units
        out = {"length": (length * um, "µm"), "velocity": (velocity * um_h, "µm/h")}
        out.update({k: (v * pN, "pN") for k, v in self.loads().items()})
        return out

    @functools.cached_property
    def _units(self) -> tuple[float, float, float]:
        """Length scale in um, velocity scale in um/h, and pN per unit load (Eq. non_dim)."""
        assert self.physical is not None
        s = self.physical.scales
        return (s.length.to("um").magnitude, s.velocity.to("um/h").magnitude,
                s.force(1.0).to("pN").magnitude)


def towed_state(p: Dimensionless) -> NeuriteState:
    """State of the axoplasm alone under the tip load ``p.Q`` (a towing experiment).

    The point evaluator of the meta-model route (:mod:`neurogel.routes`): the order of ``Q``
    with the stall loads ``Q_mu`` and ``Q_s`` decides the state
    (:func:`~neurogel.results.classify`), the static length is Eq. finite_length and the
    velocity Eq. velocity_neurite_simplified.

    Examples
    --------
    >>> towed_state(Dimensionless(Q=0.045)).state.value
    'static'
    """
    route = get_route(ROUTE, "point")
    r = route.point(p, route.threshold(p))
    velocity = 0.0 if r.state is State.COLLAPSE else r.velocity
    return NeuriteState(r.state, r.length, velocity, r.Q_mu, r.Q_s, r.Q_gc, p.Q,
                        f"{ROUTE}, towed")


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


def state_of(p: Dimensionless, load: str) -> NeuriteState:
    """Whole-neurite state (growth cone) or towed state (tip force) of the treated groups."""
    return get_route(ROUTE, "neurite").neurite(p) if load == GROWTH_CONE else towed_state(p)


def evaluate(inputs: Inputs) -> Evaluation:
    """Validate the inputs and compute the state, length, velocity and the three loads.

    Invalid input never raises: it gives ``ok=False`` and the library's message (which names
    the parameter and its allowed range).  A non-finite result is reported the same way
    rather than drawn.

    Examples
    --------
    >>> e = evaluate(Inputs())  # Table I defaults with the growth cone
    >>> e.ok, e.state.state.value
    (True, 'static')
    >>> print(evaluate(Inputs(doses={"blebbistatin": 1.5})).message[:62])
    dose of 'blebbistatin' given an invalid value: 1.5; allowed ra
    """
    try:
        phys, base = base_parameters(inputs)
        params = apply_treatments(base, inputs.treatments())
    except ParameterError as exc:
        return Evaluation(False, str(exc), load=inputs.load)
    state = state_of(params, inputs.load)
    values = (state.length, state.velocity, state.Q_s, state.Q_tip)
    if any(math.isnan(v) for v in values) or not math.isfinite(state.velocity):
        return Evaluation(False, f"The state could not be computed for these parameters "
                          f"(non-finite result {values}).", load=inputs.load)
    warnings = tuple(f"{name}: {text}" for name, text in phys.outside_table_range().items()
                     if name != "Q")
    return Evaluation(True, "", warnings, phys, base, params, state, inputs.load)
