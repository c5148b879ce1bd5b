"""Results of a time-dependent run: saved snapshots and the xarray Dataset built from them.

Only the states at the chosen save times are kept (never every step), so the memory of a
run is bounded by ``len(save_times) * (4 N + 8)`` numbers.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..results import SolverResult, State, Status, physical_kinds, provenance
from .problem import AxoplasmProblem, SolverOptions

__all__ = ["SimulationResult", "Snapshots", "write_dataset"]

_FACE_FIELDS = ("x_face", "v", "v_mu", "sigma")
_CELL_FIELDS = ("x_cell", "rho")
_SCALARS = ("length", "velocity", "Q", "mass", "source_integral")


@dataclass
class Snapshots:
    """Fields at the save times (lists of arrays of fixed sizes ``N`` and ``N + 1``)."""

    times: list[float] = field(default_factory=list)
    data: dict[str, list[Any]] = field(default_factory=dict)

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

    PHYSICAL = physical_kinds(lengths=("length",), velocities=("velocity",), times=("t_final",))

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

    def summary(self) -> dict[str, Any]:
        """The final state, length, velocity, time and status as a plain mapping.

        A failed run reports its length, velocity and residuals as ``nan`` (``null`` in
        JSON): the values at the failure are not an answer.
        """
        failed = self.state is State.FAILED

        def answer(value: float) -> float:
            return math.nan if failed else value

        return {"state": str(self.state), "length": answer(self.length),
                "velocity": answer(self.velocity), "t_final": self.t_final,
                "status": int(self.status), "message": self.message,
                "residual": answer(self.residual), "rate": answer(self.rate),
                "error": answer(self.error), "mass_error": answer(self.mass_error),
                **{f"stats_{k}": v for k, v in self.stats.items()}}

    def to_xarray(self) -> xr.Dataset:
        """Saved fields as a Dataset (dims ``time``, ``cell``, ``face``) with provenance.

        Positions ``x_cell(time, cell)`` and ``x_face(time, face)`` are 2-d coordinates (the
        mesh moves with ``l``).  When the problem came from physical parameters, ``time_s``,
        ``length_um``, ``velocity_um_per_h`` and ``sigma_Pa`` are added.
        """
        snap = self.snapshots
        data = {k: np.stack(v) if v else np.empty((0,)) for k, v in snap.data.items()}
        t = np.asarray(snap.times)
        dims_cell, dims_face = ("time", "cell"), ("time", "face")
        ds = xr.Dataset(
            {"length": ("time", data.get("length", t * 0), {"long_name": "l(t)"}),
             "velocity": ("time", data.get("velocity", t * 0), {"long_name": "dl/dt"}),
             "Q": ("time", data.get("Q", t * 0), {"long_name": "tip load"}),
             "mass": ("time", data.get("mass", t * 0), {"long_name": "int_0^l rho dx"}),
             "source_integral": ("time", data.get("source_integral", t * 0),
                                 {"long_name": "int_0^t eps int_0^l (1 - rho) dx dt"}),
             "rho": (dims_cell, data["rho"], {"long_name": "microtubule density"}),
             "v": (dims_face, data["v"], {"long_name": "cortical velocity"}),
             "v_mu": (dims_face, data["v_mu"], {"long_name": "microtubule velocity"}),
             "sigma": (dims_face, data["sigma"], {"long_name": "total stress"})},
            coords={"time": ("time", t, {"units": "eta/E"}),
                    "x_cell": (dims_cell, data["x_cell"], {"units": "sqrt(eta/zeta_mu)"}),
                    "x_face": (dims_face, data["x_face"], {"units": "sqrt(eta/zeta_mu)"})},
        )
        if self.problem.physical is not None:
            s = self.problem.physical.scales
            ds["time_s"] = ("time", t * s.time.magnitude, {"units": "s"})
            ds["length_um"] = ("time", ds["length"].values * s.length.magnitude, {"units": "um"})
            ds["velocity_um_per_h"] = ("time", ds["velocity"].values * s.velocity.magnitude,
                                       {"units": "um/h"})
            ds["sigma_Pa"] = (dims_face, ds["sigma"].values * s.stress.magnitude,
                              {"units": "Pa"})
        coupling = self.problem.coupling
        ds.attrs = provenance(
            solver=f"neurogel.axoplasm.simulate (finite volumes + {self.options.method})",
            **{f"param_{k}": v for k, v in self.problem.params.to_dict().items()},
            l0=self.problem.l0, t_end=self.problem.t_end,
            coupling=coupling.name if coupling is not None else "none",
            **{f"option_{k}": v for k, v in self.options.to_dict().items()},
            **{k: v for k, v in self.summary().items() if not isinstance(v, str)},
            state=str(self.state), message=self.message,
        )
        ds.attrs = {k: (str(v) if isinstance(v, bool) else v) for k, v in ds.attrs.items()}
        return ds


def write_dataset(ds: xr.Dataset, path: str | Path) -> Path:
    """Write to netCDF (``.nc``, h5netcdf engine) or zarr (``.zarr``), chosen by suffix.

    A zarr store gets consolidated metadata, so that ``xarray.open_zarr(path)`` reads it
    without a fallback warning; zarr's notice that consolidated metadata is not yet part of
    its format 3 specification is silenced here, where it would only be noise.
    """
    path = Path(path)
    if path.suffix == ".nc":
        ds.to_netcdf(path, engine="h5netcdf")
    elif path.suffix == ".zarr":
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="Consolidated metadata is currently not")
            ds.to_zarr(path, mode="w", consolidated=True)
    else:
        raise ValueError(f"output file {str(path)!r} must end in .nc or .zarr")
    return path

