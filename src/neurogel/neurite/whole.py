"""The whole neurite of Sec. IV.A by two routes: the meta-model and the full axoplasm model.

The growth cone and the axoplasm share the load ``Q`` at the T-domain (stress continuity).
The cone moves at ``V_gc(Q) = (v_p - Q/(sqrt(a) T))/2`` (Eq. velocity_cone, ``T =
tanh(L/(2 l_c))``) and stalls at ``Q_gc``; the axoplasm collapses for ``Q < Q_mu``, is static for
``Q_mu < Q < Q_s`` and moves at ``V_n(Q) > 0`` for ``Q > Q_s``.  Hence

* ``Q_gc <= Q_mu``: collapse;
* ``Q_mu < Q_gc < Q_s``: static at the load ``Q = Q_gc`` (the cone stalled), with the axoplasm's
  static length at that load (Eq. finite_length_axon);
* ``Q_gc >= Q_s``: motile at the root ``Q*`` in ``(Q_s, Q_gc)`` of ``V_gc(Q) = V_n(Q)``, moving
  at ``V = V_gc(Q*)``.

The *metamodel* route takes ``Q_s``, the static length and ``V_n`` from the closed forms of
Sec. II.H (:mod:`neurogel.analytic.neurite`).  The *full* route takes them from the steady
solvers of the axoplasm problem, Eqs. Model_final_sim_nd (:mod:`neurogel.axoplasm.steady`):
the stalling threshold (root of the travelling-wave velocity), the static length and the
travelling-wave velocity ``V_n(Q)``, and solves the coupling equation by secant steps from
the meta-model's linear law, safeguarded by the bracket ``(Q_s, Q_gc)`` and Brent's method
(:func:`coupling_root`): about three wave solves per motile state where Brent's method alone
took five.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analytic import growth_cone, metamodel
from ..analytic.neurite import NeuriteState, coupled_velocity
from ..parameters import Dimensionless, ParameterError
from ..results import (
    MESSAGES,
    STATE_CODES,
    SolverResult,
    State,
    Status,
    bistable,
    bistable_note,
    provenance,
)
from ..routes import DEFAULT_ROUTE, get_route

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "FullNeuriteResult",
    "coupling_root",
    "shared_solves",
    "solve_neurite_full",
    "neurite_state_full",
    "neurite_state",
    "phase_grid",
]


@dataclass(frozen=True)
class FullNeuriteResult(SolverResult):
    """Result of :func:`solve_neurite_full`: the state, the solver status and its message.

    ``nfev`` counts the travelling-wave solves of the coupling equation.
    """

    state: NeuriteState
    status: Status
    message: str
    nfev: int = 0


def _failed(p: Dimensionless, Q_s: float, status: Status, message: str,
            nfev: int = 0) -> FullNeuriteResult:
    nan = math.nan
    st = NeuriteState(State.FAILED, nan, nan, p.Qmu, Q_s, p.Q_gc, nan, "full", message)
    return FullNeuriteResult(st, status, message, nfev)


def solve_neurite_full(p: Dimensionless, xtol: float = 1e-10,
                       Q_s: float | None = None, row: Any = None,
                       Q_guess: float | None = None) -> FullNeuriteResult:
    """Whole-neurite state from the full axoplasm model coupled to the growth cone.

    Parameters
    ----------
    p : Dimensionless
        The groups; ``p.Q`` is ignored (the tip load is set by the growth cone).
    xtol : float
        Absolute tolerance on the tip load ``Q*`` of the motile state.
    Q_s : float, optional
        The full model's stalling threshold at ``p`` when already known (a sweep computes it
        once per row); computed here otherwise.
    row : RowContinuation, optional
        The branches of earlier solves (:mod:`neurogel.sweep.continuation`: a plane's points
        with the same axoplasm groups, or a :class:`~neurogel.neurite.plane_rows.PlaneRow`'s
        point along a row of other axoplasms): the static state and the travelling waves of
        the coupling are its ``classify(p, Q_s)``, started from those branches (same answers
        to the solver's tolerance, fewer factorisations).
    Q_guess : float, optional
        The tip load the coupled wave starts from when motile (a plane's prediction from
        its neighbours), and the first one the coupling equation tries; by default the
        root of the meta-model's linear law.  Any guess gives the same root to ``xtol``.

    Returns
    -------
    FullNeuriteResult
        ``state.method == "full"``; on a numerical failure ``state.state`` is ``failed``, the
        lengths and velocities NaN, and ``status``/``message`` say which solve failed.

    Notes
    -----
    Stress continuity ``sigma(l) = Q`` between the axoplasm (Eqs. Model_final_sim_nd,
    Model_final_BC_sim_nd) and the cone (Eq. velocity_cone).  The cone's law is affine,
    ``Q = Q_gc - C V``, so the motile state is first solved as one travelling wave whose tip
    load follows its velocity (one Newton solve with the coupling as a row of the system,
    :func:`_coupled_wave`).  Where that solve fails, or its load leaves the bracket below,
    the coupling equation is solved instead: its root ``V_gc(Q) = V_n(Q)`` is bracketed by
    ``Q_s`` (where ``V_n = 0 < V_gc``) and ``Q_gc`` (where ``V_gc = 0 < V_n``); since
    ``V_n(Q_s) = 0`` the mismatch at ``Q_s`` needs no wave solve (:func:`coupling_root`).
    Both give the same state to the solvers' tolerances.
    """
    if not (math.isfinite(xtol) and xtol > 0):
        raise ParameterError(f"xtol must be a finite positive number, got {xtol!r}")
    if Q_guess is not None and not math.isfinite(Q_guess):
        raise ParameterError(f"Q_guess must be finite when given, got {Q_guess!r}")
    if _SHARED is None:
        return _solve(p, xtol, Q_s, row, Q_guess)
    key = (p.replace(Q=0.0), xtol, Q_s)
    if key not in _SHARED:
        _SHARED[key] = _solve(p, xtol, Q_s, row, Q_guess)
    return _SHARED[key]


#: The results :func:`solve_neurite_full` keeps inside :func:`shared_solves` (None outside).
_SHARED: dict[tuple[Dimensionless, float, float | None], FullNeuriteResult] | None = None


@contextmanager
def shared_solves() -> Iterator[None]:
    """Within the block, :func:`solve_neurite_full` solves each distinct ``(p, xtol, Q_s)``
    once (``p.Q`` aside, which it ignores) and gives that result to every later call.

    ``neurogel reproduce`` asks for many states more than once (the dose-responses, the
    trends and the drug section meet at the same treated points).  Blocks nest; the results
    are dropped when the outermost one ends.

    Examples
    --------
    >>> with shared_solves():
    ...     first = solve_neurite_full(Dimensionless())
    ...     first is solve_neurite_full(Dimensionless(Q=0.2))
    True
    """
    global _SHARED
    outer = _SHARED
    if outer is None:
        _SHARED = {}
    try:
        yield
    finally:
        _SHARED = outer


def _solve(p: Dimensionless, xtol: float, Q_s: float | None, row: Any = None,
           Q_guess: float | None = None) -> FullNeuriteResult:
    """:func:`solve_neurite_full` without the checks and the sharing."""
    from ..axoplasm import steady

    if Q_s is None:
        thr = steady.stalling_threshold(p)
        Q_s = float(thr.Q_s)
        if int(thr.status) < 0 or not math.isfinite(Q_s):
            status = Status(int(thr.status)) if int(thr.status) < 0 else Status.NON_FINITE
            return _failed(p, Q_s, status, f"stalling threshold: {thr.message}")
    Q_mu, Q_gc = p.Qmu, p.Q_gc
    state = steady.steady_rule(p.replace(Q=Q_gc), Q_s)
    ok = MESSAGES[Status.SUCCESS]
    if state is State.UNDECIDED:
        nan = math.nan
        why = (f"Q_gc = {Q_gc:.10g} is within the threshold solver's accuracy of Q_s = "
               f"{Q_s:.10g}: near-threshold, the state is not decided.")
        return FullNeuriteResult(NeuriteState(state, nan, nan, Q_mu, Q_s, Q_gc, nan, "full",
                                              why), Status.SUCCESS, why)
    if state is State.COLLAPSE:
        return FullNeuriteResult(
            NeuriteState(state, 0.0, 0.0, Q_mu, Q_s, Q_gc, Q_gc, "full"), Status.SUCCESS, ok)
    if state is State.STATIC:  # the static state at the cone's stall load, continued on a row
        r = row.classify(p.replace(Q=Q_gc), Q_s) if row is not None \
            else steady.solve_static(p.replace(Q=Q_gc))
        if int(r.status) < 0:
            return _failed(p, Q_s, Status(int(r.status)), f"static length: {r.message}")
        return FullNeuriteResult(
            NeuriteState(state, float(r.length), 0.0, Q_mu, Q_s, Q_gc, Q_gc, "full"),
            Status.SUCCESS, ok)
    result = _motile(p, Q_s, xtol, row, Q_guess)
    if result.success and bistable(Q_mu, Q_s, Q_gc):
        note = bistable_note(steady.solve_static(p.replace(Q=Q_gc)).length)
        result = replace(result, state=replace(result.state, message=note))
    return result


class _WaveFailure(Exception):
    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status


#: Secant steps of the coupling equation before Brent's method takes over the bracket.
_SECANT_STEPS = 8


def coupling_root(f: Callable[[float], float], lo: float, f_lo: float, hi: float,
                  guess: float, xtol: float) -> tuple[float, bool]:
    """Root of a decreasing ``f`` in ``(lo, hi)`` with ``f(lo) = f_lo > 0`` known.

    Secant steps from ``(lo, f_lo)`` and ``guess`` are kept inside the bracket that every
    evaluation narrows; the root is returned once a step is shorter than ``xtol``.  A step
    that would leave the bracket, or more than :data:`_SECANT_STEPS` of them, hands the
    bracket to Brent's method (which evaluates ``f(hi)`` only if it is still needed).

    Returns
    -------
    (float, bool)
        The root and whether the iteration converged.

    Raises
    ------
    ValueError
        When ``f`` does not change sign in the bracket (from Brent's method).

    Examples
    --------
    >>> root, ok = coupling_root(lambda q: 1.0 - q * q, 0.0, 1.0, 3.0, 2.0, 1e-12)
    >>> round(root, 12), ok
    (1.0, True)
    """
    known = {lo: f_lo}

    def value(q: float) -> float:
        if q not in known:
            known[q] = f(q)
        return known[q]

    x0, f0 = lo, f_lo
    x1 = min(max(guess, lo + xtol), hi)
    for _ in range(_SECANT_STEPS):
        f1 = value(x1)
        if f1 == 0.0:
            return x1, True
        if f1 > 0.0:
            lo = x1
        else:
            hi = x1
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0) if f1 != f0 else math.nan
        if not lo < x2 < hi:
            break
        if abs(x2 - x1) < xtol:
            return x2, True
        x0, f0, x1 = x1, f1, x2
    from scipy.optimize import brentq  # the safeguard: loaded when the secant steps leave

    root, info = brentq(value, lo, hi, xtol=xtol, full_output=True)
    return float(root), bool(info.converged)


def _motile(p: Dimensionless, Q_s: float, xtol: float, row: Any = None,
            Q_guess: float | None = None) -> FullNeuriteResult:
    from ..axoplasm import steady

    count = [0]

    def mismatch(Q: float) -> float:
        count[0] += 1
        if row is not None:           # the wave continued from the branch of earlier solves
            c = row.classify(p.replace(Q=Q), Q_s)
            status, message, V = c.status, c.message, c.velocity
        else:
            r = steady.solve_travelling_wave(p.replace(Q=Q))
            status, message, V = r.status, r.message, r.velocity
        if int(status) < 0 or not math.isfinite(V):
            raise _WaveFailure(int(status), str(message))
        return growth_cone.velocity(p, Q) - float(V)

    Q_gc = p.Q_gc
    if Q_gc - Q_s <= xtol:
        st = NeuriteState(State.MOTILE, math.inf, growth_cone.velocity(p, Q_gc), p.Qmu, Q_s,
                          Q_gc, Q_gc, "full")
        return FullNeuriteResult(st, Status.SUCCESS, MESSAGES[Status.SUCCESS])
    # V_n(Q_s) = 0 by the definition of Q_s: the mismatch there is the cone's velocity, and
    # the meta-model's linear law V_n = K (Q - Q_s) gives the first load to try
    lo = Q_s + 0.5 * xtol
    guess = coupled_velocity(p, Q_s, metamodel.axoplasm_slope(p))[1] if Q_guess is None \
        else Q_guess
    coupled = _coupled_wave(p, Q_s, lo, guess, row)
    count[0] += 1
    if coupled is not None:
        return coupled
    try:
        Q_tip, converged = coupling_root(mismatch, lo, growth_cone.velocity(p, lo), Q_gc,
                                         guess, xtol)
    except _WaveFailure as exc:
        status = Status(exc.status) if exc.status < 0 else Status.CONVERGENCE_FAILURE
        return _failed(p, Q_s, status, f"travelling wave: {exc}", count[0])
    except ValueError as exc:  # no sign change: the wave velocity is inconsistent with Q_s
        return _failed(p, Q_s, Status.NO_SOLUTION, f"coupling equation: {exc}", count[0])
    if not converged:
        return _failed(p, Q_s, Status.CONVERGENCE_FAILURE, MESSAGES[Status.CONVERGENCE_FAILURE],
                       count[0])
    V = growth_cone.velocity(p, Q_tip)
    st = NeuriteState(State.MOTILE, math.inf, V, p.Qmu, Q_s, Q_gc, float(Q_tip), "full")
    return FullNeuriteResult(st, Status.SUCCESS, MESSAGES[Status.SUCCESS], count[0])


def _coupled_wave(p: Dimensionless, Q_s: float, lo: float, guess: float, row: Any
                  ) -> FullNeuriteResult | None:
    """The motile state as one travelling wave whose tip load follows the cone's law,
    ``Q = Q_gc - C V`` (Eq. velocity_cone), instead of a root of the coupling equation:
    continued on ``row`` (its :meth:`~neurogel.sweep.continuation.RowContinuation.coupled_wave`)
    or by the point solver started at the cone's velocity at the load ``guess``.

    None when that solve fails or its load is outside the bracket ``(lo, Q_gc)`` of the
    coupling equation: :func:`coupling_root` then solves it.
    """
    from ..axoplasm import steady

    Q_gc, slope = p.Q_gc, -growth_cone.compliance(p)
    stalled = p.replace(Q=Q_gc)  # the load at V = 0
    if row is not None:
        wave = row.coupled_wave(stalled, Q_s, slope, guess)
        V = float(wave.velocity) if wave is not None else math.nan
    else:
        w = steady.solve_travelling_wave(stalled, V_guess=growth_cone.velocity(p, guess),
                                         load_slope=slope)
        V = float(w.velocity) if w.success else math.nan
    Q_tip = growth_cone.load_at_velocity(p, V)
    if not lo < Q_tip < Q_gc:  # NaN included
        return None
    st = NeuriteState(State.MOTILE, math.inf, growth_cone.velocity(p, Q_tip), p.Qmu, Q_s,
                      Q_gc, Q_tip, "full")
    return FullNeuriteResult(st, Status.SUCCESS, MESSAGES[Status.SUCCESS], 1)


def neurite_state_full(p: Dimensionless) -> NeuriteState:
    """Whole-neurite state by the full route (``method="full"``); see :func:`solve_neurite_full`.

    A failed solve gives ``state == "failed"`` with NaN length and velocity; use
    :func:`solve_neurite_full` for the status and message.
    """
    return solve_neurite_full(p).state


def neurite_state(p: Dimensionless, method: str = DEFAULT_ROUTE) -> NeuriteState:
    """Whole-neurite state by a route of :mod:`neurogel.routes`: ``"full"`` (steady coupled,
    the default), ``"metamodel"`` (the paper's approximation) or ``"simulation"`` (coupled
    time-dependent).

    Examples
    --------
    >>> s = neurite_state(Dimensionless())
    >>> s.method, s.state.value, round(s.length, 4)
    ('full', 'static', 0.9099)
    >>> round(neurite_state(Dimensionless(), "metamodel").length, 4)
    0.7388
    """
    return get_route(method, "neurite").neurite(p)  # type: ignore[misc]


def phase_grid(base: Dimensionless, x: tuple[str, np.ndarray], y: tuple[str, np.ndarray],
               method: str = DEFAULT_ROUTE) -> xr.Dataset:
    """Whole-neurite states on the grid of two parameters, as an xarray Dataset.

    Parameters
    ----------
    base : Dimensionless
        Values of the other parameters.
    x, y : (name, values)
        Names of two groups of :class:`~neurogel.parameters.Dimensionless` and 1-D values.
    method : str
        A route with a whole-neurite evaluator (:mod:`neurogel.routes`): the full model by
        default, ``"metamodel"`` by name.

    Returns
    -------
    xarray.Dataset
        Variables over ``(y, x)``: ``state`` (codes of :data:`neurogel.results.STATE_CODES`),
        ``length_um``, ``velocity_um_per_h``, ``Q_s``, ``Q_gc``; provenance attributes.

    Examples
    --------
    >>> ds = phase_grid(Dimensionless(), ("vp", np.array([0.05, 0.3])), ("Qc", np.array([0.3])))
    >>> ds.state.values.tolist()
    [[0, 2]]
    """
    get_route(method, "neurite")  # an unknown route fails here, before any point
    (xn, _), (yn, _) = x, y
    for name in (xn, yn):
        if name not in Dimensionless.names():
            raise ParameterError(f"grid parameter {name!r} must be one of "
                                 f"{list(Dimensionless.names())}")
    if xn == yn:
        raise ParameterError(f"the two grid parameters must differ, got {xn!r} twice")
    from ..physical import PAPER_PHYSICAL
    from ..sweep import grid as sweep_grid

    length_um, velocity_um_per_h = (PAPER_PHYSICAL.scales.length.magnitude,
                                    PAPER_PHYSICAL.scales.velocity.magnitude)

    def point(xx: float, yy: float) -> dict[str, float]:
        st = neurite_state(base.replace(**{xn: xx, yn: yy}), method)
        return {"state": STATE_CODES[st.state], "length_um": st.length * length_um,
                "velocity_um_per_h": st.velocity * velocity_um_per_h, "Q_s": st.Q_s,
                "Q_gc": st.Q_gc}

    return sweep_grid.phase_grid(
        point, x, y, {"state": (int, STATE_CODES[State.FAILED]), "length_um": (float, np.nan),
                      "velocity_um_per_h": (float, np.nan), "Q_s": (float, np.nan),
                      "Q_gc": (float, np.nan)},
        provenance(route=method, method=method, x_name=xn, y_name=yn,
                   **{f"param_{k}": str(v) for k, v in base.to_dict().items()}))
