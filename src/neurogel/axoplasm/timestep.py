"""Time-dependent solution of the axoplasm free-boundary problem and state classification.

:func:`simulate` integrates Eqs. Model_final_sim_nd, Model_final_BC_sim_nd and
Stefan_condition_nd in the scaled coordinate of Appendix B (Eqs. eq:evol:matter,
eq:evol:momentum, eq:BC:evol:0 - eq:BC:evol:1:sigma):

* space: mass-conserving finite volumes for ``rho_hat = l rho`` on a mesh graded towards the
  tip, the momentum balance for ``v`` on the dual cells, all solved together with ``l`` and
  ``dl/dt`` as one index-1 DAE (:mod:`neurogel.axoplasm.discretization`);
* time: an L-stable, stiffly accurate ESDIRK pair with an embedded error estimate
  (:mod:`neurogel.engine.tableaus`: third-order ``esdirk3`` by default, or TR-BDF2), one
  bordered banded LU of the Newton matrix per step size, Jacobian reuse; the whole step loop
  runs compiled (:mod:`neurogel.engine.compiled`) with the Python stepper of
  :mod:`neurogel.engine.stepper` as its reference; the step is limited by accuracy
  only, never by ``dt ~ dx^2``;
* the mesh is rebuilt for the current length (conservative, third-order remap that uses the
  known tip density, so a regrid barely moves ``V``) when ``l`` has changed by
  ``regrid_factor``, so the tip layers stay resolved while ``l`` grows or shrinks;
* the state is decided from measured convergence (:mod:`neurogel.axoplasm.events`), a static
  state as soon as the run is in the linear neighbourhood of a stable steady state, whose
  length it then reports (:mod:`neurogel.axoplasm.polish`); a motile state under a load
  that does not depend on ``l`` (fixed, or the growth cone's) as soon as the trend of ``V``
  points at the travelling wave of the scheme, whose
  velocity it then reports with a Richardson estimate of its spatial error
  (:mod:`neurogel.axoplasm.wave_polish`); otherwise a motile velocity is reported with its
  error, time extrapolation plus a Richardson estimate of the spatial error
  (:func:`spatial_error`);
* the local error and the Newton corrections are measured in a root-mean-square norm over
  the cells (:func:`neurogel.engine.stepper.rms_norm`).

Numerical failure (non-finite values, density leaving (0, inf), step-size underflow, too
many steps) ends the run with a negative status and a message, never with a state.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..analytic import static_eps0
from ..engine.compiled import CompiledStepper, engine_stepper
from ..engine.control import Monitor, minimum_step, regrid_window, run_loop
from ..engine.protocol import BorderedBandModel
from ..engine.stepper import (
    ADVANCE_COLLAPSE,
    FAILURE_STATUS,
    ReferenceStepper,
    interpolate_tip,
)
from ..engine.tableaus import TABLEAUS
from ..parameters import Dimensionless, ParameterError
from ..results import MESSAGES, State, Status
from .collocation import far_field_decay_rate
from .discretization import Discretization
from .events import Decision, StateMonitor
from .grid import Mesh, graded_mesh, uniform_mesh
from .output import SimulationResult, Snapshots
from .polish import H_GROWTH, polish_static, steady_newton
from .problem import AxoplasmProblem, SolverOptions, default_collapse_length, tip_layer
from .wave_polish import WavePolish, WavePolisher

__all__ = ["simulate", "classify_by_simulation", "ProgressInfo", "make_stepper",
           "first_step", "default_budget", "warm_up", "prepare", "COMPILE_SECONDS",
           "default_length", "default_start", "spatial_error"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class ProgressInfo:
    """What a progress callback receives at every state check."""

    t: float
    t_end: float
    length: float
    velocity: float
    steps: int


Stepper = ReferenceStepper | CompiledStepper
#: while the tip moves, a step spans at most this many check intervals
MOVING_CHECKS = 4
#: a static state longer than this many far-field decay lengths lies near Q_s, where its
#: length is most sensitive to the load: it is decided only once a steady solve on twice the
#: cells agrees with it to :data:`MESH_AGREEMENT` (relative)
LONG_STATIC = 1.0
MESH_AGREEMENT = 0.1
_GAUSS3 = np.polynomial.legendre.leggauss(3)


def make_stepper(disc: Discretization, options: SolverOptions) -> Stepper:
    """:func:`engine_stepper` with the settings of ``options``."""
    return engine_stepper(disc, options.rtol, options.atol, TABLEAUS[options.method],
                          options.compiled)


#: the first step changes the fastest differential unknown by at most this fraction of the
#: state's size (:func:`first_step`)
FIRST_CHANGE = 3e-3


def first_step(model: BorderedBandModel, z: Array, F: Array, rtol: float,
               atol: float) -> float:
    """First step: ``1e-4 min(1, 1/eps)``, and at most the time in which the fastest of the
    differential unknowns changes by ``FIRST_CHANGE`` of the state's size, both in the
    error weights ``w`` of ``(rtol, atol)``: ``FIRST_CHANGE rms(z / w) / max |F / w|``.

    An initial state incompatible with the tip conditions (``rho = 1`` against the tip
    density ``exp(Qmu - Q)``) starts a layer whose rates grow as ``N^3`` with the cells: the
    first steps then span nanoseconds of model time at ``N = 400``, and a fixed first step
    was rejected five to ten times before the controller found them.
    """
    weights = model.error_weights(z, rtol, atol)
    rows = model.differential & np.isfinite(weights)
    size = float(np.sqrt(np.mean(np.square(z[rows] / weights[rows]))))
    fastest = float(np.max(np.abs(F[rows] / weights[rows])))
    h = 1e-4 * min(1.0, 1.0 / model.p.eps)
    return min(h, FIRST_CHANGE * size / fastest) if fastest > 0.0 else h


def _make_mesh(options: SolverOptions, length: float, params: Dimensionless) -> Mesh:
    if options.uniform:
        return uniform_mesh(options.n_cells)
    return graded_mesh(options.n_cells, length, tip_layer(params))


def _initial_state(problem: AxoplasmProblem, options: SolverOptions
                   ) -> tuple[Discretization, Array]:
    p = problem.params
    mesh = _make_mesh(options, problem.l0, p)
    disc = Discretization(p, mesh, problem.coupling)
    # cell averages of rho0 by 3-point Gauss-Legendre quadrature on each cell
    nodes, weights = _GAUSS3
    lo, hi = mesh.faces[:-1], mesh.faces[1:]
    x = problem.l0 * (0.5 * (lo + hi)[:, None] + 0.5 * (hi - lo)[:, None] * nodes[None, :])
    rho = problem.initial_density(x.ravel()).reshape(x.shape) @ weights / 2.0
    z = disc.pack(problem.l0 * rho, np.zeros(mesh.n), problem.l0, 0.0, 0.0, p.Q)
    return disc, z


def _regrid(disc: Discretization, z: Array, options: SolverOptions) -> tuple[Discretization, Array]:
    return disc.remapped(z, _make_mesh(options, float(z[disc.il]), disc.p))


def steady_residual(disc: Discretization, z: Array) -> float:
    """``max(max |rho_t| / eps, |dl/dt| / (eps max(l, sqrt(w/a))))`` in the moving frame."""
    f = disc.rhs(z)
    length = z[disc.il]
    p = disc.p
    rho_t = np.max(np.abs(f[0:2 * disc.N:2])) / length
    return float(max(rho_t / p.eps,
                     abs(z[disc.iV]) / (p.eps * max(length, p.velocity_layer_width))))


def simulate(problem: AxoplasmProblem, options: SolverOptions | None = None, *,
             save_times: Array | None = None, n_saves: int = 101,
             saves_over_run: bool = False,
             progress: Callable[[ProgressInfo], None] | None = None,
             **option_overrides: Any) -> SimulationResult:
    """Integrate the free-boundary problem until a state is decided or ``t_end``.

    Parameters
    ----------
    problem : AxoplasmProblem
        Parameters, initial length and density, time budget, optional tip coupling.
    options : SolverOptions, optional
        Numerical settings; keyword overrides (``n_cells=400``, ...) are applied on top.
    save_times : array, optional
        Times at which the fields are kept; default ``n_saves`` equally spaced times in
        ``[0, t_end]``.  The final state is always kept.
    n_saves : int
        Number of default save times (>= 2).
    saves_over_run : bool
        Without ``save_times``: keep between ``n_saves`` and ``2 n_saves`` snapshots spread
        over the span the run actually covers (a decided run often stops long before
        ``t_end``): besides the default save times (where the steps end, as without this
        option, so the run is the same), the ends of the steps that pass a time of a grid of
        spacing ``dt``; whenever ``2 n_saves`` are kept, every other one is dropped and ``dt``
        doubles.  A decided run of fewer steps than ``n_saves`` is integrated a second time
        to the end of its record, saving at ``n_saves`` equal times.  The saves end at the
        decision (``SimulationResult.decision_time``), as the run does.
    progress : callable, optional
        Called with a :class:`ProgressInfo` at every state check (the library prints nothing).

    Returns
    -------
    SimulationResult
        ``state``, ``length``, ``velocity``, ``t_final``, ``status``, ``message``, ``stats``,
        and the saved fields through ``to_xarray()``.

    Examples
    --------
    >>> prob = AxoplasmProblem(Dimensionless(w=0.5, a=1.0, eps=1.0, Q=-0.5), l0=1.0, t_end=200.0)
    >>> res = simulate(prob, n_cells=16)
    >>> res.state.value, res.status.name
    ('collapse', 'EVENT')
    """
    if not isinstance(problem, AxoplasmProblem):
        raise ParameterError(f"'problem' must be an AxoplasmProblem, got {type(problem)!r}")
    options = options or SolverOptions()
    if option_overrides:
        options = SolverOptions(**{**options.__dict__, **option_overrides})
    if save_times is None:
        if isinstance(n_saves, bool) or int(n_saves) < 2:
            raise ParameterError(f"'n_saves' must be an integer >= 2, got {n_saves!r}")
        save_times = np.linspace(0.0, problem.t_end, int(n_saves))
        if saves_over_run:
            return _saved_over_run(problem, options, save_times, progress, int(n_saves))
    save_times = np.unique(np.asarray(save_times, dtype=float))
    if save_times.size and (save_times[0] < 0.0 or save_times[-1] > problem.t_end
                            or not np.all(np.isfinite(save_times))):
        raise ParameterError(f"'save_times' must lie in [0, t_end = {problem.t_end:g}]")
    return _Run(problem, options, save_times, progress).run()


def _saved_over_run(problem: AxoplasmProblem, options: SolverOptions, save_times: Array,
                    progress: Callable[[ProgressInfo], None] | None,
                    n_saves: int) -> SimulationResult:
    """:func:`simulate` with ``saves_over_run``: a decided run of fewer than ``n_saves`` steps
    (so fewer snapshots) is integrated again to the end of its record (the decision, or
    ``t_end``) without deciding, with ``n_saves`` equally spaced save times; its snapshots
    replace the first run's but for the last, and the first run's results (state, length,
    velocity, statistics) are kept.  The record ends at the decision with the state the
    first run decided from."""
    run = _Run(problem, options, save_times, progress, n_saves)
    result = run.run()
    times = result.snapshots.times
    span = times[-1] if times else 0.0
    if result.success and span > 0.0 and len(times) < n_saves:
        dense = _Run(problem.replace(t_end=span),
                     SolverOptions(**{**options.__dict__, "decide": False}),
                     np.linspace(0.0, span, n_saves), None).run()
        if dense.success:
            dense.snapshots.end_with(result.snapshots)
            result.snapshots = dense.snapshots
    return result


class _Run(Monitor):
    """One :func:`simulate` call: the engine's loop (:func:`neurogel.engine.control.run_loop`)
    with this run as its monitor (saves, collapse, state decisions and polishes, progress)."""

    def __init__(self, problem: AxoplasmProblem, options: SolverOptions, save_times: Array,
                 progress: Callable[[ProgressInfo], None] | None,
                 span_saves: int | None = None) -> None:
        self.problem, self.options, self.progress = problem, options, progress
        p = problem.params
        self.save_times = list(save_times)
        self.interval = options.monitor_interval or min(0.25 / p.eps, problem.t_end / 40.0)
        # saves over the run (simulate(saves_over_run=True)): a grid of spacing save_step,
        # sampled at step ends, thinned by two whenever 2 span_saves snapshots are kept
        self.span_saves = span_saves
        self.save_step = min(self.interval, problem.t_end / (span_saves or 1)) / 32.0
        self.next_span_save = math.inf
        self.collapse = options.collapse_length or default_collapse_length(problem)
        self.monitor = StateMonitor(p, options.static_tol, options.motile_tol, self.interval,
                                    self.collapse, problem.rest_load)
        self.snapshots = Snapshots()
        # the discretisation and steady state of a polished decision
        self.polished: tuple[Discretization, Array] | None = None
        self.polish_backoff, self.next_polish = 4, 5
        # the wave polish, the travelling wave of an accepted one and the backoff of refused
        # ones
        self.polisher = WavePolisher(
            lambda model: make_stepper(model, options),
            lambda n, length: _make_mesh(dataclasses.replace(options, n_cells=n), length,
                                         problem.params),
            options.rtol, options.atol)
        self.wave: WavePolish | None = None
        self.wave_backoff, self.next_wave = 4, 5

    def _polish_due(self, length: float) -> bool:
        """Whether to try :func:`~neurogel.axoplasm.polish.polish_static` at this check: the
        run decides, a static state is possible, the tip speed has decayed over the last four
        checks at a rate that leaves less than half of ``l`` to go, and the backoff (doubled
        after each refused polish) has passed."""
        mon = self.monitor
        if not (self.options.decide and self.options.polish and mon.static_possible):
            return False
        if len(mon.times) < self.next_polish or length <= 10.0 * self.collapse:
            return False                  # next_polish >= 5: four checks back exist
        v_now, v_before = mon.velocities[-1], mon.velocities[-5]
        if v_now == 0.0 or v_now * v_before <= 0.0 or abs(v_now) >= abs(v_before):
            return False
        rate = math.log(v_before / v_now) / (4.0 * self.interval)
        return abs(v_now) / rate <= 0.5 * length

    def _polish(self, stepper: Stepper, disc: Discretization) -> Decision | None:
        """A static decision by :func:`~neurogel.axoplasm.polish.polish_static`, or None
        (and a doubled backoff)."""
        out = polish_static(stepper, disc, stepper.z, stepper.F, stepper.h,
                            self.options.rtol, self.options.atol)
        z_star, remaining = out.z, out.remaining
        if z_star is not None and not self.options.uniform:
            # the steady state on the mesh graded for its own length, so the length does not
            # depend on the mesh the run happened to be on
            disc, z_fine = _regrid(disc, z_star, self.options)
            weights = disc.error_weights(z_fine, self.options.rtol, self.options.atol)
            found = steady_newton(make_stepper(disc, self.options), disc, z_fine,
                                  H_GROWTH / abs(out.smallest), weights)
            z_star, remaining = (None, math.nan) if found is None else found[:2]
        if z_star is None:
            self.polish_backoff *= 2
            self.next_polish = len(self.monitor.times) + self.polish_backoff
            return None
        self.polished = (disc, z_star)
        return Decision(State.STATIC, float(z_star[disc.il]), -out.smallest, remaining)

    def _refined_length(self, disc: Discretization, z: Array, rate: float) -> float:
        """The length of the steady state near ``z`` on a mesh of twice the cells graded for
        it (pseudo-transient Newton from ``z`` moved onto it); NaN when none is found."""
        fine = dataclasses.replace(self.options, n_cells=2 * self.options.n_cells)
        fine_disc, z_fine = _regrid(disc, z, fine)
        weights = fine_disc.error_weights(z_fine, fine.rtol, fine.atol)
        found = steady_newton(make_stepper(fine_disc, fine), fine_disc, z_fine,
                              H_GROWTH / max(abs(rate), 1e-300), weights)
        return math.nan if found is None else float(found[0][fine_disc.il])

    def _wave_due(self, disc: Discretization) -> tuple[float, float] | None:
        """The run's trend of ``V`` when a wave polish
        (:class:`~neurogel.axoplasm.wave_polish.WavePolisher`) is due at this check: the run
        decides and polishes, it is the axoplasm under a load that does not depend on ``l``
        (fixed, or an affine coupling in ``Q`` and ``V`` such as the growth cone's), its
        ``V`` has a trend (:meth:`StateMonitor.velocity_trend`) to a limit above the motile
        floor, and the backoff (doubled after each refused polish) has passed."""
        mon = self.monitor
        coupling = self.problem.coupling
        if not (self.options.decide and self.options.polish and type(disc) is Discretization
                and (coupling is None or (coupling.affine is not None
                                          and coupling.affine[3] == 0.0))
                and len(mon.times) >= self.next_wave):
            return None
        trend = mon.velocity_trend()
        return trend if trend is not None and trend[0] > mon.velocity_floor else None

    def _polish_wave(self, stepper: Stepper, disc: Discretization,
                     trend: tuple[float, float]) -> Decision | None:
        """A motile decision by :class:`~neurogel.axoplasm.wave_polish.WavePolisher`, or None
        (and a doubled backoff)."""
        out = self.polisher.polish(disc, stepper.z, trend, stepper.h)
        if not out.accepted:
            self.wave_backoff *= 2
            self.next_wave = len(self.monitor.times) + self.wave_backoff
            return None
        self.wave = out
        return Decision(State.MOTILE, out.velocity, trend[1], out.error)

    def _save(self, t: float, disc: Discretization, z: Array, final: bool = False) -> None:
        fields = disc.fields(z)
        fields["source_integral"] = z[disc.iS]
        self.snapshots.add(t, fields)
        if self.span_saves is not None and not final:
            if len(self.snapshots.times) >= 2 * self.span_saves:
                self.snapshots.keep_every_other()
                self.save_step *= 2.0
            self.next_span_save = (math.floor(t / self.save_step) + 1.0) * self.save_step

    def _finish(self, state: State, status: Status, message: str, t: float,
                disc: Discretization, z: Array, stepper: Stepper,
                t_state: float | None = None, **extra: float) -> SimulationResult:
        """The result reported at ``t`` (``t_final``) from the state ``z`` at ``t_state``
        (default ``t``; a collapse is reported at its crossing or extrapolated time while
        ``z`` is the state the run reached), which ends the record."""
        t_state = t if t_state is None else t_state
        if not self.snapshots.times or self.snapshots.times[-1] != t_state:
            if not disc.admissible(z):
                self._save(t_state, disc, z, final=True)
        ok = not disc.admissible(z)
        mass = float(np.dot(disc.h, z[0:2 * disc.N:2])) if ok else math.nan
        res = SimulationResult(
            problem=self.problem, options=self.options,
            state=state if status.success else State.FAILED,
            length=extra.get("length", float(z[disc.il])),
            velocity=(extra.get("velocity", float(z[disc.iV])) if status.success
                      else math.nan),  # a failed run has no velocity to report
            t_final=t, status=status, message=message,
            residual=(steady_residual(*self.polished) if self.polished is not None else
                      steady_residual(disc, z) if ok else math.nan),
            rate=extra.get("rate", math.nan), error=extra.get("error", math.nan),
            mass_error=abs(mass - self.mass0 - z[disc.iS]) / self.mass0 if ok else math.nan,
            stats=stepper.stats.to_dict(), snapshots=self.snapshots)
        return res

    def run(self) -> SimulationResult:
        problem, options = self.problem, self.options
        disc, z = _initial_state(problem, options)
        self.mass0 = float(np.dot(disc.h, z[0:2 * disc.N:2]))
        stepper = make_stepper(disc, options)
        z, ok = stepper.consistent(z)
        if not ok:
            status = FAILURE_STATUS.get(disc.admissible(z) or "newton",
                                        Status.CONVERGENCE_FAILURE)
            return self._finish(State.FAILED, status, f"{MESSAGES[status]} The initial "
                                "velocity field could not be solved for.", 0.0, disc, z,
                                stepper)
        F = np.where(disc.differential, disc.rhs(z), 0.0)
        h = (options.fixed_step or options.h0
             or first_step(disc, z, F, options.rtol, options.atol))
        h_min = minimum_step(problem.t_end, default_budget(problem.params))
        stepper.start(z, F, 0.0, h)
        self.next_check = self.interval
        self.monitor.add(0.0, float(z[disc.il]), float(z[disc.iV]))
        while self.save_times and self.save_times[0] <= 0.0:
            self.save_times.pop(0)
            self._save(0.0, disc, z)
        self.c_stages = TABLEAUS[options.method].c
        self.disc, self.stepper = disc, stepper
        return run_loop(stepper, disc, [self], t_end=problem.t_end, collapse=self.collapse,
                        h_min=h_min, max_steps=options.max_steps,
                        fixed_step=options.fixed_step, window=self._window,
                        regrid=self._regridded, fail=self._failed, end=self._ended)

    def bounds(self, stepper: Stepper) -> tuple[float, float, float]:
        """Steps end on the save times; the loop returns at the next state check and, with
        saves over the run, at the next time of the span grid (whose step end is saved).  A
        motile decision extrapolates V(t) from the samples, which then come from the
        interpolant of a few steps, not of one long step: while V is above the motile floor
        a step spans at most MOVING_CHECKS check intervals."""
        options = self.options
        moving = options.decide and float(stepper.z[self.disc.iV]) > self.monitor.velocity_floor
        h_max = MOVING_CHECKS * self.interval if moving else math.inf
        target = self.save_times[0] if self.save_times else math.inf
        return target, min(self.next_check, self.next_span_save), h_max

    def handle(self, code: int, stepper: Stepper, disc: Discretization
               ) -> SimulationResult | None:
        """A collapse, the saves, the state checks (with the polishes) and the progress
        after a return of the step loop; the result of a decision."""
        problem, options = self.problem, self.options
        t, z = stepper.t, stepper.z
        length = float(z[disc.il])
        if code == ADVANCE_COLLAPSE:
            l_old, t_old = stepper.l_old, stepper.t_old
            t_c = t_old + (l_old - self.collapse) / (l_old - length) * (t - t_old)
            return self._finish(
                State.COLLAPSE, Status.EVENT,
                f"{MESSAGES[Status.EVENT]} Collapse: l fell below {self.collapse:.3g} at "
                f"t = {t_c:.6g}.", t_c, disc, z, stepper, t_state=t, length=length)
        if self.save_times and t >= self.save_times[0]:
            self.save_times.pop(0)
            self._save(t, disc, z)
        elif t >= self.next_span_save:
            self._save(t, disc, z)
        decision, checked = None, self.next_check <= t
        while self.next_check <= t and decision is None:
            if options.decide:
                l_c, v_c = interpolate_tip(stepper.t_old, t - stepper.t_old, stepper.z_old,
                                           z, stepper.stage, self.c_stages, disc.il, disc.iV,
                                           self.next_check - stepper.t_old)
                decision = self.monitor.add(self.next_check, l_c, v_c)
            self.next_check += self.interval
        if decision is None and checked and self._polish_due(length):
            decision = self._polish(stepper, disc)
        trend = self._wave_due(disc) if decision is None and checked else None
        if trend is not None:
            decision = self._polish_wave(stepper, disc, trend)
        if checked and self.progress is not None:
            self.progress(ProgressInfo(t, problem.t_end, length, float(z[disc.iV]),
                                       stepper.stats.steps))
        if decision is not None and decision.state is State.COLLAPSE:
            return self._finish(
                State.COLLAPSE, Status.EVENT,
                f"{MESSAGES[Status.EVENT]} Collapse: l decays exponentially to 0 (rate "
                f"{decision.rate:.3g}); it reaches {self.collapse:.3g} at t = "
                f"{decision.value:.6g} (extrapolated).", decision.value, disc, z, stepper,
                t_state=t, rate=decision.rate)
        extra: dict[str, float] = {}
        if decision is not None:
            what = ("length" if decision.state is State.STATIC else "velocity")
            error, detail = decision.remaining, ""
            if self.polished is not None:
                steady_disc, z_star = self.polished
                extra["velocity"] = float(z_star[steady_disc.iV])
                detail = ": polished to the steady state it approaches"
            if decision.state is State.STATIC and \
                    decision.value * far_field_decay_rate(problem.params, 0.0) > LONG_STATIC:
                steady_disc, z_star = self.polished or (disc, z)
                fine = self._refined_length(steady_disc, z_star, decision.rate)
                gap = abs(fine - decision.value)
                if not gap <= MESH_AGREEMENT * decision.value:  # NaN included
                    found = f"{fine:.6g}" if math.isfinite(fine) else "no static state"
                    return self._finish(
                        State.UNDECIDED, Status.EVENT,
                        f"{MESSAGES[Status.EVENT]} Undecided: near Q_s the static state "
                        f"depends on the mesh (length {decision.value:.6g} on "
                        f"{options.n_cells} cells, {found} on {2 * options.n_cells}); "
                        "refine --n-cells, or ask the steady solvers (route full).",
                        t, disc, z, stepper)
                error += gap
                detail += f"; {gap:.3g} from the mesh ({2 * options.n_cells} cells)"
            if self.wave is not None:
                detail = (": polished to the travelling wave it approaches, error from "
                          "the mesh")
            elif decision.state is State.MOTILE:
                spatial = spatial_error(problem, options, disc, z, decision.value)
                error += spatial
                detail = (f": {decision.remaining:.3g} from the extrapolation in time, "
                          f"{spatial:.3g} from the mesh")
            return self._finish(
                decision.state, Status.EVENT,
                f"{MESSAGES[Status.EVENT]} {decision.state.value.capitalize()}: the "
                f"{what} converged to {decision.value:.10g} (rate {decision.rate:.3g},"
                f" estimated error {error:.3g}{detail}).", t, disc, z, stepper,
                error=error, **{what: decision.value, "rate": decision.rate}, **extra)
        return None

    def _window(self, disc: Discretization) -> tuple[float, float]:
        return regrid_window(disc.mesh.designed_for, self.options.regrid_factor,
                             self.options.uniform)

    def _regridded(self, disc: Discretization, z: Array
                   ) -> tuple[Discretization, SimulationResult | None]:
        """The run continued on a mesh for the current length (or its failure)."""
        disc, z = _regrid(disc, z, self.options)
        self.disc, stepper = disc, self.stepper
        if stepper.regrid(disc, z):
            return disc, None
        status = Status.CONVERGENCE_FAILURE
        return disc, self._finish(
            State.FAILED, status, f"{MESSAGES[status]} The velocity field could not be "
            f"solved for after the regrid at t = {stepper.t:.6g}.", stepper.t, disc,
            stepper.z, stepper)

    def _failed(self, status: Status, message: str) -> SimulationResult:
        stepper = self.stepper
        return self._finish(State.FAILED, status, message, stepper.t, self.disc, stepper.z,
                            stepper)

    def _ended(self) -> SimulationResult:
        stepper, problem = self.stepper, self.problem
        return self._finish(
            State.UNDECIDED, Status.MAX_TIME, f"{MESSAGES[Status.MAX_TIME]} No state was "
            f"decided by t_end = {problem.t_end:.6g}.", stepper.t, self.disc, stepper.z,
            stepper)


def spatial_error(problem: AxoplasmProblem, options: SolverOptions, disc: Discretization,
                  z: Array, velocity: float) -> float:
    """Estimated spatial error of a motile velocity decided at the state ``z``.

    Two short runs start from the current density (interpolated, with the tip value), on
    fresh meshes for the current length with ``N`` and ``N/2`` cells, over the relaxation
    time ``2 max(1/eps, 1)`` of the tip layers.  Their velocities ``V_N`` and ``V_{N/2}``
    give the Richardson estimate ``|V_{N/2} - V_N| / 2`` (the second-order scheme's errors
    fall by 3 - 4 per halving of the cells on the graded meshes, and ``/ 3`` fell short of
    them: at eps = 10, a = 1, w = 0.5 by 1.6 %); the
    difference ``|V_N - velocity|`` (the decided velocity comes from a mesh graded for an
    earlier length, and ``V`` still moves slightly over the window) is added.  ``nan`` when
    ``N < 16`` or a run fails.
    """
    p = problem.params
    if options.n_cells < 16:
        return math.nan
    fields = disc.fields(z)
    length = float(fields["length"])
    x = np.append(np.asarray(fields["x_cell"]), length)
    rho = np.append(np.asarray(fields["rho"]), math.exp(p.Qmu - float(z[disc.iQ])))

    def density(s: Array) -> Array:
        return np.interp(s, x, rho)

    start = AxoplasmProblem(p, l0=length, t_end=2.0 * max(1.0 / p.eps, 1.0), rho0=density,
                            coupling=problem.coupling)
    v = []
    for n in (options.n_cells, options.n_cells // 2):
        res = simulate(start, SolverOptions(**{**options.__dict__, "n_cells": n,
                                               "decide": False}), n_saves=2)
        if not res.success:
            return math.nan
        v.append(res.velocity)
    return abs(v[1] - v[0]) / 2.0 + abs(v[0] - velocity)


def warm_up() -> SimulationResult:
    """Compile the axoplasm's numba kernels and the engine's step loop (step loop,
    consistent solve, residuals, Jacobian, factorisation and solve, which the polish also
    uses) by a small static run.

    After a fresh install the first compilation takes about 10 s of CPU and its result is
    cached on disk; a program that will run time-dependent solves in several processes calls
    this once first, so that they load the cache instead of compiling in parallel (as
    ``neurogel reproduce`` does: :func:`neurogel.reproduce.pool.submit_figures`).  The step
    loop it compiles serves every model; another model's own kernels compile when it first
    runs.
    """
    p = Dimensionless(eps=1.0, a=0.1, w=0.1, Qc=0.3, Qmu=0.0, Q=0.012)
    return simulate(AxoplasmProblem(p, l0=1.0, t_end=200.0), n_cells=16, n_saves=2)


#: CPU seconds of the first compilation of :func:`prepare` (a 2-core machine, numba 0.68)
COMPILE_SECONDS = 10.0


def prepare(method: str = "esdirk3") -> None:
    """Compile (or load from numba's cache) what a compiled run of the axoplasm calls: its
    kernels (:mod:`neurogel.axoplasm.kernels`) and the engine's step loop for them, without
    running (see :func:`neurogel.engine.compiled.compile_notice` for saying so)."""
    p = Dimensionless(eps=1.0, a=0.1, w=0.1, Qc=0.3, Qmu=0.0, Q=0.012)
    options = SolverOptions(n_cells=16, method=method)
    disc, z = _initial_state(AxoplasmProblem(p, l0=1.0, t_end=1.0), options)
    disc.rhs(z)
    disc.admissible(z)
    stepper = make_stepper(disc, options)
    if isinstance(stepper, CompiledStepper):
        stepper.prepare()


def default_budget(p: Dimensionless) -> float:
    """Time budget ``2000 / min(eps, 1)``: thousands of turnover times ``1/eps`` (the slow
    static mode relaxes at a rate down to ~ 0.005 eps for short neurites) and at least
    2000 mechanical times."""
    return 2000.0 / min(p.eps, 1.0)


def default_length(p: Dimensionless) -> float:
    """Initial length: the density layer width, at least ten velocity layer widths."""
    return max(p.density_layer_width, 10.0 * p.velocity_layer_width)


def default_start(p: Dimensionless) -> tuple[float, Callable[[Array], Array] | None]:
    """``(l0, rho0)`` for a classification run: the eps -> 0 static state when it exists and
    is stable (``Qmu < Q < Qs0``, Eq. eq_integ_length), else ``rho = 1`` on
    :func:`default_length`.  Where that static state is unstable (``Qs0 < Q < Qmu``,
    :func:`neurogel.results.bistable`) it separates collapse from motion: the run starts at
    four times its length, at least, so that it decides the long neurite's state, the one
    :func:`neurogel.results.classify` gives."""
    s0 = static_eps0.static_length(p)
    if s0.success and p.Q > p.Qmu:
        return s0.length, lambda x: static_eps0.density(x, s0.length, p)
    if s0.success:
        return max(default_length(p), 4.0 * s0.length), None
    return default_length(p), None


def classify_by_simulation(p: Dimensionless, *, l0: float | None = None,
                           t_end: float | None = None, **options: Any) -> SimulationResult:
    """Decide the state of the axoplasm at ``p`` by a time-dependent run.

    The run starts from :func:`default_start` (or from ``rho = 1`` on ``l0`` when given) with
    the budget :func:`default_budget` unless ``t_end`` is given; the other keywords are
    :class:`SolverOptions` fields or :func:`simulate` keywords.

    Examples
    --------
    >>> res = classify_by_simulation(Dimensionless(w=0.5, a=1.0, eps=1.0, Q=0.0), n_cells=16)
    >>> res.state.value
    'collapse'
    """
    sim_kw = {k: options.pop(k) for k in ("save_times", "n_saves", "progress") if k in options}
    length, rho0 = (l0, None) if l0 is not None else default_start(p)
    problem = AxoplasmProblem(p, l0=length, t_end=t_end or default_budget(p), rho0=rho0)
    return simulate(problem, SolverOptions(**options), **sim_kw)
