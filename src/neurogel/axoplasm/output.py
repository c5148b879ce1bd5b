"""Results of a time-dependent run: saved snapshots and the xarray Dataset built from them.

Only the states at the chosen save times are kept (never every step), so the memory of a
run is bounded by ``len(save_times) * (4 N + 8)`` numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from .. import cf
from ..results import SolverResult, State, Status, physical_kinds, provenance
from ..units import DISPLAY_UNITS
from .problem import AxoplasmProblem, SolverOptions

if TYPE_CHECKING:
    from ..physical import Scales

__all__ = ["SimulationResult", "Snapshots", "write_dataset"]

_FACE_FIELDS = ("x_face", "v", "v_mu", "sigma")
_CELL_FIELDS = ("x_cell", "rho")
_SCALARS = ("length", "velocity", "Q", "mass", "source_integral")


@dataclass
class Snapshots:
    """Fields at the save times (lists of arrays of fixed sizes ``N`` and ``N + 1``)."""

    times: list[float] = field(default_factory=list)
    data: dict[str, list[Any]] = field(default_factory=dict)

    def keep_every_other(self) -> None:
        """Drop every other snapshot (the first is kept), halving the density in time."""
        self.times = self.times[::2]
        self.data = {k: v[::2] for k, v in self.data.items()}

    def end_with(self, other: Snapshots) -> None:
        """End with the last snapshot of ``other``: the snapshots from its time on are
        replaced by it."""
        keep = sum(t < other.times[-1] for t in self.times)
        self.times = self.times[:keep] + other.times[-1:]
        self.data = {k: v[:keep] + other.data[k][-1:] for k, v in self.data.items()}

    def add(self, t: float, fields: dict[str, Any]) -> None:
        """Store one snapshot (``fields`` from ``Discretization.fields`` plus extras)."""
        self.times.append(float(t))
        for key in _FACE_FIELDS + _CELL_FIELDS + _SCALARS:
            self.data.setdefault(key, []).append(np.array(fields[key], copy=True))


@dataclass
class SimulationResult(SolverResult):
    """Outcome of :func:`neurogel.axoplasm.simulate`.

    Attributes
    ----------
    state : State
        collapse / static / motile / undecided, or failed when ``status < 0``.
    length : float
        Static length (extrapolated limit) for a static state, else the final length.
    velocity : float
        Converged tip velocity for a motile state, else the final ``dl/dt``.
    t_final : float
        Time of the decision (collapse time for a collapse) or of the end of the run.
    decision_time, final_length, final_velocity : float (properties)
        The end of the record: the time, length and tip velocity of the last snapshot, the
        state the run decided from (``decision_time`` is ``nan`` without a decision).
    status : Status
        EVENT when a state was decided, MAX_TIME when the budget ended, negative on failure.
    message : str
        Why the run ended, in words.
    residual : float
        Scaled residual of the steady equations at the last state (``max |rho_t| / eps`` and
        ``|dl/dt| / (eps l)``).
    rate : float
        Measured exponential convergence rate behind a static/motile decision (``nan``).
    error : float
        Estimated error of a decided static length (extrapolation in time) or motile
        velocity (extrapolation in time plus the spatial estimate of
        :func:`neurogel.axoplasm.timestep.spatial_error`); ``nan`` without a decision.
    mass_error : float
        ``|int rho dx - M0 - int eps int (1 - rho) dx dt| / M0`` at the end.
    stats : dict
        Work counters (steps, rejected, jacobians, factorizations, ...).
    """

    PHYSICAL = physical_kinds(lengths=("length", "final_length"),
                              velocities=("velocity", "final_velocity"),
                              times=("t_final", "decision_time"))

    problem: AxoplasmProblem
    options: SolverOptions
    state: State
    length: float
    velocity: float
    t_final: float
    status: Status
    message: str
    residual: float = math.nan
    rate: float = math.nan
    error: float = math.nan
    mass_error: float = math.nan
    stats: dict[str, int] = field(default_factory=dict)
    snapshots: Snapshots = field(default_factory=Snapshots, repr=False)

    @property
    def decided(self) -> bool:
        """Whether the run decided a state (collapse, static or motile)."""
        return self.state in (State.COLLAPSE, State.STATIC, State.MOTILE)

    def _last(self, key: str) -> float:
        values = self.snapshots.data.get(key, [])
        return float(values[-1]) if values else math.nan

    @property
    def final_length(self) -> float:
        """Length of the last snapshot: the state the run ended (decided) at."""
        return self._last("length")

    @property
    def final_velocity(self) -> float:
        """Tip velocity ``dl/dt`` of the last snapshot."""
        return self._last("velocity")

    @property
    def decision_time(self) -> float:
        """Time of the last snapshot of a decided run, the instant the state was decided
        from (``t_final`` but for a collapse, whose crossing is interpolated within the last
        step or extrapolated beyond it); ``nan`` without a decision."""
        times = self.snapshots.times
        return float(times[-1]) if self.decided and times else math.nan

    def summary(self) -> dict[str, Any]:
        """The final state, length, velocity, time and status as a plain mapping, with the
        end of the record (``decision_time``, ``final_length``, ``final_velocity``).

        A failed run reports its length, velocity and residuals as ``nan`` (``null`` in
        JSON): the values at the failure are not an answer.
        """
        failed = self.state is State.FAILED

        def answer(value: float) -> float:
            return math.nan if failed else value

        return {"state": str(self.state), "length": answer(self.length),
                "velocity": answer(self.velocity), "t_final": self.t_final,
                "decision_time": self.decision_time,
                "final_length": answer(self.final_length),
                "final_velocity": answer(self.final_velocity),
                "status": int(self.status), "message": self.message,
                "residual": answer(self.residual), "rate": answer(self.rate),
                "error": answer(self.error), "mass_error": answer(self.mass_error),
                **{f"stats_{k}": v for k, v in self.stats.items()}}

    def physical_values(self, scales: Any = None) -> dict[str, float]:
        """:meth:`~neurogel.results.PhysicalView.physical_values`, without the lengths and
        velocities of a failed run (as :meth:`summary`: the values at a failure are not an
        answer); its times stay."""
        out = super().physical_values(scales)
        if self.state is State.FAILED:
            for name in ("length", "final_length", "velocity", "final_velocity"):
                out = {k: v for k, v in out.items() if not k.startswith(f"{name}_")}
        return out

    def to_xarray(self, physical: bool = False) -> xr.Dataset:
        """Saved fields as a Dataset (dims ``time``, ``cell``, ``face``) with provenance.

        Positions ``x_cell(time, cell)`` and ``x_face(time, face)`` are 2-d coordinates (the
        mesh moves with ``l``).  Every variable has CF ``units`` and ``long_name``.  By
        default the values are dimensionless (units ``"1"``, the scale named in the
        ``long_name``); with ``physical=True`` they are in um, h, um/h and Pa, through the
        scales of the problem's physical parameters (Table I's with the same groups when the
        problem has none).  The global attributes hold the groups, the options and the
        summary; a dimensional one is written as ``<name>_dimensionless`` and, in physical
        units, ``<name>_<unit>`` too (``length_um``, ``decision_time_h``, ``rate_per_h``:
        :func:`neurogel.cf.unit_attributes`).  The record ends at ``decision_time`` (a
        decided run) with ``final_length`` there.
        """
        snap = self.snapshots
        data = {k: np.stack(v) if v else np.empty((0,)) for k, v in snap.data.items()}
        t = np.asarray(snap.times)
        fields = {"time": t, **{k: data.get(k, t * 0) for k in _SCALARS},
                  **{k: data[k] for k in _FACE_FIELDS + _CELL_FIELDS}}
        dims = {k: ("time",) for k in ("time", *_SCALARS)}
        dims.update({k: ("time", "face") for k in _FACE_FIELDS})
        dims.update({k: ("time", "cell") for k in _CELL_FIELDS})
        # the decided value: a static state's limit (the polished steady state) or a motile
        # state's converged velocity, which the saved fields approach but need not reach
        decided = {State.STATIC: ("decided_length", self.length),
                   State.MOTILE: ("decided_velocity", self.velocity)}.get(self.state)
        if decided is not None:
            name, value = decided
            fields[name], dims[name] = np.float64(value), ()
        scales = None
        if physical:
            from ..physical import Scales

            pp = self.problem.physical
            scales = pp.scales if pp is not None else Scales.at(self.problem.params)
        variables = {}
        for name, (kind, long_name) in _VARIABLES.items():
            if name not in fields:
                continue
            values, attrs = fields[name], {"long_name": long_name, "units": "1"}
            if kind is not None:
                if scales is not None:
                    values = scales.value(kind, values)
                    attrs["units"] = DISPLAY_UNITS[kind]
                else:
                    attrs["long_name"] = f"{long_name}, in units of {_SCALE_NAMES[kind]}"
            variables[name] = (dims[name], values, attrs)
        coords = {k: variables.pop(k) for k in ("time", "x_cell", "x_face")}
        ds = xr.Dataset(variables, coords=coords)
        ds.attrs = self._attributes(scales)
        return ds

    def _attributes(self, scales: Scales | None) -> dict[str, Any]:
        """Global attributes: provenance, the groups, the options and the summary, the
        dimensional ones named with their unit (:func:`neurogel.cf.unit_attributes`)."""
        summary, options = self.summary(), self.options.to_dict()
        dimensional: dict[str, tuple[str, Any]] = {
            "l0": ("length", self.problem.l0), "t_end": ("time", self.problem.t_end),
            **{f"option_{k}": (kind, options.pop(k)) for k, kind in _OPTION_KINDS.items()}}
        for name, kind in _SUMMARY_KINDS.items():
            value = summary.pop(name)
            if not (name in _IF_DECIDED and math.isnan(value)):
                dimensional[name] = (kind, value)
        error_kind = {State.STATIC: "length", State.MOTILE: "velocity"}.get(self.state)
        error = summary.pop("error")
        if error_kind is not None and not math.isnan(error):
            dimensional["error"] = (error_kind, error)
        coupling = self.problem.coupling
        return provenance(
            title="neurogel: time-dependent run of the axoplasm free-boundary problem",
            solver=f"neurogel.axoplasm.simulate (finite volumes + {self.options.method})",
            **{f"param_{k}": v for k, v in self.problem.params.to_dict().items()},
            coupling=coupling.name if coupling is not None else "none",
            **{f"option_{k}": v for k, v in options.items()},
            **{k: v for k, v in summary.items() if not isinstance(v, str)},
            state=str(self.state), message=self.message, decided=self.decided,
            **cf.unit_attributes(dimensional, scales),
        )


#: Kinds of the dimensional values of :meth:`SimulationResult.summary` (its ``error`` has
#: the kind of the decided value); those of ``_IF_DECIDED`` are written only when known.
_SUMMARY_KINDS = {"length": "length", "velocity": "velocity", "t_final": "time",
                  "decision_time": "time", "final_length": "length",
                  "final_velocity": "velocity", "rate": cf.RATE}
_IF_DECIDED = ("decision_time",)
#: Kinds of the dimensional solver options.
_OPTION_KINDS = {"monitor_interval": "time", "collapse_length": "length", "h0": "time",
                 "fixed_step": "time"}


#: Kind of scale (None: a pure number) and long name of every variable of a run.
_VARIABLES: dict[str, tuple[str | None, str]] = {
    "time": ("time", "time"),
    "x_cell": ("length", "position of the cell centres"),
    "x_face": ("length", "position of the cell faces"),
    "length": ("length", "neurite length l(t)"),
    "velocity": ("velocity", "tip velocity dl/dt"),
    "Q": (None, "tip load sigma(l)/E"),
    "mass": ("length", "microtubule mass int_0^l rho dx"),
    "source_integral": ("length", "polymerised mass int_0^t eps int_0^l (1 - rho) dx dt"),
    "rho": (None, "microtubule density rho / rho_bar"),
    "v": ("velocity", "cortical velocity"),
    "v_mu": ("velocity", "microtubule velocity"),
    "sigma": ("stress", "total stress"),
    "decided_length": ("length", "static length decided by the run"),
    "decided_velocity": ("velocity", "motile velocity decided by the run"),
}
#: The dimensionless scales of Eq. (15), as named in a long_name.
_SCALE_NAMES = {"time": "eta/E", "length": "sqrt(eta/zeta_mu)",
                "velocity": "E/sqrt(eta zeta_mu)", "stress": "E"}


def write_dataset(ds: xr.Dataset, path: str | Path) -> Path:
    """Write a run to ``.nc`` or ``.zarr`` in CF form (:func:`neurogel.cf.write_dataset`)."""
    return cf.write_dataset(ds, path)
