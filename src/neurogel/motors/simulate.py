"""Time-dependent solution of the three-field model (Eqs. Model_final, Model_final_BC,
Stefan_condition) on the moving domain, by the scheme of :mod:`.discretisation`.

Two time integrators share the semi-discretisation: ``"sdirk2"`` (:mod:`.stepper`, the
default, which keeps the microtubule and motor balances to round-off) and ``"bdf"``
(``scipy.integrate.solve_ivp``'s variable-order BDF with the same Jacobian), the baseline of
the benchmark and an independent check of the time integration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

from ..parameters import ParameterError
from ..results import MESSAGES, State, Status
from .dae import DAEForm
from .discretisation import DensityOutOfRange, Discretisation
from .names import METHODS
from .problem import MotorProblem
from .result import MotorResult
from .stepper import B_WEIGHTS, Stepper

__all__ = ["simulate", "METHODS"]

Array = NDArray[np.float64]



@dataclass
class _Recorder:
    disc: Discretisation
    t: list[float] = field(default_factory=list)
    u: list[Array] = field(default_factory=list)
    mt_source: list[float] = field(default_factory=list)
    motor_exchange: list[float] = field(default_factory=list)

    def record(self, t: float, u: Array, mt: float, mot: float) -> None:
        self.t.append(t)
        self.u.append(u.copy())
        self.mt_source.append(mt)
        self.motor_exchange.append(mot)

    def result(self, problem: MotorProblem, status: Status, message: str, state: State,
               stats: dict[str, int]) -> MotorResult:
        d = self.disc
        fs = [d.fields(u) for u in self.u]
        arr = lambda key: np.array([f[key] for f in fs], dtype=float)  # noqa: E731
        return MotorResult(
            problem=problem, status=status, message=message, state=state,
            t=np.array(self.t), length=arr("length"), ldot=arr("ldot"), y=d.centres,
            rho=arr("rho"), c=arr("c"), sigma=arr("sigma"), v=arr("v"),
            mt_mass=np.array([d.microtubule_mass(u) for u in self.u]),
            mt_source=np.array(self.mt_source),
            motor_mass=np.array([d.motor_mass(u) for u in self.u]),
            motor_exchange=np.array(self.motor_exchange), stats=stats)


def simulate(problem: MotorProblem, method: str = "sdirk2") -> MotorResult:
    """Integrate a :class:`MotorProblem` from its initial state to ``t_end`` or an event.

    Parameters
    ----------
    problem : MotorProblem
        Parameters, initial state, grid and tolerances.
    method : {"sdirk2", "bdf"}
        Time integrator (see the module docstring).

    Returns
    -------
    MotorResult
        Fields at ``problem.output_times`` (and at the final time when an event stopped the
        run), balances and status.  Numerical failure gives a negative status and a message.

    Notes
    -----
    Events: ``l < l_min`` (collapse), ``l > l_max`` (motile) and, when ``steady_tol > 0``,
    a steady state (static).  Without an event the run ends with ``Status.MAX_TIME``.

    Examples
    --------
    >>> from neurogel.parameters import Dimensionless
    >>> from neurogel.motors import MotorParameters
    >>> pb = MotorProblem(Dimensionless(eps=1.0, Q=0.05), MotorParameters(), l0=1.0,
    ...                   t_end=1.0, n_cells=16, t_eval=(0.0, 1.0))
    >>> r = simulate(pb)
    >>> r.success, r.mt_balance_error < 1e-13
    (True, True)
    """
    if method not in METHODS:
        raise ParameterError(f"parameter 'method' given {method!r}; valid methods are "
                             f"{list(METHODS)}")
    disc = Discretisation(problem.params, problem.motors, problem.n_cells)
    rho0, c0 = problem.initial_profiles()
    u0 = disc.pack(rho0, c0, problem.l0)
    if method == "bdf":
        return _run_bdf(problem, disc, u0)
    return _run_sdirk(problem, disc, u0)


def _event(problem: MotorProblem, u: Array, k: Array | None) -> State | None:
    length = u[-1]
    if length < problem.l_min:
        return State.COLLAPSE
    if length > problem.l_max:
        return State.MOTILE
    if problem.steady_tol > 0.0 and k is not None and \
            float(np.max(np.abs(k[:-1]))) / length < problem.steady_tol and \
            abs(k[-1]) < problem.steady_tol:
        return State.STATIC
    return None


def _run_sdirk(problem: MotorProblem, disc: Discretisation, u0: Array) -> MotorResult:
    dae = DAEForm(disc)
    dmask = dae.differential
    stepper = Stepper(dae.residual, dae.jacobian, dmask, rtol=problem.rtol, atol=problem.atol,
                      fixed_dt=problem.fixed_dt)
    rec = _Recorder(disc)
    outs = problem.output_times
    k_out = 0
    t, mt, mot = 0.0, 0.0, 0.0
    z = dae.from_state(u0)
    if outs[0] == 0.0:
        rec.record(t, u0, mt, mot)
        k_out = 1
    dt = problem.fixed_dt or min(1e-3, problem.t_end)
    status, state, message = Status.MAX_TIME, State.UNDECIDED, MESSAGES[Status.MAX_TIME]
    while t < problem.t_end * (1.0 - 1e-14):
        if stepper.stats.n_steps >= problem.max_steps:
            status, state = Status.MAX_ITERATIONS, State.FAILED
            message = f"{MESSAGES[status]} ({problem.max_steps} steps, t = {t:.6g})"
            break
        target = outs[k_out] if k_out < outs.size else problem.t_end
        h = min(dt, target - t)
        out = stepper.step(z, h)
        if out is None:
            stepper.stats.n_rejected += 1
            dt = 0.25 * h
            if problem.fixed_dt is not None or dt < stepper.dt_min * max(1.0, t):
                status, state = Status.STEP_UNDERFLOW, State.FAILED
                message = (f"{MESSAGES[status]} The Newton iteration failed at t = {t:.6g} "
                           "(a density left (0, inf) or the iteration diverged).")
                break
            continue
        z_new, y1, y2, err = out
        if err > 1.0:
            stepper.stats.n_rejected += 1
            dt = stepper.next_dt(h, err, accepted=False)
            continue
        try:
            rates = [dae.balance_rates(y) for y in (y1, y2)]
            k2 = dae.residual(z_new)[dmask] if problem.steady_tol > 0.0 else None
        except DensityOutOfRange:
            status, state = Status.DENSITY_OUT_OF_RANGE, State.FAILED
            message = f"{MESSAGES[status]} (t = {t + h:.6g})"
            break
        if not np.all(np.isfinite(z_new)):
            status, state = Status.NON_FINITE, State.FAILED
            message = f"{MESSAGES[status]} (t = {t + h:.6g})"
            break
        stepper.stats.n_steps += 1
        mt += h * sum(b * r[0] for b, r in zip(B_WEIGHTS, rates, strict=True))
        mot += h * sum(b * r[1] for b, r in zip(B_WEIGHTS, rates, strict=True))
        t += h
        z = z_new
        u = dae.to_state(z)
        landed = k_out < outs.size and math.isclose(t, outs[k_out], rel_tol=1e-13, abs_tol=0.0)
        if landed:
            t = float(outs[k_out])
            rec.record(t, u, mt, mot)
            k_out += 1
        event = _event(problem, u, k2)
        if event is not None:
            if not landed:
                rec.record(t, u, mt, mot)
            status, state = Status.EVENT, event
            message = f"{MESSAGES[status]} ({event} at t = {t:.6g}, l = {u[-1]:.6g})"
            break
        if h == dt or not landed:
            dt = stepper.next_dt(h, err, accepted=True)
    return rec.result(problem, status, message, state, stepper.stats.to_dict())


def _run_bdf(problem: MotorProblem, disc: Discretisation, u0: Array) -> MotorResult:
    def fun(_t: float, u: Array) -> Array:
        try:
            return disc.rhs(u)
        except DensityOutOfRange:
            return np.full_like(u, np.nan)

    def collapse(_t: float, u: Array) -> float:
        return u[-1] - problem.l_min

    def motile(_t: float, u: Array) -> float:
        return u[-1] - problem.l_max if math.isfinite(problem.l_max) else -1.0

    collapse.terminal = motile.terminal = True  # type: ignore[attr-defined]
    sol = solve_ivp(fun, (0.0, problem.t_end), u0, method="BDF", t_eval=problem.output_times,
                    jac=lambda _t, u: disc.jacobian(u), rtol=problem.rtol, atol=problem.atol,
                    events=(collapse, motile), first_step=problem.fixed_dt)
    rec = _Recorder(disc)
    times = list(sol.t)
    states = [sol.y[:, i] for i in range(sol.t.size)]
    if sol.status == 1:
        hit = 0 if sol.t_events[0].size else 1
        times.append(float(sol.t_events[hit][0]))
        states.append(sol.y_events[hit][0])
    rates = np.array([disc.balance_rates(u) for u in states]).reshape(-1, 2)
    cum = np.concatenate([np.zeros((1, 2)), np.cumsum(
        0.5 * np.diff(times)[:, None] * (rates[1:] + rates[:-1]), axis=0)])
    for t, u, (mt, mot) in zip(times, states, cum, strict=True):
        rec.record(t, u, mt, mot)
    stats = dict(n_rhs=int(sol.nfev), n_jac=int(sol.njev), n_lu=int(sol.nlu))
    if sol.status == 1:
        state = State.COLLAPSE if sol.t_events[0].size else State.MOTILE
        status = Status.EVENT
        message = f"{MESSAGES[status]} ({state} at t = {times[-1]:.6g})"
    elif sol.status == 0:
        status, state, message = Status.MAX_TIME, State.UNDECIDED, MESSAGES[Status.MAX_TIME]
    else:
        status, state = Status.CONVERGENCE_FAILURE, State.FAILED
        message = f"{MESSAGES[status]} ({sol.message})"
    return rec.result(problem, status, message, state, stats)
