"""The meta-model of Sec. II.H (Eqs. contra_phase, expan_phase, simplified_front,
finite_length, velocity_neurite_simplified).

Two parallel phases, a contractile one with friction ``zeta_eff = (1 + a)^n`` and a growing
one with viscosity ``eta_eff = (1 + eps)^(-m)``, give the front law

    dl/dt = w (Q - Qc) tanh(sqrt(zeta_eff) l) / sqrt(zeta_eff)
            + (1 - w) (Q - Qmu) tanh(l / sqrt(eta_eff)) / sqrt(eta_eff).

The last tanh is 1 under the paper's localised-growth assumption.  The printed Eq.
simplified_front omits the factor ``1/sqrt(zeta_eff)`` of the first term; Eqs. finite_length
and velocity_neurite_simplified follow from the corrected law (docs/errata.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, State, Status, classify

if TYPE_CHECKING:  # numpy is loaded by integrate_front only: the closed forms need none
    import numpy as np

__all__ = [
    "PAPER_N",
    "PAPER_M",
    "zeta_eff",
    "eta_eff",
    "f_eff",
    "front_velocity",
    "threshold",
    "static_length",
    "static_state_length",
    "motile_velocity",
    "axoplasm_slope",
    "FrontTrajectory",
    "integrate_front",
]

#: Exponents chosen in the paper: n = 2 recovers Qs0 as eps -> 0, m ~ 1/5 fits Fig. 5(a).
PAPER_N = 2.0
PAPER_M = 0.2


def zeta_eff(a: float, n: float = PAPER_N) -> float:
    """Effective friction ``(1 + a)^n``."""
    return (1.0 + a) ** n


def eta_eff(eps: float, m: float = PAPER_M) -> float:
    """Effective microtubule viscosity ``(1 + eps)^(-m)``."""
    return (1.0 + eps) ** (-m)


def f_eff(p: Dimensionless, n: float = PAPER_N, m: float = PAPER_M) -> float:
    """``f_eff = w/(1 - w) sqrt(eta_eff / zeta_eff)``."""
    return p.w / (1.0 - p.w) * math.sqrt(eta_eff(p.eps, m) / zeta_eff(p.a, n))


def front_velocity(
    length: float, p: Dimensionless, n: float = PAPER_N, m: float = PAPER_M,
    localised: bool = True,
) -> float:
    """Right-hand side of the (corrected) Eq. simplified_front at tip load ``p.Q``."""
    sz, se = math.sqrt(zeta_eff(p.a, n)), math.sqrt(eta_eff(p.eps, m))
    growth = 1.0 if localised else math.tanh(length / se)
    return (p.w * (p.Q - p.Qc) * math.tanh(sz * length) / sz
            + (1.0 - p.w) * (p.Q - p.Qmu) * growth / se)


def threshold(p: Dimensionless, n: float = PAPER_N, m: float = PAPER_M) -> float:
    """Stall load ``Q_s = (Qmu + f_eff Qc)/(1 + f_eff)``.

    Examples
    --------
    >>> round(threshold(Dimensionless(eps=1e-12)), 6)  # -> Qs0 as eps -> 0
    0.054771
    """
    f = f_eff(p, n, m)
    return (p.Qmu + f * p.Qc) / (1.0 + f)


def static_state_length(p: Dimensionless, n: float = PAPER_N, m: float = PAPER_M) -> float:
    """Eq. finite_length, ``arctanh((Q - Qmu)/(f_eff (Qc - Q))) / sqrt(zeta_eff)``, wherever
    the static state exists: ``Q`` strictly between ``Qmu`` and ``Q_s``; NaN elsewhere.

    It is stable when ``Qmu < Q_s`` and unstable when ``Q_s < Qmu`` (both factors of the
    argument change sign; the length then separates collapse from motion,
    :func:`neurogel.results.bistable`).
    """
    Q_s = threshold(p, n, m)
    if not min(p.Qmu, Q_s) < p.Q < max(p.Qmu, Q_s):
        return math.nan
    arg = (p.Q - p.Qmu) / (f_eff(p, n, m) * (p.Qc - p.Q))
    return math.atanh(arg) / math.sqrt(zeta_eff(p.a, n))


def static_length(p: Dimensionless, n: float = PAPER_N, m: float = PAPER_M) -> float:
    """The axoplasm's length in its state at ``p.Q``: Eq. finite_length when static
    (:func:`static_state_length`), 0 for a collapse and ``inf`` when motile (the rule
    :func:`neurogel.results.classify` with this model's ``Q_s``; a bistable motile state
    included).
    """
    state = classify(p.Qmu, threshold(p, n, m), p.Q)
    if state is State.COLLAPSE:
        return 0.0
    if state is State.MOTILE:
        return math.inf
    return static_state_length(p, n, m)


def axoplasm_slope(p: Dimensionless, n: float = PAPER_N, m: float = PAPER_M) -> float:
    """``dV_n/dQ = (1 - w)(1 + f_eff)/sqrt(eta_eff)`` of Eq. velocity_neurite_simplified."""
    return (1.0 - p.w) * (1.0 + f_eff(p, n, m)) / math.sqrt(eta_eff(p.eps, m))


def motile_velocity(p: Dimensionless, n: float = PAPER_N, m: float = PAPER_M) -> float:
    """Eq. velocity_neurite_simplified ``V_n = (1-w)(1+f_eff)(Q - Q_s)/sqrt(eta_eff)``;
    0 when ``Q <= Q_s``."""
    return axoplasm_slope(p, n, m) * max(p.Q - threshold(p, n, m), 0.0)


@dataclass(frozen=True)
class FrontTrajectory(SolverResult):
    """Solution of the front ODE: times, lengths, the final state and solver status."""

    t: np.ndarray
    length: np.ndarray
    state: State
    status: Status
    message: str

    @property
    def velocity(self) -> float:
        """Final tip velocity estimated from the last two saved points."""
        if len(self.t) < 2:
            return math.nan
        return float((self.length[-1] - self.length[-2]) / (self.t[-1] - self.t[-2]))


def integrate_front(
    p: Dimensionless, l0: float, t_end: float, n: float = PAPER_N, m: float = PAPER_M,
    n_save: int = 200, rtol: float = 1e-10,
) -> FrontTrajectory:
    """Integrate the corrected Eq. simplified_front from ``l(0) = l0`` to ``t_end``.

    A collapse (``l`` reaching 0) ends the run as an event.  At the end the state is
    ``static`` when the front law is contracting (``dF/dl < 0``) and the linearised distance to
    its fixed point, ``|F/F'|``, is below ``1e-9 l``; ``motile`` when ``F > 0`` no longer
    depends on the length (``|F'| l < 1e-9 F``); otherwise ``undecided``.
    """
    import numpy as np
    from scipy.integrate import solve_ivp

    if not (math.isfinite(l0) and l0 > 0):
        raise ValueError(f"l0 must be a finite positive length, got {l0!r}")
    if not (math.isfinite(t_end) and t_end > 0):
        raise ValueError(f"t_end must be a finite positive time, got {t_end!r}")

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        return [front_velocity(max(y[0], 0.0), p, n, m)]

    def collapse(_t: float, y: np.ndarray) -> float:
        return y[0]

    collapse.terminal = True  # type: ignore[attr-defined]
    collapse.direction = -1  # type: ignore[attr-defined]
    sol = solve_ivp(rhs, (0.0, t_end), [l0], method="LSODA", rtol=rtol, atol=1e-12,
                    events=collapse, t_eval=np.linspace(0.0, t_end, n_save), dense_output=True)
    if sol.status < 0:
        return FrontTrajectory(sol.t, sol.y[0], State.FAILED, Status.CONVERGENCE_FAILURE,
                               sol.message)
    if sol.status == 1:
        t = np.append(sol.t, sol.t_events[0][0])
        y = np.append(sol.y[0], 0.0)
        return FrontTrajectory(t, y, State.COLLAPSE, Status.EVENT, MESSAGES[Status.EVENT])
    l_end = float(sol.y[0][-1])
    v_end = front_velocity(l_end, p, n, m)
    h = 1e-6 * max(l_end, 1e-6)
    slope = (front_velocity(l_end + h, p, n, m) - front_velocity(max(l_end - h, 0.0), p, n, m)) / (
        l_end + h - max(l_end - h, 0.0))
    if slope < 0 and abs(v_end / slope) <= 1e-9 * max(l_end, 1e-12):
        state = State.STATIC  # the remaining distance to the fixed point is below 1e-9 l
    elif v_end > 0 and abs(slope) * max(l_end, 1.0) <= 1e-9 * v_end:
        state = State.MOTILE  # the velocity no longer depends on the length
    else:
        state = State.UNDECIDED
    status = Status.SUCCESS if state is not State.UNDECIDED else Status.MAX_TIME
    return FrontTrajectory(sol.t, sol.y[0], state, status, MESSAGES[status])
