"""Running a :class:`~neurogel.neurite.protocols.Protocol`: the coupled neurite segment by segment.

Each constant-parameter segment is one run of the axoplasm free-boundary problem (Eqs.
Model_final_sim_nd, Model_final_BC_sim_nd, Stefan_condition_nd) with the compiled stepper
of :func:`neurogel.axoplasm.simulate`: coupled to the growth cone (Eq. velocity_cone,
:func:`neurogel.neurite.dynamics.neurite_problem`) or, while towed, at the fixed load of the
towing force.  The state at the end of a segment starts the next one: its length is carried
in micrometres (the length scale ``sqrt(eta/zeta_mu)`` may change between segments) and its
density profile ``rho/rho_bar`` as a piecewise-linear function through the cell averages and
the tip value.

Within a segment (but not in the sub-intervals of a ramp, a transient by construction) the
run checks for a decided state (:mod:`neurogel.axoplasm.events`); once
a state is decided (static, motile, or a collapse predicted by extrapolation) the run goes
on to the segment's end without further checks, so that every saved value is computed, and
the ``state`` output carries the decision from its instant to the segment's end
(``undecided``, a transient, before it).  A neurite whose length falls below the collapse
length has collapsed and the protocol ends there.  The decided state of the last segment is
a prediction: the end of the run is compared with its steady state, settled or heading to it
(:mod:`neurogel.neurite.protocol_end`).

A numerical failure ends the protocol with the failing segment's status; what was computed
before stays in the result, and the message names the segment and the events before it.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pint
import xarray as xr
from numpy.typing import NDArray

from ..axoplasm import AxoplasmProblem, SimulationResult, SolverOptions, simulate
from ..axoplasm.problem import default_collapse_length
from ..axoplasm.timestep import default_length
from ..cf import state_flags
from ..limits import MAX_CELLS, MAX_SAVES, check_count, check_memory, simulation_bytes
from ..parameters import ParameterError
from ..results import MESSAGES, STATE_CODES, SolverResult, State, Status, provenance
from .dynamics import neurite_problem
from .protocol_end import SETTLE_TOL, EndState, end_state
from .protocols import Protocol, Segment, magnitude
from .whole import solve_neurite_full

__all__ = ["ProtocolResult", "run_protocol"]

Array = NDArray[np.float64]

#: Initial states of a protocol run.
STARTS = ("static", "fresh")


@dataclass
class _Trace:
    """Saved values, in physical units, in time order."""

    time_h: list[float] = field(default_factory=list)
    length_um: list[float] = field(default_factory=list)
    velocity_um_h: list[float] = field(default_factory=list)
    load: list[float] = field(default_factory=list)
    stress_Pa: list[float] = field(default_factory=list)
    force_pN: list[float] = field(default_factory=list)
    state: list[int] = field(default_factory=list)
    segment: list[int] = field(default_factory=list)

    def add(self, t_h: float, seg: Segment, k: int, length: float, velocity: float,
            load: float, state: State) -> None:
        s = seg.physical.scales
        self.time_h.append(t_h)
        self.length_um.append(length * s.length.magnitude)
        self.velocity_um_h.append(velocity * s.velocity.magnitude)
        self.load.append(load)
        self.stress_Pa.append(load * s.stress.magnitude)
        self.force_pN.append(s.force(load).magnitude)
        self.state.append(STATE_CODES[state])
        self.segment.append(k)


@dataclass(frozen=True)
class ProtocolResult(SolverResult):
    """Outcome of :func:`run_protocol`.

    ``dataset`` holds the saved trace (see :func:`run_protocol`); ``state`` is the state
    decided in the last segment (``undecided`` when none was), ``end`` whether the neurite
    has settled on it or is still heading to it (:class:`~.protocol_end.EndState`),
    ``status``/``message`` the outcome (``success`` is False when a segment failed
    numerically), ``t_final`` (h) the time the run reached, ``runs`` the solver results of
    the segments in order.
    """

    protocol: Protocol
    dataset: xr.Dataset
    state: State
    status: Status
    message: str
    t_final: float
    runs: tuple[SimulationResult, ...]
    end: EndState

    @property
    def steps(self) -> int:
        """Accepted time steps over all segments."""
        return sum(int(r.stats.get("steps", 0)) for r in self.runs)


def _density(fields: dict[str, Any], scale_um: float) -> tuple[float, Callable[[Array], Array]]:
    """Length (um) and density profile ``rho(x_um)`` of a saved state, with its tip value."""
    length_um = float(fields["length"]) * scale_um
    x = np.append(np.asarray(fields["x_cell"]) * scale_um, length_um)
    rho = np.append(np.asarray(fields["rho"]), fields["rho_tip"])
    return length_um, lambda x_um: np.interp(x_um, x, rho)


def _last_fields(res: SimulationResult) -> dict[str, Any]:
    data = res.snapshots.data
    p = res.problem.params
    Q = float(data["Q"][-1])
    return {"length": float(data["length"][-1]), "x_cell": data["x_cell"][-1],
            "rho": data["rho"][-1], "rho_tip": math.exp(p.Qmu - Q), "Q": Q,
            "velocity": float(data["velocity"][-1])}


def _problem(seg: Segment, length: float, rho0: Callable[[Array], Array] | None,
             t_end: float) -> AxoplasmProblem:
    if seg.towed:
        return AxoplasmProblem(seg.params, l0=length, t_end=t_end, rho0=rho0,
                               physical=seg.physical)
    prob = neurite_problem(seg.params, length, t_end)
    return prob.replace(rho0=rho0, physical=seg.physical)


def _static_start(seg: Segment) -> tuple[float, Callable[[Array], Array]]:
    """Length (um) and density of the static state of the first segment (steady route)."""
    from ..axoplasm.steady import solve_static

    p = seg.params
    if not seg.towed:
        full = solve_neurite_full(p)
        if full.state.state is not State.STATIC:
            raise ParameterError(
                f"start = 'static' needs a static neurite at the initial parameters; the full "
                f"route gives {full.state.state.value!r} ({full.message}); give an initial "
                "length instead")
        p = p.replace(Q=full.state.Q_tip)
    sol = solve_static(p)
    if not sol.success:
        raise ParameterError(
            f"start = 'static' needs a static state at the initial tip load Q = {p.Q:.6g}: "
            f"{sol.message}; give an initial length instead")
    scale = seg.physical.scales.length.magnitude
    x_um, rho = np.asarray(sol.x) * scale, np.asarray(sol.rho)
    return float(sol.length) * scale, lambda x: np.interp(x, x_um, rho)


def _check_size(protocol: Protocol, options: SolverOptions, every: float | None,
                save_every: Any, n_saves: int, save_times: Any) -> None:
    """Refuse, before any work, a run whose saves or cells exceed their ranges or the memory
    limit (:mod:`neurogel.limits`)."""
    check_count(options.n_cells, "n_cells", 8, MAX_CELLS)
    if save_times is not None:
        saves, given = int(np.size(getattr(save_times, "magnitude", save_times))), "save_times"
    elif every is None:
        saves, given = n_saves, f"n_saves {n_saves}"
    else:
        saves = protocol.duration / every + 1.0
        given = f"save_every {save_every!r} ({saves:.3g} saves over {protocol.duration:g} h)"
    if saves > MAX_SAVES:
        raise ParameterError(f"{given} is more than {MAX_SAVES} saves; save less often")
    saves += 2 * len(protocol.events) * (protocol.ramp_steps + 1)
    check_memory(simulation_bytes(options.n_cells, int(saves)),
                 f"n_cells {options.n_cells} with {given}")


def _save_grid(protocol: Protocol, save_every: float | None, n_saves: int,
               save_times: Any) -> Array:
    if save_times is not None:
        if not isinstance(save_times, pint.Quantity):
            raise ParameterError("save_times must be a time quantity array, e.g. "
                                 "Quantity([0, 1, 2], 'h')")
        try:
            grid = np.atleast_1d(np.asarray(save_times.to("h").magnitude, dtype=float))
        except pint.errors.DimensionalityError:
            raise ParameterError(f"save_times given units of {save_times.units}; expected "
                                 "units of h") from None
        if not (np.all(np.isfinite(grid)) and np.all(grid >= 0.0)
                and np.all(grid <= protocol.duration)):
            raise ParameterError(f"save_times must lie in [0 h, {protocol.duration:g} h]")
    elif save_every is None:
        grid = np.linspace(0.0, protocol.duration, n_saves)
    else:
        grid = np.append(np.arange(0.0, protocol.duration, save_every), protocol.duration)
    # rounded to 1e-9 h so that a grid time and an event instant that agree to round-off
    # are saved once
    return np.unique(np.round(np.concatenate([grid, protocol.event_times()]), 9))


def run_protocol(protocol: Protocol, options: SolverOptions | None = None, *,
                 start: str = "static", l0: Any = None, save_every: Any = None,
                 n_saves: int = 201, save_times: Any = None, decide: bool = True,
                 settle_tol: float = SETTLE_TOL, **overrides: Any) -> ProtocolResult:
    """Run the whole neurite through ``protocol``.

    Parameters
    ----------
    protocol : Protocol
        The schedule (validated when it was built).
    options : SolverOptions, optional
        Solver settings, keyword ``overrides`` on top (``n_cells=200`` ...); ``decide`` is
        managed per segment.
    start : str
        ``"static"``: the static state of the initial parameters (the steady full route,
        :func:`neurogel.neurite.whole.solve_neurite_full`, or the towed static state);
        ``"fresh"``: a uniform density ``rho = rho_bar`` on the length ``l0``.
    l0 : quantity or str, optional
        Initial length for ``start="fresh"`` (a length, e.g. ``"20 um"``); default the
        axoplasm's default length.
    save_every : quantity or str, optional
        Interval between saves (a time); default ``n_saves`` equally spaced times.  The
        instants of the events are always saved.
    save_times : quantity array, optional
        The save times themselves (e.g. ``Quantity(times, "h")``), instead of
        ``save_every``.
    decide : bool
        Decide the state in each segment (module docstring); ``False`` runs each segment in
        one piece without decisions (``state`` stays ``undecided`` unless the neurite
        collapses), which makes the trace a smooth function of the parameters (for fits).
    settle_tol : float
        Relative distance from the predicted steady state within which the neurite has
        settled at the end (:mod:`neurogel.neurite.protocol_end`).

    Returns
    -------
    ProtocolResult
        ``dataset`` over ``time`` (h): ``length`` (um), ``velocity`` (um/h), ``tip_load``
        (dimensionless), ``tip_stress`` (Pa), ``tip_force`` (pN), ``state`` (CF flags of
        :data:`STATE_CODES`), ``segment``; over ``event``: ``event_start``, ``event_end``
        (h) and ``event_label``.  At an event instant the values after the change are saved.
        Its attributes and ``end`` say whether the neurite settled on the state predicted in
        the last segment or is heading to it (``settled``, ``end_state``,
        ``predicted_state``, ``steady_length_um``, ``steady_velocity_um_per_h``,
        ``relative_distance``, ``settle_tolerance`` and the words, ``end``).

    Examples
    --------
    >>> from neurogel.neurite.protocols import Event
    >>> prot = Protocol("2 h", [Event.drug("nocodazole", 1.0, at="1 h")])
    >>> res = run_protocol(prot, n_cells=40, n_saves=3)
    >>> res.status.name, res.dataset.time.values.tolist()
    ('MAX_TIME', [0.0, 1.0, 2.0])
    """
    if not isinstance(protocol, Protocol):
        raise ParameterError(f"'protocol' must be a Protocol, got {type(protocol)!r}")
    options = options or SolverOptions()
    if overrides:
        options = SolverOptions(**{**options.__dict__, **overrides})
    if start not in STARTS:
        raise ParameterError(f"start given an invalid value: {start!r}; valid starts are "
                             f"{list(STARTS)}")
    every = None if save_every is None else magnitude("save_every", save_every, "h")
    if every is not None and not every > 0.0:
        raise ParameterError(f"save_every must be > 0 h, got {save_every!r}")
    if isinstance(n_saves, bool) or not isinstance(n_saves, int) or n_saves < 2:
        raise ParameterError(f"n_saves must be an integer >= 2, got {n_saves!r}")
    _check_size(protocol, options, every, save_every, n_saves, save_times)
    segments = protocol.segments()
    first = segments[0]
    if start == "static":
        if l0 is not None:
            raise ParameterError("l0 is the length of a fresh start; give start='fresh' too")
        length_um, rho0 = _static_start(first)
    else:
        scale = first.physical.scales.length.magnitude
        length_um = (default_length(first.params) * scale if l0 is None
                     else magnitude("l0", l0, "um"))
        if not length_um > 0.0:
            raise ParameterError(f"l0 must be > 0 um, got {l0!r}")
        rho0 = None
    if not 0.0 < settle_tol < 1.0:
        raise ParameterError(f"settle_tol must lie in (0, 1), got {settle_tol!r}")
    grid = _save_grid(protocol, every, n_saves, save_times)
    return _Runner(protocol, options, grid, bool(decide), settle_tol).run(length_um, rho0)


class _Runner:
    """The segment loop of one :func:`run_protocol` call."""

    def __init__(self, protocol: Protocol, options: SolverOptions, saves: Array,
                 decide: bool, settle_tol: float = SETTLE_TOL) -> None:
        self.protocol, self.options, self.saves, self.decide = protocol, options, saves, decide
        self.settle_tol = settle_tol
        self.trace = _Trace()
        self.runs: list[SimulationResult] = []

    def _local(self, seg: Segment, lo: float, last: bool) -> Array:
        """Save times of ``seg`` from ``lo`` (h), relative to ``lo``, in hours."""
        hi = seg.end
        keep = (self.saves >= lo) & ((self.saves < hi) | (last & (self.saves <= hi)))
        return self.saves[keep] - lo

    def _record(self, res: SimulationResult, seg: Segment, k: int, t0_h: float,
                wanted_h: Array, state: State) -> None:
        hours = seg.physical.scales.time.to("h").magnitude
        snap = res.snapshots
        times_h = np.asarray(snap.times) * hours
        for t_h in wanted_h:
            hit = np.flatnonzero(np.isclose(times_h, t_h, rtol=1e-12, atol=1e-9))
            if hit.size:
                i = int(hit[0])
                self.trace.add(t0_h + t_h, seg, k, float(snap.data["length"][i]),
                               float(snap.data["velocity"][i]), float(snap.data["Q"][i]),
                               state)

    def _run(self, seg: Segment, length_um: float, rho0: Callable[[Array], Array] | None,
             t0_h: float, decide: bool, last: bool) -> SimulationResult:
        s = seg.physical.scales
        hours, scale = s.time.to("h").magnitude, s.length.magnitude
        wanted = self._local(seg, t0_h, last)
        prob = _problem(seg, length_um / scale, None if rho0 is None else
                        (lambda x: rho0(x * scale)), (seg.end - t0_h) / hours)
        opts = SolverOptions(**{**self.options.__dict__, "decide": decide})
        save = np.minimum(wanted / hours, prob.t_end)
        return simulate(prob, opts, save_times=save), wanted

    def run(self, length_um: float, rho0: Callable[[Array], Array] | None) -> ProtocolResult:
        segments = self.protocol.segments()
        state, status, message = State.UNDECIDED, Status.MAX_TIME, MESSAGES[Status.MAX_TIME]
        t_h = 0.0
        decided: tuple[Segment, SimulationResult] | None = None
        for k, seg in enumerate(segments):
            last = k == len(segments) - 1
            decide = self.decide and not seg.in_ramp
            res, wanted = self._run(seg, length_um, rho0, seg.start, decide, last)
            self.runs.append(res)
            state = res.state if res.success else State.FAILED
            decided = (seg, res) if state in (State.STATIC, State.MOTILE) else None
            if not res.success:
                self._record(res, seg, k, seg.start, wanted, State.UNDECIDED)
                return self._failed(seg, k, res)
            hours = seg.physical.scales.time.to("h").magnitude
            t_dec = seg.start + res.t_final * hours
            self._record(res, seg, k, seg.start, wanted, State.UNDECIDED)
            fields = _last_fields(res)
            length_um, rho0 = _density(fields, seg.physical.scales.length.magnitude)
            if res.state is not State.UNDECIDED:
                collapse = (self.options.collapse_length
                            or default_collapse_length(res.problem))
                if res.state is State.COLLAPSE and fields["length"] <= collapse:
                    return self._collapsed(seg, k, t_dec, res)
                if t_dec < seg.end - 1e-12:
                    cont, wanted = self._run(seg, length_um, rho0, t_dec, False, last)
                    self.runs.append(cont)
                    self._record(cont, seg, k, t_dec, wanted[wanted > 1e-12], res.state)
                    if not cont.success:
                        return self._failed(seg, k, cont)
                    fields = _last_fields(cont)
                    length_um, rho0 = _density(fields, seg.physical.scales.length.magnitude)
                    if cont.state is State.COLLAPSE:
                        return self._collapsed(seg, k, seg.start + cont.t_final * hours, cont)
            t_h = seg.end
        end = self._end(state, decided)
        message = f"The protocol ran to {t_h:g} h and ended {end.describe()}."
        return self._result(state, status, message, t_h, end)

    def _end(self, state: State, decided: tuple[Segment, SimulationResult] | None
             ) -> EndState:
        """The end of the trace against the steady state predicted in the last segment."""
        tr = self.trace
        length, velocity = ((tr.length_um[-1], tr.velocity_um_h[-1]) if tr.time_h
                            else (math.nan, math.nan))
        if decided is None:
            return end_state(state, length, velocity, tolerance=self.settle_tol)
        seg, res = decided
        s = seg.physical.scales
        return end_state(state, length, velocity,
                         steady_length_um=res.length * s.length.magnitude,
                         steady_velocity_um_per_h=res.velocity * s.velocity.magnitude,
                         rate_per_h=res.rate / s.time.to("h").magnitude,
                         tolerance=self.settle_tol)

    def _where(self, seg: Segment, k: int) -> str:
        before = [e.label for e in self.protocol.events if e.start <= seg.start]
        after = f", after {'; '.join(before)}" if before else ""
        return f"segment {k + 1} ({seg.start:g} h to {seg.end:g} h{after})"

    def _failed(self, seg: Segment, k: int, res: SimulationResult) -> ProtocolResult:
        hours = seg.physical.scales.time.to("h").magnitude
        t_h = seg.start + res.t_final * hours
        message = (f"The run failed in {self._where(seg, k)} at t = {t_h:.6g} h: "
                   f"{res.message} The trace up to the failure is kept.")
        return self._result(State.FAILED, res.status, message, t_h,
                            self._end(State.FAILED, None))

    def _collapsed(self, seg: Segment, k: int, t_h: float, res: SimulationResult
                   ) -> ProtocolResult:
        self.trace.add(t_h, seg, k, 0.0, 0.0, _last_fields(res)["Q"], State.COLLAPSE)
        message = (f"The neurite collapsed in {self._where(seg, k)} at t = {t_h:.6g} h; the "
                   "protocol ends there.")
        return self._result(State.COLLAPSE, Status.EVENT, message, t_h,
                            self._end(State.COLLAPSE, None))

    def _result(self, state: State, status: Status, message: str, t_h: float,
                end: EndState) -> ProtocolResult:
        ds = _dataset(self.protocol, self.trace, state, status, message, t_h, self.options,
                      end)
        return ProtocolResult(self.protocol, ds, state, status, message, t_h,
                              tuple(self.runs), end)


def _dataset(protocol: Protocol, tr: _Trace, state: State, status: Status, message: str,
             t_h: float, options: SolverOptions, end: EndState) -> xr.Dataset:
    state_attrs = {"long_name": "state of the neurite (undecided: still changing)",
                   **state_flags()}
    ev = protocol.events
    ds = xr.Dataset(
        {"length": ("time", np.asarray(tr.length_um), {"units": "um",
                                                        "long_name": "neurite length l(t)"}),
         "velocity": ("time", np.asarray(tr.velocity_um_h),
                      {"units": "um/h", "long_name": "tip velocity dl/dt"}),
         "tip_load": ("time", np.asarray(tr.load),
                      {"units": "1", "long_name": "tip load Q (stress / E)"}),
         "tip_stress": ("time", np.asarray(tr.stress_Pa),
                        {"units": "Pa", "long_name": "tip stress Q E"}),
         "tip_force": ("time", np.asarray(tr.force_pN),
                       {"units": "pN", "long_name": "tip force Q E pi d^2/4"}),
         "state": ("time", np.asarray(tr.state, dtype=np.int8), state_attrs),
         "segment": ("time", np.asarray(tr.segment, dtype=np.int32),
                     {"units": "1", "long_name": "index of the constant-parameter segment"}),
         "event_start": ("event", np.array([e.start for e in ev], dtype=float),
                         {"units": "h", "long_name": "start of the change"}),
         "event_end": ("event", np.array([e.end for e in ev], dtype=float),
                       {"units": "h", "long_name": "end of the change (= start for a step)"}),
         "event_label": ("event", np.array([e.label for e in ev], dtype=str),
                         {"long_name": "the change"})},
        coords={"time": ("time", np.asarray(tr.time_h),
                         {"units": "h", "long_name": "time since the start of the protocol"})},
        attrs=provenance(
            title=f"neurogel protocol {protocol.name}".strip(), duration_h=protocol.duration,
            ramp_steps=protocol.ramp_steps, state=state.value, status=int(status),
            message=message, t_final_h=t_h,
            **{k: (np.int8(v) if isinstance(v, bool) else v)
               for k, v in end.to_dict().items()},
            **{f"option_{k}": (str(v) if isinstance(v, bool) else v)
               for k, v in options.to_dict().items()},
            **{f"base_{k}": v for k, v in protocol.base.to_dict().items()}))
    return ds
