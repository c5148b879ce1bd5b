"""Dose-response of the whole neurite to the drugs of Table II and to their combinations.

A *regimen* is one drug of Table II, or several applied in sequence, each at the same dose
``d`` in ``[0, 1]`` (0: untreated, 1: the full effect documented in
:mod:`neurogel.treatments`).  Along ``d`` the neurite's state, static length and velocity are
computed by the full model (:func:`neurogel.neurite.whole.solve_neurite_full`, the answer)
and by the meta-model beside it.

The state is decided by the order of the three stall loads (Sec. IV.A): collapse when
``Q_gc <= Q_mu``, motile when ``Q_gc >= Q_s``, static in between.  The dose of each state
change is therefore the root of a *state-change function*, the margin ``Q_gc - Q_mu`` (collapse
boundary) or ``Q_gc - Q_s`` (motility boundary) as a function of the dose; it is bracketed by
two doses of the grid whose states differ and located by Brent's method to
:data:`DOSE_TOL`.  A change at a dose where a drug switches regime (taxol's Q_mu effect stops
above :data:`~neurogel.treatments.REGIME_SWITCH`) is a jump of the margin and is located at the
switch.

Examples
--------
>>> ds = dose_response("nocodazole", doses=[0.0, 0.5, 1.0], methods=("metamodel",))
>>> ds.state_name.sel(route="metamodel").values.tolist()
['static', 'collapse', 'collapse']
>>> round(float(ds.change_dose.sel(route="metamodel")[0]), 4)
0.3428
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr
from scipy.optimize import brentq

from ..analytic.neurite import NeuriteState
from ..cf import state_flags
from ..parameters import PAPER_DEFAULTS, Dimensionless, ParameterError
from ..physical import PAPER_PHYSICAL
from ..results import STATE_CODES, State, provenance
from ..routes import with_approximations
from ..treatments import DRUGS, TREATED_GROUPS, Treatment, apply_treatments, drug_names
from ..units import DISPLAY_UNITS
from .whole import neurite_state, solve_neurite_full

__all__ = ["COMBINATIONS", "DOSE_TOL", "ROUTES", "StateChange", "regimen_names",
           "regimen_drugs", "dose_response", "state_changes", "treated"]

#: Routes of a dose-response: the full model (the answer) and the meta-model beside it.
ROUTES = with_approximations("neurite")

#: Absolute tolerance on the dose of a state change.
DOSE_TOL = 1e-6

#: The combinations the paper discusses (Sec. IV.C): each drug at the same dose, in order.
COMBINATIONS: dict[str, tuple[str, ...]] = {
    "nocodazole + latrunculin": ("nocodazole", "latrunculin"),
    "nocodazole + BDM": ("nocodazole", "BDM"),
    "blebbistatin + nocodazole": ("blebbistatin", "nocodazole"),
    "blebbistatin + cytochalasin": ("blebbistatin", "cytochalasin"),
    "blebbistatin + trypsin": ("blebbistatin", "trypsin"),
}


def regimen_names() -> list[str]:
    """The single drugs of Table II, then the combinations of :data:`COMBINATIONS`."""
    return drug_names() + list(COMBINATIONS)


def regimen_drugs(name: str) -> tuple[str, ...]:
    """The drugs of a regimen: a key of :data:`COMBINATIONS`, or drug names (any spelling
    :class:`Treatment` accepts) joined by ``" + "``.

    Examples
    --------
    >>> regimen_drugs("taxol + bdm")
    ('taxol', 'BDM')
    """
    if name in COMBINATIONS:
        return COMBINATIONS[name]
    return tuple(Treatment(part.strip(), 0.0).drug for part in str(name).split(" + "))


def treated(base: Dimensionless, drugs: Sequence[str], dose: float) -> Dimensionless:
    """``base`` after every drug of ``drugs`` at ``dose``, applied in sequence."""
    return apply_treatments(base, [Treatment(d, dose) for d in drugs])


@dataclass(frozen=True)
class StateChange:
    """A change of state along the dose: between ``before`` (lower doses) and ``after``."""

    dose: float
    before: State
    after: State
    boundary: str  # "collapse" (Q_gc = Q_mu) or "motility" (Q_gc = Q_s)

    def describe(self) -> str:
        """E.g. ``"static -> collapse at dose 0.285"``."""
        return f"{self.before.value} -> {self.after.value} at dose {self.dose:.4g}"


def _state(p: Dimensionless, method: str) -> tuple[NeuriteState, str]:
    """The state by ``method`` and its solver message (the full model's solver has one)."""
    if method == "full":
        r = solve_neurite_full(p)
        return r.state, r.message
    return neurite_state(p, method), ""


def _margin(boundary: str, base: Dimensionless, drugs: Sequence[str], method: str,
            dose: float) -> float:
    st = _state(treated(base, drugs, dose), method)[0]
    other = st.Q_mu if boundary == "collapse" else st.Q_s
    if not math.isfinite(other):
        raise ArithmeticError(f"the {method} route failed at dose {dose!r}")
    return st.Q_gc - other


def _boundary(a: State, b: State) -> str:
    return "collapse" if State.COLLAPSE in (a, b) else "motility"


def state_changes(base: Dimensionless, drugs: Sequence[str], doses: np.ndarray,
                  states: Sequence[State], method: str) -> list[StateChange]:
    """State changes between neighbouring ``doses``, each located by Brent's method on its
    state-change function (module docstring).  Pairs touching a failed point are skipped."""
    out: list[StateChange] = []
    for k in range(len(doses) - 1):
        a, b = states[k], states[k + 1]
        if a is b or State.FAILED in (a, b):
            continue
        # collapse <-> motile in one step crosses both boundaries, with a static window
        # (perhaps thinner than the tolerance) between them: locate each
        if {a, b} == {State.COLLAPSE, State.MOTILE}:
            steps = [(a, State.STATIC, _boundary(a, State.STATIC)),
                     (State.STATIC, b, _boundary(State.STATIC, b))]
        else:
            steps = [(a, b, _boundary(a, b))]
        found = []
        for before, after, kind in steps:
            lo, hi = float(doses[k]), float(doses[k + 1])
            try:
                d = brentq(lambda x, kind=kind: _margin(kind, base, drugs, method, x), lo, hi,
                           xtol=DOSE_TOL)
            except (ValueError, ArithmeticError):
                continue
            found.append(StateChange(float(d), before, after, kind))
        out += sorted(found, key=lambda c: c.dose)
    return out


def dose_response(regimen: str, base: Dimensionless = PAPER_DEFAULTS,
                  doses: Sequence[float] | np.ndarray | None = None,
                  methods: Sequence[str] = ROUTES, continued: bool = False) -> xr.Dataset:
    """The neurite along the dose of ``regimen``, by each route of ``methods``.

    Parameters
    ----------
    regimen : str
        A drug of Table II (:data:`neurogel.treatments.DRUGS`) or a combination of
        :data:`COMBINATIONS`.
    base : Dimensionless
        The untreated neurite (paper defaults by default).
    doses : array_like, optional
        Increasing doses in ``[0, 1]``; 41 evenly spaced by default.  State changes are
        bracketed between neighbours and located by root finding.
    methods : sequence of str
        Routes among :data:`ROUTES`, the full model (the answer) and the meta-model;
        both by default.
    continued : bool
        Solve the full model's doses as one path, each from the solutions at the doses
        before it (:class:`~neurogel.neurite.plane_rows.PlaneRow` along the dose): the same
        states, the same loads, lengths and velocities to the solvers' tolerance, at a
        fraction of the cost.  By default every dose is solved alone
        (:func:`~neurogel.neurite.whole.solve_neurite_full`), as the state changes are.

    Returns
    -------
    xarray.Dataset
        Over ``(route, dose)``: ``state`` (codes of
        :data:`neurogel.results.STATE_CODES`), ``state_name``, ``length`` and
        ``length_um``, ``velocity`` and ``velocity_um_per_h``, the loads ``Q_mu``, ``Q_s``,
        ``Q_gc`` and the solver ``message``; over ``dose`` the treated groups
        (``Qc, vp, Qmu, eps, a``); over ``(route, change)`` the located ``change_dose``,
        ``change_from``, ``change_to`` and ``change_boundary`` (NaN / empty padding).  Every
        variable carries ``long_name`` and ``units``.

    Raises
    ------
    ParameterError
        For an unknown regimen or route, or doses outside ``[0, 1]`` or not increasing.
    """
    drugs = regimen_drugs(regimen)
    d = np.linspace(0.0, 1.0, 41) if doses is None else np.asarray(doses, dtype=float)
    if d.ndim != 1 or d.size < 2 or not np.all(np.isfinite(d)):
        raise ParameterError("doses must be a 1-D array of at least two finite values in [0, 1]")
    if d[0] < 0.0 or d[-1] > 1.0 or np.any(np.diff(d) <= 0):
        raise ParameterError(f"doses must increase within [0, 1], got {d[0]!r} .. {d[-1]!r}")
    unknown = [m for m in methods if m not in ROUTES]
    if unknown or not methods:
        raise ParameterError(f"methods given invalid value(s) {list(unknown)}; valid routes "
                             f"are {list(ROUTES)}")
    L, V = PAPER_PHYSICAL.scales.length.magnitude, PAPER_PHYSICAL.scales.velocity.magnitude
    shape = (len(methods), d.size)
    code, length, vel = np.empty(shape, int), np.empty(shape), np.empty(shape)
    loads = {k: np.empty(shape) for k in ("Q_mu", "Q_s", "Q_gc")}
    names = np.empty(shape, dtype=object)
    messages = np.empty(shape, dtype=object)
    changes: list[list[StateChange]] = []
    params = [treated(base, drugs, float(x)) for x in d]
    for i, method in enumerate(methods):
        states = []
        path = None
        if continued and method == "full":
            from .plane_rows import PlaneRow

            path = PlaneRow(None)
        shared: dict[tuple[float, ...], Any] = {}  # the path's thresholds and rows
        for j, p in enumerate(params):
            if path is None:
                st, msg = _state(p, method)
            else:
                r = path.solve(p, shared, at=float(d[j]))
                st, msg = r.state, r.message
            states.append(st.state)
            code[i, j], names[i, j], messages[i, j] = STATE_CODES[st.state], st.state.value, msg
            length[i, j], vel[i, j] = st.length, st.velocity
            for k in loads:
                loads[k][i, j] = getattr(st, k)
        changes.append(state_changes(base, drugs, d, states, method))
    n_change = max(1, max(len(c) for c in changes))
    c_dose = np.full((len(methods), n_change), np.nan)
    c_from = np.full((len(methods), n_change), "", dtype=object)
    c_to, c_kind = c_from.copy(), c_from.copy()
    for i, cs in enumerate(changes):
        for k, c in enumerate(cs):
            c_dose[i, k], c_from[i, k], c_to[i, k], c_kind[i, k] = (
                c.dose, c.before.value, c.after.value, c.boundary)
    md, mc = ("route", "dose"), ("route", "change")
    one = "1"
    data = {
        "state": (md, code.astype(np.int8), {"long_name": "state of the neurite",
                                             **state_flags()}),
        "state_name": (md, names.astype(str), {"long_name": "state of the neurite"}),
        "length": (md, length, {"long_name": "static length l (0 collapse, inf motile)",
                                "units": one}),
        "length_um": (md, length * L, {"long_name": "static length",
                                       "units": DISPLAY_UNITS["length"]}),
        "velocity": (md, vel, {"long_name": "tip velocity V (0 unless motile)", "units": one}),
        "velocity_um_per_h": (md, vel * V, {"long_name": "tip velocity",
                                             "units": DISPLAY_UNITS["velocity"]}),
        **{k: (md, v, {"long_name": f"stall load {k} (in units of the stress scale)",
                       "units": one}) for k, v in loads.items()},
        "message": (md, messages.astype(str), {"long_name": "solver message"}),
        **{k: ("dose", np.array([getattr(p, k) for p in params]),
               {"long_name": f"treated {k}", "units": one}) for k in TREATED_GROUPS},
        "change_dose": (mc, c_dose, {"long_name": "dose of a change of state", "units": one}),
        "change_from": (mc, c_from.astype(str), {"long_name": "state below the change"}),
        "change_to": (mc, c_to.astype(str), {"long_name": "state above the change"}),
        "change_boundary": (mc, c_kind.astype(str),
                            {"long_name": "boundary crossed: collapse (Q_gc = Q_mu) or "
                                          "motility (Q_gc = Q_s)"}),
    }
    return xr.Dataset(
        data,
        coords={"route": ("route", list(methods), {"long_name": "route to the neurite state"}),
                "dose": ("dose", d, {"long_name": "dose (fraction of the full effect)",
                                     "units": one}),
                "change": ("change", np.arange(n_change), {"long_name": "index of a change",
                                                           "units": "1"})},
        attrs=provenance(route=", ".join(methods), regimen=regimen, drugs=", ".join(drugs),
                         effects="; ".join(e.describe() for x in drugs
                                           for e in DRUGS[x].effects),
                         **{f"param_{k}": str(v) for k, v in base.to_dict().items()}))
