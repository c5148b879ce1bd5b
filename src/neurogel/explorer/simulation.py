"""A time-dependent run of the neurite in a worker thread, with progress and cancellation.

The page must stay responsive while a run goes on, so a :class:`SimulationJob` runs its
backend in a daemon thread and exposes ``progress``, the latest partial
:class:`SimulationOutcome` and the final one; the page polls them from a periodic callback
(which holds the document lock) and never touches the page from the worker.  ``cancel()``
asks the backend to stop at its next check; the outcome then says ``cancelled``.

Backends take ``(request, report, stopped)``: ``report(fraction, partial_outcome)`` after each
piece of work and ``stopped()`` to poll for cancellation.  Two are registered in
:data:`BACKENDS`:

``"free boundary"`` (:func:`pde_backend`)
    the free-boundary problem of Sec. II (:func:`neurogel.axoplasm.simulate`), with the tip
    coupled to the growth cone (``TipCoupling.growth_cone``) or held at the applied load; it
    gives the tip position and the density and microtubule velocity along the neurite;
``"front law"`` (:func:`front_backend`)
    the meta-model front law (the corrected Eq. simplified_front,
    :func:`neurogel.analytic.metamodel.integrate_front`) at the constant tip load of the
    steady state; tip position only.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from ..analytic import metamodel
from ..parameters import Dimensionless, ParameterError
from ..results import MESSAGES, SolverResult, State, Status, physical_kinds

__all__ = ["SimulationRequest", "SimulationOutcome", "SimulationJob", "Backend", "BACKENDS",
           "front_backend", "pde_backend", "default_backend"]


@dataclass(frozen=True)
class SimulationRequest:
    """A run of the axoplasm under the constant tip load ``params.Q`` from ``l(0) = l0``.

    Parameters
    ----------
    params : Dimensionless
        Treated groups; ``Q`` is the tip load.
    l0 : float
        Initial length (dimensionless, > 0).
    t_end : float
        Duration (dimensionless, > 0).
    growth_cone : bool
        Couple the tip to the growth cone (the load then follows ``V_gc(Q) = dl/dt`` and
        ``params.Q`` is only its initial value); otherwise the load is ``params.Q``.
    pieces : int
        Number of progress reports (and cancellation checks) of the front law, >= 1.
    """

    params: Dimensionless
    l0: float
    t_end: float
    growth_cone: bool = False
    pieces: int = 20

    def __post_init__(self) -> None:
        for name in ("l0", "t_end"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not (
                    math.isfinite(v) and v > 0):
                raise ParameterError(f"simulation {name} must be a finite number > 0, got {v!r}")
        if not isinstance(self.pieces, int) or self.pieces < 1:
            raise ParameterError(f"simulation pieces must be an integer >= 1, got "
                                 f"{self.pieces!r}")


@dataclass(frozen=True)
class SimulationOutcome(SolverResult):
    """Tip position ``length[k]`` at times ``t[k]`` and, when the backend gives them, the
    microtubule density ``rho`` at ``x_rho`` and velocity ``v_mu`` at ``x_v`` at the last
    time.  ``final_length``/``final_velocity`` are the solver's (for a static state the
    extrapolated static length)."""

    PHYSICAL = physical_kinds(lengths=("final_length",), velocities=("final_velocity",))

    t: np.ndarray
    length: np.ndarray
    state: State
    status: Status
    message: str
    backend: str
    final_length: float = math.nan
    final_velocity: float = math.nan
    x_rho: np.ndarray | None = None
    rho: np.ndarray | None = None
    x_v: np.ndarray | None = None
    v_mu: np.ndarray | None = None
    cancelled: bool = False


class _Cancelled(Exception):
    """Raised inside a solver's progress callback to stop the run."""


_CANCELLED = "Cancelled before the end of the run."


Backend = Callable[[SimulationRequest, Callable[[float, SimulationOutcome], None],
                    Callable[[], bool]], SimulationOutcome]


def front_backend(request: SimulationRequest,
                  report: Callable[[float, SimulationOutcome], None],
                  stopped: Callable[[], bool]) -> SimulationOutcome:
    """Tip position from the meta-model front law, over ``pieces`` growing spans.

    The load is the constant ``params.Q`` (``growth_cone`` is not used: the page passes the
    steady tip load of the coupled neurite).
    Piece ``k`` integrates ``[0, k t_end / pieces]`` from ``l0``, so the last piece is exactly
    :func:`~neurogel.analytic.metamodel.integrate_front` over the whole run and its state
    and status are the library's.  A collapse ends the run early.
    """
    outcome: SimulationOutcome | None = None
    for k in range(1, request.pieces + 1):
        if stopped():
            break
        traj = metamodel.integrate_front(request.params, request.l0,
                                         request.t_end * k / request.pieces)
        outcome = SimulationOutcome(traj.t, traj.length, traj.state, traj.status,
                                    traj.message, "front law (meta-model)",
                                    float(traj.length[-1]), traj.velocity)
        if traj.state is State.COLLAPSE or k == request.pieces:
            report(1.0, outcome)
            return outcome
        report(k / request.pieces, outcome)
    if outcome is None:
        outcome = SimulationOutcome(np.zeros(1), np.array([request.l0]), State.UNDECIDED,
                                    Status.MAX_TIME, MESSAGES[Status.MAX_TIME],
                                    "front law (meta-model)")
    return replace(outcome, state=State.UNDECIDED, status=Status.MAX_TIME, cancelled=True,
                   message=_CANCELLED)


def pde_backend(request: SimulationRequest,
                report: Callable[[float, SimulationOutcome], None],
                stopped: Callable[[], bool]) -> SimulationOutcome:
    """The free-boundary problem through :func:`neurogel.axoplasm.simulate`.

    Progress is ``t / t_end`` at each of the solver's state checks, where cancellation is
    polled too (by raising out of the progress callback).  The final outcome carries the
    saved ``l(t)`` and the last density and microtubule velocity profiles.
    """
    from ..axoplasm import AxoplasmProblem, ProgressInfo, TipCoupling, simulate

    name = "free boundary (Sec. II)"
    coupling = TipCoupling.growth_cone(request.params) if request.growth_cone else None
    problem = AxoplasmProblem(request.params, request.l0, request.t_end, coupling=coupling)
    times, lengths = [0.0], [request.l0]

    def trace(message: str, cancelled: bool = False) -> SimulationOutcome:
        return SimulationOutcome(np.array(times), np.array(lengths), State.UNDECIDED,
                                 Status.MAX_TIME, message, name, lengths[-1], math.nan,
                                 cancelled=cancelled)

    def progress(info: ProgressInfo) -> None:
        if stopped():
            raise _Cancelled
        times.append(info.t)
        lengths.append(info.length)
        report(info.t / info.t_end, trace("running"))

    if stopped():
        return trace(_CANCELLED, cancelled=True)
    try:
        res = simulate(problem, progress=progress)
    except _Cancelled:
        return trace(_CANCELLED, cancelled=True)
    ds = res.to_xarray()
    last = ds.isel(time=-1)
    return SimulationOutcome(
        ds["time"].values, ds["length"].values, res.state, res.status, res.message, name,
        res.length, res.velocity, last["x_cell"].values, last["rho"].values,
        last["x_face"].values, last["v_mu"].values)


#: The simulation backends offered by the page, by name.
BACKENDS: dict[str, Backend] = {"free boundary": pde_backend, "front law": front_backend}


def default_backend() -> Backend:
    """The backend used when none is given: the free-boundary problem."""
    return pde_backend


class SimulationJob:
    """One run of ``backend`` on ``request`` in a daemon thread.

    Examples
    --------
    >>> job = SimulationJob(SimulationRequest(Dimensionless(Q=0.045), l0=2.0, t_end=5e3),
    ...                     front_backend)
    >>> job.start(); job.wait(30.0)
    True
    >>> job.outcome.state.value, job.progress
    ('static', 1.0)
    """

    def __init__(self, request: SimulationRequest, backend: Backend | None = None) -> None:
        self.request = request
        self._backend = backend or default_backend()
        self._stop = threading.Event()
        self._lock = threading.Lock()
        self._thread = threading.Thread(target=self._run, name="neurogel-simulation",
                                        daemon=True)
        self._progress = 0.0
        self._partial: SimulationOutcome | None = None
        self._outcome: SimulationOutcome | None = None
        self.error = ""

    def start(self) -> None:
        """Start the run (once)."""
        self._thread.start()

    def cancel(self) -> None:
        """Ask the run to stop at the backend's next check."""
        self._stop.set()

    def wait(self, timeout: float | None = None) -> bool:
        """Wait for the end of the run; True when it has ended."""
        self._thread.join(timeout)
        return not self._thread.is_alive()

    @property
    def running(self) -> bool:
        """True while the worker thread is alive."""
        return self._thread.is_alive()

    @property
    def progress(self) -> float:
        """Fraction of the run done, in [0, 1]."""
        with self._lock:
            return self._progress

    @property
    def partial(self) -> SimulationOutcome | None:
        """The latest partial outcome reported by the backend."""
        with self._lock:
            return self._partial

    @property
    def outcome(self) -> SimulationOutcome | None:
        """The final outcome, once the run has ended (None before, or after an error)."""
        with self._lock:
            return self._outcome

    def _report(self, fraction: float, partial: SimulationOutcome) -> None:
        with self._lock:
            self._progress = min(max(float(fraction), 0.0), 1.0)
            self._partial = partial

    def _run(self) -> None:
        try:
            out = self._backend(self.request, self._report, self._stop.is_set)
        except Exception as exc:  # the page shows it; the server must keep serving
            self.error = f"The simulation failed: {type(exc).__name__}: {exc}"
            return
        with self._lock:
            self._outcome = out
            self._partial = out
            if not out.cancelled:
                self._progress = 1.0
