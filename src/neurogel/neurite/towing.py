"""Towing experiments: the axoplasm pulled at its tip by an applied force (growth cone lifted).

A force ``F`` on a neurite of diameter ``d`` is the tip stress ``F / (pi d^2/4)``, i.e. the load
``Q = F / (E pi d^2 / 4)`` (:meth:`neurogel.physical.Scales.load_from_force_pN`).  The axoplasm
alone carries it, so the response follows the two thresholds of the axoplasm (Fig. 3(c)):

* ``F < F_mu = force(Q_mu)``: the neurite retracts (collapse);
* ``F_mu < F < F_s = force(Q_s)``: elastic elongation to the static length ``l_s(Q)``
  (Eq. finite_length for the meta-model, Eq. eq_integ_length for eps -> 0);
* ``F > F_s``: growth at the finite velocity ``V_n(Q)`` (Eq. velocity_neurite_simplified).

Methods are the routes of :mod:`neurogel.routes` with a threshold and a point evaluator:
``"full"`` (the steady solvers of :mod:`neurogel.axoplasm.steady`, the default), the
approximations ``"metamodel"`` (the paper's closed forms) and ``"eps0"`` (exact static lengths
and threshold ``Q_s0`` of the eps -> 0 limit; velocities are not defined there and are NaN),
and ``"simulation"`` (time-dependent runs).
The state follows the rule :func:`neurogel.results.classify` of the route's point evaluator.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import xarray as xr

from ..parameters import Dimensionless, ParameterError
from ..physical import PhysicalParameters, Scales
from ..results import SolverResult, State, Status, physical_kinds, provenance
from ..routes import DEFAULT_ROUTE, Threshold, get_route

__all__ = ["TowingThresholds", "TowingResponse", "thresholds", "tow", "tow_curve"]

def _scales(p: Dimensionless, physical: PhysicalParameters | None) -> Scales:
    return (physical or PhysicalParameters.from_dimensionless(p)).scales


@dataclass(frozen=True)
class TowingThresholds(SolverResult):
    """The two thresholds of the towed axoplasm, as loads and as forces in pN."""

    PHYSICAL = physical_kinds(stresses=("Q_mu", "Q_s"))

    Q_mu: float
    Q_s: float
    F_mu_pN: float
    F_s_pN: float
    method: str
    status: Status
    message: str

    def sample_forces(self) -> list[float]:
        """One force in each regime: below ``F_mu``, between the thresholds and above ``F_s``,
        spaced by the gap ``F_s - F_mu``.

        Examples
        --------
        >>> TowingThresholds(0.03, 0.05, 7.0, 12.0, "metamodel", 0, "").sample_forces()
        [2.0, 9.5, 17.0]
        """
        gap = self.F_s_pN - self.F_mu_pN
        return [self.F_mu_pN - gap, self.F_mu_pN + 0.5 * gap, self.F_s_pN + gap]


def thresholds(p: Dimensionless, method: str = DEFAULT_ROUTE,
               physical: PhysicalParameters | None = None) -> TowingThresholds:
    """Retraction and growth thresholds ``F_mu`` and ``F_s`` (pN) of the towed axoplasm.

    ``physical`` sets the scales and the diameter (default: Table I, d = 1 um).

    Examples
    --------
    >>> t = thresholds(Dimensionless(), "eps0")
    >>> round(t.F_mu_pN, 3), round(t.Q_s, 6)
    (7.069, 0.054771)
    """
    th = get_route(method, "threshold").threshold(p)
    Q_s, status, message = th.Q_s, th.status, th.message
    s = _scales(p, physical)
    F_s = s.force(Q_s).magnitude if math.isfinite(Q_s) else math.nan
    return TowingThresholds(p.Qmu, Q_s, s.force(p.Qmu).magnitude, F_s, method, status, message)


@dataclass(frozen=True)
class TowingResponse(SolverResult):
    """Response of the axoplasm to a tip force (dimensionless values and physical units)."""

    PHYSICAL = physical_kinds(stresses=("Q",), lengths=("length",), velocities=("velocity",))

    force_pN: float
    Q: float
    state: State
    length: float
    velocity: float
    length_um: float
    velocity_um_per_h: float
    thresholds: TowingThresholds
    status: Status
    message: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready mapping (the thresholds flattened)."""
        t = self.thresholds
        return {"force_pN": self.force_pN, "Q": self.Q, "state": self.state.value,
                "length": self.length, "length_um": self.length_um, "velocity": self.velocity,
                "velocity_um_per_h": self.velocity_um_per_h, "Q_mu": t.Q_mu, "Q_s": t.Q_s,
                "F_mu_pN": t.F_mu_pN, "F_s_pN": t.F_s_pN, "method": t.method,
                "status": int(self.status), "message": self.message}


def tow(p: Dimensionless, force_pN: float, method: str = DEFAULT_ROUTE,
        physical: PhysicalParameters | None = None) -> TowingResponse:
    """Response of the axoplasm of ``p`` to a tip force ``force_pN`` (``p.Q`` is ignored).

    Examples
    --------
    >>> r = tow(Dimensionless(), 10.0)
    >>> r.state.value, round(r.Q, 5), round(r.length_um, 4), r.thresholds.method
    ('static', 0.04244, 0.2449, 'full')
    """
    point = get_route(method, "point").point  # an unknown route fails before any work
    F = float(force_pN)
    if not math.isfinite(F):
        raise ParameterError(f"force_pN must be finite, got {force_pN!r}")
    return _response(p, F, point, _scales(p, physical), thresholds(p, method, physical))


def _response(p: Dimensionless, F: float, point: Callable[..., Any], s: Scales,
              thr: TowingThresholds, row: Any = None) -> TowingResponse:
    """:func:`tow` at the force ``F`` (pN) by the route's ``point`` solver, given the scales
    and thresholds of ``p``; ``row`` is the route's continuation state of the points solved
    before on the same axoplasm (:attr:`neurogel.routes.Route.continuation`), None to solve
    the point alone."""
    Q = s.load_from_force_pN(F)
    if not thr.status.success:
        state, length, V, status, msg = State.FAILED, math.nan, math.nan, thr.status, thr.message
    else:
        at, th = p.replace(Q=Q), Threshold(thr.Q_s, thr.status, thr.message)
        r = point(at, th) if row is None else point(at, th, row=row)
        state, length, status, msg = r.state, r.length, r.status, r.message
        V = 0.0 if state is State.COLLAPSE else r.velocity
    return TowingResponse(F, Q, state, length, V, length * s.length.magnitude,
                          V * s.velocity.magnitude, thr, status, msg)


def tow_curve(p: Dimensionless, forces_pN: np.ndarray, method: str = DEFAULT_ROUTE,
              physical: PhysicalParameters | None = None) -> xr.Dataset:
    """Towing responses on an array of forces, as an xarray Dataset over ``force`` (pN).

    The forces share the axoplasm of ``p``: its thresholds are computed once, and a route
    with a continuation (:attr:`neurogel.routes.Route.continuation`, the full model's) solves
    each force from the solutions at the forces before it, as a row of a sweep in ``Q`` (the
    same states as :func:`tow` at each force, the same lengths and velocities to the solver
    tolerance).

    Variables: ``Q``, ``state`` (string), ``length_um``, ``velocity_um_per_h``, ``status``;
    attributes: the thresholds, the parameters and :func:`neurogel.results.provenance`.
    """
    forces = np.asarray(forces_pN, dtype=float)
    if forces.ndim != 1 or forces.size == 0:
        raise ParameterError("forces_pN must be a non-empty 1-D array of forces in pN")
    if not np.all(np.isfinite(forces)):
        raise ParameterError(f"forces_pN must be finite, got {forces_pN!r}")
    route = get_route(method, "point")
    physical = physical or PhysicalParameters.from_dimensionless(p)
    thr = thresholds(p, method, physical)
    row = route.continuation() if route.continuation is not None else None
    scales = physical.scales
    rs = [_response(p, float(F), route.point, scales, thr, row) for F in forces]
    attrs = provenance(route=method, method=method, F_mu_pN=thr.F_mu_pN, F_s_pN=thr.F_s_pN,
                       Q_mu=thr.Q_mu, Q_s=thr.Q_s,
                       **{f"param_{k}": str(v) for k, v in p.to_dict().items()})
    return xr.Dataset(
        {"Q": ("force", [r.Q for r in rs]),
         "state": ("force", [r.state.value for r in rs]),
         "length_um": ("force", [r.length_um for r in rs]),
         "velocity_um_per_h": ("force", [r.velocity_um_per_h for r in rs]),
         "status": ("force", [int(r.status) for r in rs])},
        coords={"force": ("force", forces, {"units": "pN"})}, attrs=attrs)
