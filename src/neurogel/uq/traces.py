"""Calibration of Table I parameters to time-lapse length traces, each under its protocol.

The traces (:class:`~neurogel.uq.trace_data.Trace`, read by
:func:`~neurogel.uq.trace_data.read_traces` from long or wide CSV files) hold times since
the start of their protocol (h), measured neurite lengths (um) and optionally their standard
deviations; without them every length shares one unknown standard deviation, estimated from
the residuals.  Each trace is run under its own :class:`~neurogel.neurite.protocols.Protocol`
(:func:`~neurogel.neurite.protocol_run.run_protocol`, decisions off so that the model is a
smooth function of the parameters) with the fitted parameters of a
:class:`~neurogel.uq.space.ParameterSpace` put into the protocol's base; the protocol's own
events still act on top.

:class:`TraceCalibration` has the interface of
:class:`~neurogel.uq.calibrate.CalibrationProblem`, so the least squares with uncertainties
(:func:`~neurogel.uq.calibrate.fit`) and the emcee posterior
(:func:`~neurogel.uq.calibrate.posterior`) are those of :mod:`neurogel.uq.calibrate`.  The
traces of one evaluation are the points of a sweep of :mod:`neurogel.sweep`, evaluated in
this process, on worker processes or on a Dask cluster (``workers``, ``scheduler``).
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import time
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from typing import Any, ClassVar

import numpy as np
import xarray as xr

from ..axoplasm import SolverOptions
from ..neurite.protocol_run import run_protocol
from ..neurite.protocols import Event, Protocol
from ..parameters import ParameterError
from ..physical import PhysicalParameters
from ..results import STATE_CODES, STATE_NAMES, State, Status
from ..sweep.grid import PointList, Region
from ..units import Quantity
from .calibrate import CalibrationProblem
from .space import ParameterSpace
from .trace_data import Trace

__all__ = ["TraceCalibration", "TraceRows", "TraceRuns", "initial_runs", "protocols_by_trace",
           "trace_curves"]

#: Residual (in standard deviations) given to an observation the model cannot predict
#: (a failed run) inside the optimiser; the fit reports such points as failures.
FAILED_RESIDUAL = 1e3


@dataclass(frozen=True)
class _Observations:
    """The measured lengths of all traces, concatenated, in the form fit/posterior read."""

    value: np.ndarray
    sigma: np.ndarray
    has_sigma: bool

    @property
    def size(self) -> int:
        return int(self.value.size)


def _payload(protocol: Protocol, base: PhysicalParameters, times: np.ndarray,
             options: SolverOptions, run: dict[str, Any]) -> str:
    """One trace's run as JSON text: ``protocol`` on the base ``base``, the save times (h),
    the solver options and the run keywords (text pickles fast to worker processes)."""
    return json.dumps({
        "duration": f"{protocol.duration!r} h", "events": [asdict(e) for e in protocol.events],
        "base": base.to_dict(), "ramp_steps": protocol.ramp_steps, "name": protocol.name,
        "initial_force": (None if protocol.initial_force is None
                          else f"{protocol.initial_force!r} pN"),
        "times": [float(t) for t in times], "options": options.__dict__, "run": run},
        sort_keys=True)


def _run_trace(payload: str) -> tuple[np.ndarray, State, Status]:
    """Predicted lengths (um) of one trace (NaN after a failure, 0 after a collapse), the
    state the run ended in and its status."""
    d = json.loads(payload)
    times = np.asarray(d.pop("times"), dtype=float)
    options, run = SolverOptions(**d.pop("options")), d.pop("run")
    protocol = Protocol(d.pop("duration"), [Event(**e) for e in d.pop("events")],
                        base=PhysicalParameters.from_dict(d.pop("base")), **d)
    res = run_protocol(protocol, options, save_times=Quantity(times, "h"), decide=False,
                       **run)
    ds = res.dataset
    out = np.full(times.size, math.nan)
    for i, t in enumerate(times):
        hit = np.flatnonzero(np.isclose(ds.time.values, t, rtol=0.0, atol=1e-9))
        if hit.size:
            out[i] = float(ds.length.values[hit[0]])
        elif res.success and res.state is State.COLLAPSE and t >= res.t_final:
            out[i] = 0.0
    return out, res.state, res.status


@dataclass(frozen=True, eq=False)
class TraceRows(PointList):
    """The rows of several traces as the points of a sweep (:mod:`neurogel.sweep`).

    Trace ``k`` holds the points ``k * rows`` to ``(k + 1) * rows - 1`` (shorter traces are
    padded), so that a block of ``rows`` points is one protocol run.
    """

    payloads: tuple[str, ...]
    rows: int
    start: int = 0

    dimension: ClassVar[str] = "row"

    @property
    def shape(self) -> tuple[int, ...]:
        """``(traces x rows,)``."""
        return (len(self.payloads) * self.rows,)

    def coords(self) -> dict[str, Any]:
        """The index of every row."""
        return {"row": ("row", np.arange(self.start, self.start + self.size))}

    def block(self, region: Region) -> TraceRows:
        """The traces of ``region`` (a whole number of traces)."""
        ((a, b),) = region
        return TraceRows(self.payloads[a // self.rows: b // self.rows], self.rows,
                         self.start + a)

    def to_dict(self) -> dict[str, Any]:
        """Canonical description for the store's fingerprint."""
        digest = hashlib.sha256("\n".join(self.payloads).encode()).hexdigest()
        return {"kind": "trace rows", "traces": len(self.payloads), "rows": self.rows,
                "payloads_sha256": digest}


@dataclass(frozen=True)
class TraceRuns:
    """Block evaluator of :class:`TraceRows`: one protocol run per trace of the block."""

    name: ClassVar[str] = "neurogel.uq.traces"
    variables: ClassVar[dict[str, tuple[str, Any, dict[str, Any]]]] = {
        "length": ("f8", math.nan, {"units": "um", "long_name": "predicted length"}),
        "state": ("i1", -1, {"long_name": "state the trace's run ended in",
                             "flag_meanings": " ".join(STATE_NAMES)}),
        "status": ("f8", math.nan, {"long_name": "status of the trace's run"}),
        "wall_time": ("f8", math.nan, {"units": "s", "long_name": "wall time of the row "
                                                                  "(its share of its run)"})}

    def settings(self) -> dict[str, Any]:
        """Nothing beyond the rows' payloads."""
        return {}

    def evaluate(self, block: TraceRows) -> dict[str, np.ndarray]:
        """Predicted lengths of every row of ``block``, padded with NaN."""
        out = {"length": np.full(block.size, math.nan),
               "state": np.zeros(block.size, dtype=np.int8),
               "status": np.zeros(block.size), "wall_time": np.zeros(block.size)}
        for k, payload in enumerate(block.payloads):
            t0 = time.perf_counter()
            lengths, state, status = _run_trace(payload)
            rows = slice(k * block.rows, (k + 1) * block.rows)
            out["length"][k * block.rows: k * block.rows + lengths.size] = lengths
            out["state"][rows] = STATE_CODES[state]
            out["status"][rows] = int(status)
            out["wall_time"][rows] = (time.perf_counter() - t0) / block.rows
        return out


class TraceCalibration:
    """Fitted parameters (a parameter space), traces and their protocols.

    Parameters
    ----------
    space : ParameterSpace
        The fitted Table I parameters, their bounds and priors (uniform or log-uniform).
    traces : mapping of str to Trace
        The measurements, by trace name.
    protocols : mapping of str to Protocol
        The protocol of each trace (same names); a trace's times must lie in its run.
    options : SolverOptions, optional
        Solver settings of the runs (default ``n_cells=64, rtol=1e-8``: a tight tolerance
        keeps the finite-difference Jacobian of the fit clean).
    run : dict, optional
        Keywords of :func:`~neurogel.neurite.protocol_run.run_protocol` (``start``, ``l0``)
        for every trace.
    runs : mapping of str to dict, optional
        Keywords of single traces, by name, on top of ``run`` (e.g. :func:`initial_runs`:
        each trace from its own first length).
    workers, scheduler :
        Where the traces of an evaluation run (see below).

    Every evaluation is a sweep of :func:`neurogel.sweep.run_sweep` over the traces
    (:class:`TraceRows`, one block per trace, a store in memory): in this process
    (``workers=1``), on local worker processes, or on a Dask cluster (``scheduler``: an
    address, or ``"local"`` for a LocalCluster of ``workers``).
    """

    route = "traces"

    def __init__(self, space: ParameterSpace, traces: Mapping[str, Trace],
                 protocols: Mapping[str, Protocol], options: SolverOptions | None = None,
                 run: dict[str, Any] | None = None, workers: int = 1,
                 scheduler: str | None = None,
                 runs: Mapping[str, dict[str, Any]] | None = None) -> None:
        if not isinstance(space, ParameterSpace):
            raise ParameterError(f"space must be a ParameterSpace, got {type(space)!r}")
        names = list(traces)
        if not names:
            raise ParameterError("a trace calibration needs at least one trace")
        missing = [n for n in names if n not in protocols]
        extra = [n for n in protocols if n not in traces]
        if missing or extra:
            raise ParameterError(f"every trace needs its protocol and every protocol a trace: "
                                 f"traces without protocol {missing}, protocols without "
                                 f"trace {extra}")
        for n in names:
            if traces[n].time_h[-1] > protocols[n].duration:
                raise ParameterError(f"trace {n!r} has times up to {traces[n].time_h[-1]:g} h, "
                                     f"after the end of its protocol "
                                     f"({protocols[n].duration:g} h)")
        sigmas = [traces[n].sigma_um is not None for n in names]
        if any(sigmas) and not all(sigmas):
            raise ParameterError("give sigma_um for every trace or for none")
        self.space, self.names = space, tuple(names)
        self.traces, self.protocols = dict(traces), dict(protocols)
        self.options = options or SolverOptions(n_cells=64, rtol=1e-8, atol=1e-10)
        self.run = dict(run or {})
        stray = sorted(set(runs or {}) - set(names))
        if stray:
            raise ParameterError(f"run keywords given for unknown trace(s) {stray}")
        self.runs = {n: {**self.run, **(runs or {}).get(n, {})} for n in names}
        self.workers, self.scheduler = int(workers), scheduler
        value = np.concatenate([traces[n].length_um for n in names])
        has_sigma = all(sigmas)
        sigma = (np.concatenate([traces[n].sigma_um for n in names]) if has_sigma
                 else np.ones_like(value))
        self.observations = _Observations(value, sigma, has_sigma)
        if not has_sigma and value.size <= space.dimension:
            raise ParameterError(f"{value.size} lengths without sigma cannot fit "
                                 f"{space.dimension} parameter(s) and estimate the noise")
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ParameterError(f"workers must be an integer >= 1, got {workers!r}")

    def base_at(self, x: np.ndarray, name: str) -> PhysicalParameters:
        """The base of trace ``name``'s protocol with the fitted values ``x`` put in.

        The space's rules apply (``zeta_mu`` follows ``zeta_c`` when tied).
        """
        point = self.space.point([float(v) for v in x])
        changed = {n for n in PhysicalParameters.names()
                   if getattr(point, n) != getattr(self.space.base, n)} | set(self.space.names)
        return self.protocols[name].base.replace(**{n: getattr(point, n) for n in changed})

    def curves(self, x: np.ndarray, times: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
        """Predicted lengths (um) of each trace at ``times[name]`` (h) for the values ``x``."""
        from ..sweep import run_sweep

        grids = [np.asarray(times[n], dtype=float) for n in self.names]
        rows = max(t.size for t in grids)
        grid = TraceRows(tuple(_payload(self.protocols[n], self.base_at(x, n), t,
                                        self.options, self.runs[n])
                               for n, t in zip(self.names, grids, strict=True)), rows)
        where = ({"dask_workers": self.workers} if self.scheduler == "local"
                 else {"scheduler": self.scheduler})
        summary = run_sweep(grid, TraceRuns(), None, workers=self.workers, chunks=(rows,),
                            **where)
        assert summary.store is not None  # run_sweep always returns the store it wrote
        values = np.asarray(summary.store.open_dataset(lazy=False)["length"].values)
        values = values.reshape(len(self.names), rows)
        return {n: values[k, :t.size] for k, (n, t) in enumerate(zip(self.names, grids,
                                                                       strict=True))}

    def predict(self, x: np.ndarray) -> np.ndarray:
        """Predicted lengths at the measured times, concatenated in trace order."""
        curves = self.curves(x, {n: self.traces[n].time_h for n in self.names})
        return np.concatenate([curves[n] for n in self.names])

    def predict_unit(self, u: np.ndarray) -> np.ndarray:
        """Predictions at the unit-cube point ``u``."""
        return self.predict(self.space.from_unit(np.asarray(u, dtype=float)[None, :])[0])

    def _raw(self, u: np.ndarray) -> np.ndarray:
        obs = self.observations
        return (self.predict_unit(u) - obs.value) / obs.sigma

    def residuals(self, u: np.ndarray) -> np.ndarray:
        """Normalised residuals; a point the model cannot predict gets ``FAILED_RESIDUAL``."""
        r = self._raw(u)
        return np.where(np.isfinite(r), r, FAILED_RESIDUAL)

    def chi2(self, u: np.ndarray) -> float:
        """Sum of squared residuals; ``inf`` where a run failed."""
        r = self._raw(u)
        return float(r @ r) if np.all(np.isfinite(r)) else math.inf

    def dx_du(self, u: np.ndarray) -> np.ndarray:
        """Derivative of each physical parameter with respect to its unit coordinate."""
        return CalibrationProblem.dx_du(self, u)  # type: ignore[arg-type]


def initial_runs(traces: Mapping[str, Trace], l0_um: float | None = None
                 ) -> dict[str, dict[str, Any]]:
    """Run keywords that start each trace from a fresh neurite (uniform density, Sec. III):
    of length ``l0_um`` (um, every trace), or else of the trace's own first measured length,
    put at the start of its protocol (t = 0, also when the first measurement comes later).

    Examples
    --------
    >>> initial_runs({"a": Trace("a", [0.0, 1.0], [2.5, 2.7])})
    {'a': {'start': 'fresh', 'l0': '2.5 um'}}
    """
    return {n: {"start": "fresh",
                "l0": f"{float(tr.length_um[0]) if l0_um is None else float(l0_um)!r} um"}
            for n, tr in traces.items()}


def protocols_by_trace(traces: Mapping[str, Trace], protocols: Mapping[str, Protocol]
                       ) -> dict[str, Protocol]:
    """The protocol of every trace: that of its condition (:attr:`Trace.condition`).

    Raises
    ------
    ParameterError
        A condition without protocol, or a protocol whose condition has no trace.
    """
    conditions = list(dict.fromkeys(tr.condition for tr in traces.values()))
    missing = [c for c in conditions if c not in protocols]
    extra = [c for c in protocols if c not in conditions]
    if missing or extra:
        raise ParameterError(f"every condition needs its protocol and every protocol a trace: "
                             f"conditions without protocol {missing}, protocols without trace "
                             f"{extra}; the conditions of the traces are {conditions}")
    return {n: protocols[tr.condition] for n, tr in traces.items()}


def trace_curves(calibration: TraceCalibration, values: np.ndarray,
                 samples: np.ndarray | None = None, n_times: int = 61,
                 level: float = 0.95) -> xr.Dataset:
    """The fitted runs on a fine time grid, with a band from posterior samples.

    Parameters
    ----------
    calibration : TraceCalibration
        The problem.
    values : array
        Fitted values (physical units, order of ``calibration.space.names``).
    samples : array (n, d), optional
        Posterior draws; each is run and the band is their central ``level`` interval.
    n_times : int
        Points of the time grid of each trace (0 to the protocol's end).

    Returns
    -------
    xarray.Dataset
        Per trace, under its key ``<k>`` (its name with every character other than a
        letter, digit or underscore made ``_``, and ``_<index>`` added where two names would
        meet; attribute ``traces``, the names in ``trace_names`` and the conditions in
        ``conditions``), over ``time_<k>`` (h): ``fit_<k>``, and with samples ``low_<k>``
        and ``high_<k>`` (um); the data as ``data_<k>`` over ``obs_<k>``.
    """
    keys = _variable_keys(calibration.names)
    grids = {n: np.linspace(0.0, calibration.protocols[n].duration, n_times)
             for n in calibration.names}
    best = calibration.curves(values, grids)
    draws = ([calibration.curves(x, grids) for x in samples] if samples is not None else [])
    data: dict[str, Any] = {}
    coords: dict[str, Any] = {}
    lo_q, hi_q = 0.5 - level / 2.0, 0.5 + level / 2.0
    for n in calibration.names:
        k = keys[n]
        tdim, odim = f"time_{k}", f"obs_{k}"
        coords[tdim] = (tdim, grids[n], {"units": "h", "long_name": f"time of trace {n}"})
        data[f"fit_{k}"] = (tdim, best[n], {"units": "um", "long_name": "fitted length",
                                            "trace": n})
        if draws:
            stack = np.array([d[n] for d in draws])
            data[f"low_{k}"] = (tdim, np.nanquantile(stack, lo_q, axis=0),
                                {"units": "um", "long_name": f"{lo_q:.3g} posterior quantile"})
            data[f"high_{k}"] = (tdim, np.nanquantile(stack, hi_q, axis=0),
                                 {"units": "um", "long_name": f"{hi_q:.3g} posterior quantile"})
        tr = calibration.traces[n]
        coords[odim] = (odim, tr.time_h, {"units": "h"})
        data[f"data_{k}"] = (odim, tr.length_um, {"units": "um", "long_name": "measured",
                                                  "trace": n})
        if tr.sigma_um is not None:
            data[f"sigma_{k}"] = (odim, tr.sigma_um, {"units": "um"})
    return xr.Dataset(data, coords=coords, attrs={
        "traces": [keys[n] for n in calibration.names], "trace_names": list(calibration.names),
        "conditions": [calibration.traces[n].condition for n in calibration.names],
        "level": level})


def _variable_keys(names: tuple[str, ...]) -> dict[str, str]:
    """A netCDF-safe key per trace name (:func:`trace_curves`).

    Examples
    --------
    >>> _variable_keys(("control/cell A", "control_cell_A", "b"))
    {'control/cell A': 'control_cell_A', 'control_cell_A': 'control_cell_A_1', 'b': 'b'}
    """
    out: dict[str, str] = {}
    for i, n in enumerate(names):
        key = re.sub(r"\W", "_", n, flags=re.ASCII)
        out[n] = key if key not in out.values() else f"{key}_{i}"
    return out
