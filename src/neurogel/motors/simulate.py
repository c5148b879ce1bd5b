"""Time-dependent solution of the three-field model (Eqs. Model_final, Model_final_BC,
Stefan_condition) on the moving domain, a model of the engine (:mod:`neurogel.engine`).

The model is :class:`.discretization.MotorDiscretization` (the axoplasm plus the motor field,
with its own compiled kernels, :mod:`neurogel.motors.kernels`) or, with homogeneous motors
(``c = c_bar``), the axoplasm's own
:class:`~neurogel.axoplasm.discretization.Discretization`: the same uniform mesh
(:func:`neurogel.axoplasm.grid.uniform_mesh`), the same stiffly accurate ESDIRK tableaus
(:mod:`neurogel.engine.tableaus`), step control, Newton iterations and bordered banded LU
(:mod:`neurogel.engine.stepper`, compiled from the model's kernels by
:mod:`neurogel.engine.compiled`, chosen by :func:`neurogel.engine.compiled.engine_stepper`),
driven by the engine's loop (:func:`neurogel.engine.control.run_loop`) with this run as its
monitor.  The microtubule and motor balances are linear invariants of the scheme (the
integrals ``S`` and ``M`` of the model), so they hold to round-off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..axoplasm.discretization import Discretization
from ..axoplasm.grid import Mesh, graded_mesh, uniform_mesh
from ..axoplasm.problem import METHODS, tip_layer
from ..axoplasm.timestep import default_budget, first_step
from ..engine.compiled import CompiledStepper, engine_stepper
from ..engine.control import Monitor, minimum_step, regrid_window, run_loop
from ..engine.protocol import BorderedBandModel
from ..engine.stepper import ADVANCE_COLLAPSE, FAILURE_STATUS, ReferenceStepper
from ..engine.tableaus import TABLEAUS
from ..parameters import Dimensionless, ParameterError
from ..results import MESSAGES, State, Status
from .discretization import MotorDiscretization
from .parameters import MotorParameters
from .problem import MotorProblem
from .result import MotorResult

__all__ = ["simulate", "METHODS", "motor_mesh", "motor_model", "initial_state",
           "cell_fields", "prepare", "COMPILE_SECONDS"]

Array = NDArray[np.float64]
Stepper = CompiledStepper | ReferenceStepper


def motor_mesh(params: Dimensionless, motors: MotorParameters, n_cells: int,
               length: float | None = None) -> Mesh:
    """``n_cells`` uniform cells, or (``length`` given) cells graded towards the tip for that
    length: the axoplasm's tip layer, or the motor layer ``sqrt(D tau_c)`` if narrower."""
    if length is None:
        return uniform_mesh(int(n_cells))
    layer = tip_layer(params)
    if not motors.homogeneous:
        layer = min(layer, math.sqrt(motors.D * motors.tau_c))
    return graded_mesh(int(n_cells), length, layer)


def motor_model(params: Dimensionless, motors: MotorParameters, n_cells: int,
                mesh: Mesh | None = None) -> BorderedBandModel:
    """The engine's model of the three-field equations on ``mesh`` (``n_cells`` uniform
    cells by default): the axoplasm's discretisation when the motors are homogeneous, else
    the motor model."""
    mesh = mesh or uniform_mesh(int(n_cells))
    if motors.homogeneous:
        return Discretization(params, mesh)
    return MotorDiscretization(params, motors, mesh)


def initial_state(model: BorderedBandModel, rho: Array, c: Array, length: float) -> Array:
    """State from cell values of ``rho`` and ``c`` (velocities 0, to be made consistent)."""
    n = model.N
    if isinstance(model, MotorDiscretization):
        return model.pack(length * rho, length * c, np.zeros(n), length, 0.0, 0.0, 0.0)
    assert isinstance(model, Discretization)
    return model.pack(length * rho, np.zeros(n), length, 0.0, 0.0, model.p.Q)


#: CPU seconds of the first compilation of :func:`prepare` with the engine's loop (a 2-core
#: machine, numba 0.68; about 2 s when the axoplasm's run compiled the loop before)
COMPILE_SECONDS = 11.0


def prepare() -> None:
    """Compile (or load from numba's cache) what a compiled run of the motor model calls: its
    kernels (:mod:`neurogel.motors.kernels`) and the engine's step loop for them, without
    running (the loop is the one every model shares)."""
    model = MotorDiscretization(Dimensionless(eps=1.0, Q=0.05), MotorParameters(D=0.5),
                                uniform_mesh(8))
    model.rhs(initial_state(model, np.ones(8), np.ones(8), 1.0))
    CompiledStepper(model, 1e-6, 1e-9, TABLEAUS[METHODS[0]]).prepare()


def cell_fields(model: BorderedBandModel, z: Array) -> dict[str, Array | float]:
    """The mesh (``y``, ``y_face``), ``rho, c, sigma`` at the cell centres, ``v`` on the
    faces, ``length``, ``ldot``, the masses and the balance integrals of a state.

    The total stress at a centre is ``sigma = w v' + w Qc c - (1 - w)(log rho - Qmu)``
    (Eq. Model_final_1 integrated once, ``sigma' = a v``)."""
    p = model.p
    if isinstance(model, MotorDiscretization):
        r, q, vf, length, V, _ = model.split(z)
        c = q / length
        motor_mass, exchange = float(model.h @ q), float(z[model.iM])
    else:
        assert isinstance(model, Discretization)
        r, vf, length, V, _ = model.split(z)
        c = np.ones_like(r)
        # c = c_bar: the motors in the domain change only as the tip moves, at c_tip = 1
        motor_mass, exchange = float(length), math.nan
    rho = r / length
    dv = np.diff(vf) / (length * model.h)
    sigma = p.w * dv + p.w * p.Qc * c - (1.0 - p.w) * (np.log(rho) - p.Qmu)
    return dict(y=model.mesh.centers, y_face=model.mesh.faces, rho=rho, c=c, sigma=sigma,
                v=vf, length=float(length), ldot=float(V),
                mt_mass=float(model.h @ r), mt_source=float(z[model.iS]),
                motor_mass=motor_mass, motor_exchange=exchange)


@dataclass
class _Recorder:
    t: list[float] = field(default_factory=list)
    fields: list[dict[str, Array | float]] = field(default_factory=list)

    def record(self, t: float, model: BorderedBandModel, z: Array) -> None:
        self.t.append(t)
        self.fields.append(cell_fields(model, z))

    def result(self, problem: MotorProblem, status: Status, message: str, state: State,
               stats: dict[str, int]) -> MotorResult:
        def arr(key: str) -> Array:
            return np.array([f[key] for f in self.fields], dtype=float)

        length = arr("length")
        exchange = arr("motor_exchange")
        if problem.motors.homogeneous:
            exchange = length - length[0]
        return MotorResult(
            problem=problem, status=status, message=message, state=state,
            t=np.array(self.t), length=length, ldot=arr("ldot"), y=arr("y"),
            y_face=arr("y_face"), rho=arr("rho"), c=arr("c"), sigma=arr("sigma"), v=arr("v"),
            mt_mass=arr("mt_mass"), mt_source=arr("mt_source"), motor_mass=arr("motor_mass"),
            motor_exchange=exchange, stats=stats)


def simulate(problem: MotorProblem, method: str = "esdirk3", compiled: bool = True
             ) -> MotorResult:
    """Integrate a :class:`MotorProblem` from its initial state to ``t_end`` or an event.

    Parameters
    ----------
    problem : MotorProblem
        Parameters, initial state, grid and tolerances.
    method : {"esdirk3", "trbdf2"}
        The engine's tableau (:mod:`neurogel.engine.tableaus`).
    compiled : bool
        Run the engine's compiled step loop (:mod:`neurogel.engine.compiled`); ``False``
        runs its Python reference stepper, which takes the same steps to round-off.

    Returns
    -------
    MotorResult
        Fields at ``problem.output_times`` (and at the final time when an event stopped the
        run), balances, the engine's work counters and status.  Numerical failure gives a
        negative status and a message.

    Notes
    -----
    Events: ``l < collapse_length`` (collapse), ``l > l_max`` (motile) and, when
    ``static_tol > 0``,
    a steady state (static: ``|d rho/dt|``, ``|dc/dt|`` and ``|dl/dt|`` below it).  Without an
    event the run ends with ``Status.MAX_TIME``.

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
    return _Run(problem, method, compiled).run()


class _Run(Monitor):
    """One :func:`simulate` call: the engine's loop (:func:`neurogel.engine.control.run_loop`)
    with this run as its monitor (outputs and events)."""

    def __init__(self, problem: MotorProblem, method: str, compiled: bool) -> None:
        self.problem = problem
        self.model = motor_model(problem.params, problem.motors, problem.n_cells,
                                 self._mesh(problem.l0))
        self.stepper = engine_stepper(self.model, problem.rtol, problem.atol, TABLEAUS[method],
                                      compiled)
        self.rec = _Recorder()

    def _mesh(self, length: float) -> Mesh:
        pb = self.problem
        return motor_mesh(pb.params, pb.motors, pb.n_cells, None if pb.uniform else length)

    def _window(self, model: BorderedBandModel) -> tuple[float, float]:
        """Lengths between which the mesh is kept (the axoplasm's regrid rule)."""
        pb = self.problem
        l_low, l_high = regrid_window(model.mesh.designed_for, pb.regrid_factor, pb.uniform)
        return l_low, min(l_high, pb.l_max)

    def _end(self, status: Status, state: State, message: str) -> MotorResult:
        return self.rec.result(self.problem, status, message, state,
                               self.stepper.stats.to_dict())

    def _steady(self, z: Array) -> bool:
        pb, model = self.problem, self.model
        if pb.static_tol <= 0.0:
            return False
        f = model.rhs(z)
        cells = model.differential[:model.band_size]
        rate = float(np.max(np.abs(f[:model.band_size][cells]))) / z[model.il]
        return rate < pb.static_tol and abs(z[model.iV]) < pb.static_tol

    def run(self) -> MotorResult:
        pb, model, stepper = self.problem, self.model, self.stepper
        rho0, c0 = pb.initial_profiles(model.mesh.centers)
        z, ok = stepper.consistent(initial_state(model, rho0, c0, pb.l0))
        if not ok:
            status = FAILURE_STATUS.get(model.admissible(z) or "newton",
                                        Status.CONVERGENCE_FAILURE)
            return self._end(status, State.FAILED, f"{MESSAGES[status]} The initial velocity "
                             "field could not be solved for.")
        F = np.where(model.differential, model.rhs(z), 0.0)
        h = pb.fixed_step or first_step(model, z, F, pb.rtol, pb.atol)
        h_min = minimum_step(pb.t_end, default_budget(pb.params))
        stepper.start(z, F, 0.0, h)
        self.outs = [float(t) for t in pb.output_times]
        if self.outs[0] == 0.0:
            self.rec.record(0.0, model, z)
            self.outs.pop(0)
        if not self.outs:
            return self._end(Status.MAX_TIME, State.UNDECIDED, MESSAGES[Status.MAX_TIME])
        return run_loop(
            stepper, model, [self], t_end=self.outs[-1], collapse=pb.collapse_length,
            h_min=h_min, max_steps=pb.max_steps, fixed_step=pb.fixed_step,
            window=self._window, regrid=self._regrid,
            fail=lambda status, message: self._end(status, State.FAILED, message),
            end=lambda: self._end(Status.MAX_TIME, State.UNDECIDED, MESSAGES[Status.MAX_TIME]))

    def bounds(self, stepper: Stepper) -> tuple[float, float, float]:
        """Land on the next output time; with a steady test, return after every step."""
        target = self.outs[0]
        return target, stepper.t if self.problem.static_tol > 0.0 else target, math.inf

    def handle(self, code: int, stepper: Stepper, model: BorderedBandModel
               ) -> MotorResult | None:
        """Record an output time reached, and end the run at an event."""
        t, z = stepper.t, stepper.z
        landed = t >= self.outs[0]
        if landed:
            self.rec.record(self.outs.pop(0), model, z)
        event = None
        if code == ADVANCE_COLLAPSE:
            event = State.COLLAPSE
        elif z[model.il] > self.problem.l_max:
            event = State.MOTILE
        elif self._steady(z):
            event = State.STATIC
        if event is None:
            return None
        if not landed:
            self.rec.record(t, model, z)
        return self._end(Status.EVENT, event, f"{MESSAGES[Status.EVENT]} ({event} at "
                         f"t = {t:.6g}, l = {z[model.il]:.6g})")

    def _regrid(self, model: BorderedBandModel, z: Array
                ) -> tuple[BorderedBandModel, MotorResult | None]:
        model, z = model.remapped(z, self._mesh(float(z[model.il])))
        self.model = model
        if self.stepper.regrid(model, z):
            return model, None
        status = Status.CONVERGENCE_FAILURE
        return model, self._end(status, State.FAILED, f"{MESSAGES[status]} The velocity "
                                f"field could not be solved for after the regrid at "
                                f"t = {self.stepper.t:.6g}.")
