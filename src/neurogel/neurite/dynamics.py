"""The whole neurite as a coupled time-dependent simulation.

The axoplasm free-boundary problem (Eqs. Model_final_sim_nd, Model_final_BC_sim_nd,
Stefan_condition_nd) is integrated with its tip load ``Q(t)`` fixed at every instant by stress
continuity with the growth cone: the cone moves with the tip, so ``V_gc(Q) = dl/dt``
(Eq. velocity_cone; :meth:`neurogel.axoplasm.TipCoupling.growth_cone`).  The run ends when the
solver decides a state (collapse, static length, or steady motion); the tip load at the end is
that of the coupled steady state, ``Q_gc`` for a static neurite and ``Q*`` of
``V_gc(Q*) = V_n(Q*)`` for a motile one, so this route checks the steady full route of
:mod:`neurogel.neurite.whole` independently.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..analytic import growth_cone
from ..analytic.neurite import NeuriteState
from ..axoplasm import AxoplasmProblem, SimulationResult, SolverOptions, TipCoupling, simulate
from ..axoplasm.timestep import default_budget, default_length
from ..parameters import Dimensionless, ParameterError
from ..results import SolverResult, State, Status

if TYPE_CHECKING:
    from ..physical import Scales

__all__ = ["NeuriteSimulation", "neurite_problem", "simulate_neurite"]

#: Default budget, in units of the axoplasm's :func:`default_budget` (the static approach of
#: the coupled neurite is slower than that of the axoplasm at a fixed load).
BUDGET_FACTOR = 20.0


def neurite_problem(p: Dimensionless, l0: float | None = None, t_end: float | None = None
                    ) -> AxoplasmProblem:
    """The axoplasm problem with the growth-cone coupling (``p.Q`` is not used).

    ``l0`` defaults to the axoplasm's default length (the density layer width, at least ten
    velocity layers) and ``t_end`` to ``BUDGET_FACTOR * 200/eps``.
    """
    l0 = default_length(p) if l0 is None else l0
    t_end = BUDGET_FACTOR * default_budget(p) if t_end is None else t_end
    return AxoplasmProblem(p, l0=l0, t_end=t_end, coupling=TipCoupling.growth_cone(p))


@dataclass(frozen=True)
class NeuriteSimulation(SolverResult):
    """A coupled run: the neurite state (``method="simulation"``) and the solver result,
    whose status and message it reports."""

    state: NeuriteState
    result: SimulationResult

    @property
    def status(self) -> Status:  # type: ignore[override]
        """The run's status."""
        return self.result.status

    @property
    def message(self) -> str:  # type: ignore[override]
        """The run's message."""
        return self.result.message

    def physical_values(self, scales: Scales | None = None) -> dict[str, float]:
        """The physical values of :attr:`state` (:meth:`NeuriteState.physical_values`)."""
        return self.state.physical_values(scales)


def simulate_neurite(p: Dimensionless, l0: float | None = None, t_end: float | None = None,
                     options: SolverOptions | None = None, **overrides: Any
                     ) -> NeuriteSimulation:
    """Simulate the coupled neurite until its state is decided.

    Parameters
    ----------
    p : Dimensionless
        The groups (``Q`` is set by the coupling).
    l0, t_end : float, optional
        Initial length and time budget (:func:`neurite_problem`).
    options : SolverOptions, optional
        Solver settings; keyword overrides (``n_cells=100``, ...) go on top.

    Returns
    -------
    NeuriteSimulation
        ``state.state`` is the decided state (``undecided`` when the budget ran out,
        ``failed`` on a numerical failure: then length, velocity and ``Q_tip`` are NaN and
        ``state.message`` says why); ``state.Q_tip`` the tip load of the decided state (the
        inverse of Eq. velocity_cone at the decided velocity, ``Q_gc`` when static),
        ``state.Q_s`` NaN (not computed here).

    Examples
    --------
    >>> s = simulate_neurite(Dimensionless(eps=1.0, Qmu=-0.02), n_cells=40)
    >>> s.state.state.value, round(s.state.velocity * 483, 0)
    ('motile', 21.0)
    """
    if not isinstance(p, Dimensionless):
        raise ParameterError(f"'p' must be a Dimensionless instance, got {type(p)!r}")
    result = simulate(neurite_problem(p, l0, t_end), options, n_saves=2, **overrides)
    q_hist = result.snapshots.data.get("Q", [])
    Q_tip = float(q_hist[-1]) if len(q_hist) else math.nan
    state = result.state
    if state is State.COLLAPSE:
        length, V = 0.0, 0.0
    elif state is State.STATIC:
        length, V, Q_tip = result.length, 0.0, growth_cone.stall_load(p)
    elif state is State.MOTILE:
        length, V = math.inf, result.velocity
        Q_tip = growth_cone.load_at_velocity(p, V)
    else:  # undecided or failed: no steady value to report, the reason instead
        length = V = Q_tip = math.nan
    message = "" if state in (State.COLLAPSE, State.STATIC, State.MOTILE) else result.message
    st = NeuriteState(state, float(length), float(V), p.Qmu, math.nan,
                      growth_cone.stall_load(p), Q_tip, "simulation", message)
    return NeuriteSimulation(st, result)
