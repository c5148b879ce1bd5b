"""Towing experiments: the axoplasm pulled at its tip by an applied force (growth cone lifted).

A force ``F`` on a neurite of diameter ``d`` is the tip stress ``F / (pi d^2/4)``, i.e. the load
``Q = F / (E pi d^2 / 4)`` (:meth:`neurogel.physical.Scales.load_from_force`).  The axoplasm
alone carries it, so the response follows the two thresholds of the axoplasm (Fig. 3(c)):

* ``F < F_mu = force(Q_mu)``: the neurite retracts (collapse);
* ``F_mu < F < F_s = force(Q_s)``: elastic elongation to the static length ``l_s(Q)``
  (Eq. finite_length for the meta-model, Eq. eq_integ_length for eps -> 0);
* ``F > F_s``: growth at the finite velocity ``V_n(Q)`` (Eq. velocity_neurite_simplified).

Methods: ``"metamodel"`` (the paper's closed forms), ``"eps0"`` (exact static lengths and
threshold ``Q_s0`` of the eps -> 0 limit; velocities are not defined there and are NaN) and
``"full"`` (the steady solvers of :mod:`neurogel.axoplasm.steady`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from ..analytic import metamodel, static_eps0
from ..parameters import Dimensionless, ParameterError
from ..physical import PhysicalParameters, Scales
from ..results import MESSAGES, State, Status, classify, provenance

__all__ = ["TOW_METHODS", "TowingThresholds", "TowingResponse", "thresholds", "tow", "tow_curve"]

#: Methods for the axoplasm's response.
TOW_METHODS = ("metamodel", "eps0", "full")


def _check_method(method: str) -> None:
    if method not in TOW_METHODS:
        raise ParameterError(f"method given an invalid value: {method!r}; valid methods are "
                             f"{list(TOW_METHODS)}")


def _scales(p: Dimensionless, physical: PhysicalParameters | None) -> Scales:
    return (physical or PhysicalParameters.from_dimensionless(p)).scales


@dataclass(frozen=True)
class TowingThresholds:
    """The two thresholds of the towed axoplasm, as loads and as forces in pN."""

    Q_mu: float
    Q_s: float
    F_mu_pN: float
    F_s_pN: float
    method: str
    status: Status
    message: str


def thresholds(p: Dimensionless, method: str = "metamodel",
               physical: PhysicalParameters | None = None) -> TowingThresholds:
    """Retraction and growth thresholds ``F_mu`` and ``F_s`` (pN) of the towed axoplasm.

    ``physical`` sets the scales and the diameter (default: Table I, d = 1 um).

    Examples
    --------
    >>> t = thresholds(Dimensionless(), "eps0")
    >>> round(t.F_mu_pN, 3), round(t.Q_s, 6)
    (7.069, 0.054771)
    """
    _check_method(method)
    status, message = Status.SUCCESS, MESSAGES[Status.SUCCESS]
    if method == "metamodel":
        Q_s = metamodel.threshold(p)
    elif method == "eps0":
        Q_s = static_eps0.threshold(p)
    else:
        from ..axoplasm.steady import stalling_threshold

        r = stalling_threshold(p)
        Q_s, status, message = float(r.Q_s), Status(int(r.status)), str(r.message)
    s = _scales(p, physical)
    F_s = s.force(Q_s).magnitude if math.isfinite(Q_s) else math.nan
    return TowingThresholds(p.Qmu, Q_s, s.force(p.Qmu).magnitude, F_s, method, status, message)


@dataclass(frozen=True)
class TowingResponse:
    """Response of the axoplasm to a tip force (dimensionless values and physical units)."""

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


def _static_length(q: Dimensionless, method: str) -> tuple[float, Status, str]:
    if method == "metamodel":
        return metamodel.static_length(q), Status.SUCCESS, MESSAGES[Status.SUCCESS]
    if method == "eps0":
        r = static_eps0.static_length(q)
        return r.length, r.status, r.message
    from ..axoplasm.steady import solve_static

    r = solve_static(q)
    return float(r.length), Status(int(r.status)), str(r.message)


def _velocity(q: Dimensionless, method: str) -> tuple[float, Status, str]:
    if method == "metamodel":
        return metamodel.motile_velocity(q), Status.SUCCESS, MESSAGES[Status.SUCCESS]
    if method == "eps0":
        return math.nan, Status.SUCCESS, "no growth velocity in the eps -> 0 limit"
    from ..axoplasm.steady import solve_travelling_wave

    r = solve_travelling_wave(q)
    return float(r.velocity), Status(int(r.status)), str(r.message)


def tow(p: Dimensionless, force_pN: float, method: str = "metamodel",
        physical: PhysicalParameters | None = None) -> TowingResponse:
    """Response of the axoplasm of ``p`` to a tip force ``force_pN`` (``p.Q`` is ignored).

    Examples
    --------
    >>> r = tow(Dimensionless(), 10.0)
    >>> r.state.value, round(r.Q, 5), round(r.length_um, 4)
    ('static', 0.04244, 0.2117)
    """
    _check_method(method)
    F = float(force_pN)
    if not math.isfinite(F):
        raise ParameterError(f"force_pN must be finite, got {force_pN!r}")
    s = _scales(p, physical)
    thr = thresholds(p, method, physical)
    Q = s.load_from_force(F)
    q = p.replace(Q=Q)
    state = classify(p.Qmu, thr.Q_s, Q) if thr.status.success else State.FAILED
    if state is State.FAILED:
        length, V, status, msg = math.nan, math.nan, thr.status, thr.message
    elif state is State.COLLAPSE:
        length, V, status, msg = 0.0, 0.0, Status.SUCCESS, MESSAGES[Status.SUCCESS]
    elif state is State.STATIC:
        V = 0.0
        length, status, msg = _static_length(q, method)
    else:
        length = math.inf
        V, status, msg = _velocity(q, method)
    if not status.success:
        state = State.FAILED
    return TowingResponse(F, Q, state, length, V, length * s.length.magnitude,
                          V * s.velocity.magnitude, thr, status, msg)


def tow_curve(p: Dimensionless, forces_pN: np.ndarray, method: str = "metamodel",
              physical: PhysicalParameters | None = None) -> xr.Dataset:
    """Towing responses on an array of forces, as an xarray Dataset over ``force`` (pN).

    Variables: ``Q``, ``state`` (string), ``length_um``, ``velocity_um_per_h``, ``status``;
    attributes: the thresholds, the parameters and :func:`neurogel.results.provenance`.
    """
    forces = np.asarray(forces_pN, dtype=float)
    if forces.ndim != 1 or forces.size == 0:
        raise ParameterError("forces_pN must be a non-empty 1-D array of forces in pN")
    physical = physical or PhysicalParameters.from_dimensionless(p)
    rs = [tow(p, float(F), method, physical) for F in forces]
    thr = rs[0].thresholds
    attrs = provenance(method=method, F_mu_pN=thr.F_mu_pN, F_s_pN=thr.F_s_pN, Q_mu=thr.Q_mu,
                       Q_s=thr.Q_s, **{f"param_{k}": str(v) for k, v in p.to_dict().items()})
    return xr.Dataset(
        {"Q": ("force", [r.Q for r in rs]),
         "state": ("force", [r.state.value for r in rs]),
         "length_um": ("force", [r.length_um for r in rs]),
         "velocity_um_per_h": ("force", [r.velocity_um_per_h for r in rs]),
         "status": ("force", [int(r.status) for r in rs])},
        coords={"force": ("force", forces, {"units": "pN"})}, attrs=attrs)
