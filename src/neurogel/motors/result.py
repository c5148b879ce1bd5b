"""The outcome of a time-dependent motor run: fields at the output times, balances, status."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from ..cf import unit_attributes
from ..results import SolverResult, State, Status, provenance
from .problem import MotorProblem

__all__ = ["MotorResult"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class MotorResult(SolverResult):
    """Solution of a :class:`MotorProblem` at the stored times.

    Attributes
    ----------
    problem : MotorProblem
        The problem that was solved.
    status : Status
        Return code (``status >= 0`` is success); ``message`` says why the run ended.
    state : State
        Collapse/static/motile when an event decided it, otherwise undecided (or failed).
    t, length, ldot : arrays, shape (n_t,)
        Stored times, lengths and tip velocities.
    y, y_face : arrays, shape (n_t, N) and (n_t, N + 1)
        Cell centres and faces in the scaled coordinate y = x / l at each stored time (the
        mesh of that time: a graded mesh is rebuilt as ``l`` changes).
    rho, c, sigma : arrays, shape (n_t, N)
        Microtubule density, motor concentration and total stress at the cell centres.
    v : array, shape (n_t, N + 1)
        Cortical velocity on the faces ``y_face``.
    mt_mass, mt_source : arrays, shape (n_t,)
        ``int rho dx`` and the time integral of its source ``eps int (1 - rho)``, both from 0:
        ``mt_mass - mt_mass[0] - mt_source`` is the microtubule balance error.
    motor_mass, motor_exchange : arrays, shape (n_t,)
        ``int c dx`` and the time integral of turnover minus the tip outflux.
    stats : dict
        Cost counters of the integrator.
    """

    problem: MotorProblem
    status: Status
    message: str
    state: State
    t: Array
    length: Array
    ldot: Array
    y: Array
    y_face: Array
    rho: Array
    c: Array
    sigma: Array
    v: Array
    mt_mass: Array
    mt_source: Array
    motor_mass: Array
    motor_exchange: Array
    stats: dict[str, Any] = field(default_factory=dict)

    @property
    def mt_balance_error(self) -> float:
        """Largest ``|M(t) - M(0) - int source|`` relative to ``M(0)``."""
        err = self.mt_mass - self.mt_mass[0] - self.mt_source
        return float(np.max(np.abs(err)) / self.mt_mass[0])

    @property
    def motor_balance_error(self) -> float:
        """Largest ``|C(t) - C(0) - int (turnover - tip outflux)|`` relative to ``C(0)``."""
        err = self.motor_mass - self.motor_mass[0] - self.motor_exchange
        return float(np.max(np.abs(err)) / max(self.motor_mass[0], 1e-300))

    def x(self, k: int = -1) -> Array:
        """Physical cell positions ``x = l y`` at the stored time index ``k``."""
        return self.length[k] * self.y[k]

    @property
    def decision_time(self) -> float:
        """Time of the event that decided the state (the last stored time, where the run
        stopped); ``nan`` without one."""
        decided = self.state in (State.COLLAPSE, State.STATIC, State.MOTILE)
        return float(self.t[-1]) if decided and self.t.size else math.nan

    def to_xarray(self) -> xr.Dataset:
        """Dataset with the fields on (t, cell) and (t, face), the meshes ``y`` and
        ``y_face`` as coordinates, and provenance attributes.

        Everything is in the scales of Eq. (15) (``units`` ``"1"``, the scale in the
        ``long_name``; ``units_system = "dimensionless"``).  The record ends where the run
        stopped: ``t_final_dimensionless`` and ``final_length_dimensionless`` are its last
        time and length, and a decided run has ``decision_time_dimensionless`` there too
        (:func:`neurogel.cf.unit_attributes`)."""
        n = self.y.shape[1]
        p, m = self.problem.params, self.problem.motors
        end = {"t_final": ("time", float(self.t[-1])),
               "final_length": ("length", float(self.length[-1])),
               "final_velocity": ("velocity", float(self.ldot[-1]))} if self.t.size else {}
        if not math.isnan(self.decision_time):
            end["decision_time"] = ("time", self.decision_time)
        attrs = provenance(
            solver="neurogel.motors.simulate", status=int(self.status), message=self.message,
            state=str(self.state), n_cells=n, **{f"param_{k}": v for k, v in p.to_dict().items()},
            **{f"motor_{k}": v for k, v in m.to_dict().items()},
            **{f"stats_{k}": v for k, v in self.stats.items()},
            **unit_attributes(end, None))
        data = {name: (dims, getattr(self, name),
                       {"units": "1", "long_name": long_name})
                for name, (dims, long_name) in _VARIABLES.items()}
        coords = {"t": ("t", self.t, {"units": "1", "long_name": "time, in units of eta/E"}),
                  "y": (("t", "cell"), self.y,
                        {"units": "1", "long_name": "cell centres in y = x / l"}),
                  "y_face": (("t", "face"), self.y_face,
                             {"units": "1", "long_name": "cell faces in y = x / l"})}
        return xr.Dataset(data, coords=coords,
                          attrs={k: (str(v) if isinstance(v, bool) or v is None else v)
                                 for k, v in attrs.items()})


_L, _V = "in units of sqrt(eta/zeta_mu)", "in units of E/sqrt(eta zeta_mu)"
#: Dimensions and long names of the stored fields.
_VARIABLES = {
    "length": (("t",), f"neurite length l(t), {_L}"),
    "ldot": (("t",), f"tip velocity dl/dt, {_V}"),
    "rho": (("t", "cell"), "microtubule density rho / rho_bar"),
    "c": (("t", "cell"), "motor concentration c / c_bar"),
    "sigma": (("t", "cell"), "total stress, in units of E"),
    "v": (("t", "face"), f"cortical velocity, {_V}"),
    "mt_mass": (("t",), f"microtubule mass int_0^l rho dx, {_L}"),
    "mt_source": (("t",), f"polymerised mass int_0^t eps int_0^l (1 - rho) dx dt, {_L}"),
    "motor_mass": (("t",), f"motor mass int_0^l c dx, {_L}"),
    "motor_exchange": (("t",), f"motors gained by turnover minus the tip outflux, {_L}"),
}
