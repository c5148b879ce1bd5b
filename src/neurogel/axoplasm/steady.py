"""Steady states of the axoplasm at any finite eps, solved directly (no time stepping).

Public entry points (re-exported from :mod:`neurogel.axoplasm`):

* :func:`solve_static` - static state and length ``l_s(Q, eps)`` (Eq. static_syst);
* :func:`static_branch` - the length-force curve ``Q(l)`` of static states;
* :func:`stalling_threshold` - ``Q_s(eps)``, root of the travelling-wave velocity;
* :func:`solve_travelling_wave` - motile state and its velocity ``V(Q, eps)``;
* :func:`velocity_force` - ``V(Q)`` and ``l_s(Q)`` over an array of loads, both thresholds;
* :func:`classify_steady` - collapse / static / motile at one point, for phase diagrams.

The discretisation is :mod:`neurogel.axoplasm.collocation`; the static and wave solvers live
in :mod:`neurogel.axoplasm.static` and :mod:`neurogel.axoplasm.waves`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from ..parameters import Dimensionless
from ..results import (
    MESSAGES,
    SolverResult,
    State,
    Status,
    bistable,
    bistable_note,
    classify,
    physical_kinds,
    provenance,
    threshold_bounds,
)
from .collocation import Resolution
from .static import StaticSolution, solve_static, static_branch
from .waves import ThresholdResult, WaveSolution, solve_travelling_wave, stalling_threshold

if TYPE_CHECKING:
    import xarray as xr

__all__ = [
    "StaticSolution", "solve_static", "static_branch", "ThresholdResult",
    "stalling_threshold", "WaveSolution", "solve_travelling_wave", "SteadyClassification",
    "classify_steady", "steady_rule", "velocity_force",
]


@dataclass(frozen=True)
class SteadyClassification(SolverResult):
    """State of the axoplasm under the load ``Q`` from its steady solutions.

    Attributes
    ----------
    state : State
        By :func:`neurogel.results.classify` for either ordering of ``Qmu`` and ``Q_s``:
        ``collapse``, ``static``, ``motile``, ``undecided`` (``Q`` within the solver's
        accuracy of ``Q_s``) or ``failed``.
    length : float
        Static length; ``inf`` when motile, 0 on collapse, NaN when failed or undecided.
    velocity : float
        Travelling-wave velocity when motile, 0 otherwise.
    Q_s : float
        Stalling threshold used.
    status, message : Status, str
        Outcome of the solves.
    """

    PHYSICAL = physical_kinds(lengths=("length",), velocities=("velocity",), loads=("Q_s",))

    state: State
    length: float
    velocity: float
    Q_s: float
    status: Status
    message: str


def steady_rule(p: Dimensionless, Q_s: float, res: Resolution | None = None) -> State:
    """The state rule :func:`neurogel.results.classify` at the load ``p.Q`` with a threshold
    ``Q_s`` from these solvers: a load within their accuracy of ``Q_s`` (the Newton
    tolerance ``res.tol``, relative to ``max(1, |Q_s|)``) is ``undecided``.

    Examples
    --------
    >>> steady_rule(Dimensionless(Q=0.05), 0.05 + 1e-12).value
    'undecided'
    """
    tol = (res or Resolution()).tol * max(1.0, abs(Q_s))
    return classify(p.Qmu, Q_s, p.Q, tol)


def with_bistable_note(c: SteadyClassification, p: Dimensionless, **opts: object
                       ) -> SteadyClassification:
    """``c`` with :func:`neurogel.results.bistable_note` added to its message where the
    motile state at ``p.Q`` is bistable (the unstable static state solved for its length)."""
    if c.state is not State.MOTILE or not bistable(p.Qmu, c.Q_s, p.Q):
        return c
    note = bistable_note(solve_static(p, **opts).length)
    return replace(c, message=f"{c.message} {note}")


def classify_steady(p: Dimensionless, Q_s: float | None = None,
                    V_guess: float | None = None,
                    **opts: object) -> SteadyClassification:
    """Collapse, static or motile at the load ``p.Q``, with the length or the velocity.

    Parameters
    ----------
    p : Dimensionless
        Parameters.
    Q_s : float, optional
        The stalling threshold at these ``(w, a, eps, Qc, Qmu)`` if already known (a sweep
        over ``Q`` computes it once); computed otherwise.
    V_guess : float, optional
        First velocity of the wave solve (a sweep passes that of the neighbouring motile
        point of its row: continuation in ``Q``).
    **opts
        :class:`~neurogel.axoplasm.collocation.Resolution` options.

    Notes
    -----
    Below both ``Qmu`` and ``Qc`` (so below ``Q_s``, :func:`neurogel.results.threshold_bounds`)
    the neurite shrinks at every length: collapse, without a threshold solve.  Otherwise the
    rule :func:`neurogel.results.classify` decides from ``Q_s``: the static state is solved
    for ``Qmu < Q < Q_s``, the travelling wave where the state is motile.  Where the static
    state is unstable (``Q_s < Q < Qmu``, :func:`neurogel.results.bistable`) the state is
    motile and the message gives the length below which a neurite collapses instead.  A
    load within the Newton tolerance of ``Q_s`` is ``undecided``.

    Examples
    --------
    >>> c = classify_steady(Dimensionless(eps=1e-3, Q=0.04))
    >>> c.state.value, round(c.length, 4)
    ('static', 0.4353)
    """
    if Q_s is not None and not math.isfinite(Q_s):
        raise ValueError(f"Q_s must be finite when given, got {Q_s!r}")
    lowest = threshold_bounds(p.Qmu, p.Qc)[0]
    if Q_s is None and p.Q <= lowest:  # below Q_s whatever eps: collapse, no threshold solve
        return SteadyClassification(State.COLLAPSE, 0.0, 0.0, math.nan, Status.SUCCESS,
                                    "Q <= min(Qmu, Qc) <= Q_s: the neurite shrinks at every "
                                    "length, collapse.")
    if Q_s is None:
        thr = stalling_threshold(p, **opts)
        if not thr.success:
            return SteadyClassification(State.FAILED, math.nan, math.nan, math.nan, thr.status,
                                        thr.message)
        Q_s = thr.Q_s
    state = steady_rule(p, Q_s, Resolution.from_options(**opts))
    if state is State.UNDECIDED:
        return SteadyClassification(State.UNDECIDED, math.nan, math.nan, Q_s, Status.SUCCESS,
                                    f"Q = {p.Q:.10g} is within the threshold solver's "
                                    f"accuracy of Q_s = {Q_s:.10g}: near-threshold, the side "
                                    "is not decided.")
    if state is State.COLLAPSE:
        return SteadyClassification(State.COLLAPSE, 0.0, 0.0, Q_s, Status.SUCCESS,
                                    "Q below Qmu and Q_s: no static state, collapse.")
    if state is State.STATIC:
        s = solve_static(p, **opts)
        if s.success:
            return SteadyClassification(State.STATIC, s.length, 0.0, Q_s, s.status, s.message)
        return SteadyClassification(State.FAILED, math.nan, math.nan, Q_s, s.status, s.message)
    wave = solve_travelling_wave(p, V_guess=V_guess, **opts)
    if not wave.success:
        return SteadyClassification(State.FAILED, math.nan, math.nan, Q_s, wave.status,
                                    wave.message)
    return with_bistable_note(SteadyClassification(State.MOTILE, math.inf, wave.velocity, Q_s,
                                                   wave.status, wave.message), p, **opts)


def velocity_force(p: Dimensionless, Q_values: ArrayLike, **opts: object) -> xr.Dataset:
    """Velocity-force and length-force relations of the full model over loads ``Q_values``.

    Returns
    -------
    xarray.Dataset
        Over ``Q``: ``wave_velocity`` (travelling-wave ``V(Q)``, negative below ``Q_s``),
        ``velocity`` (steady tip velocity: ``V`` when motile, 0 otherwise), ``length``
        (static length; 0 on collapse, ``inf`` when motile), ``state`` and ``status``.
        Attrs: both thresholds ``Q_mu`` and ``Q_s``, the parameters and provenance.

    Examples
    --------
    >>> ds = velocity_force(Dimensionless(eps=1e-3), [0.0, 0.04, 0.1])
    >>> [str(s) for s in ds.state.values]
    ['collapse', 'static', 'motile']
    """
    Q = np.atleast_1d(np.asarray(Q_values, dtype=float))
    if Q.ndim != 1 or Q.size == 0 or not np.all(np.isfinite(Q)):
        raise ValueError("Q_values must be a non-empty 1-d array of finite loads")
    thr = stalling_threshold(p, **opts)
    n = Q.size
    out = {k: np.full(n, np.nan) for k in ("wave_velocity", "velocity", "length")}
    state = np.empty(n, dtype=object)
    status = np.zeros(n, dtype=int)
    V_prev = None
    for i, q in enumerate(Q):
        pq = p.replace(Q=float(q))
        wave = solve_travelling_wave(pq, V_guess=V_prev, **opts)
        out["wave_velocity"][i] = wave.velocity
        V_prev = wave.velocity if wave.success else None
        if not thr.success:
            state[i], status[i] = State.FAILED.value, int(thr.status)
            continue
        motile = classify(p.Qmu, thr.Q_s, float(q)) is State.MOTILE
        c = classify_steady(pq, Q_s=thr.Q_s, **opts) if not motile or not wave.success \
            else SteadyClassification(State.MOTILE, math.inf, wave.velocity, thr.Q_s,
                                      wave.status, wave.message)
        state[i], status[i] = c.state.value, int(c.status)
        out["velocity"][i], out["length"][i] = c.velocity, c.length
    import xarray as xr

    ds = xr.Dataset({
        "wave_velocity": ("Q", out["wave_velocity"], {"long_name": "travelling-wave velocity"}),
        "velocity": ("Q", out["velocity"], {"long_name": "steady tip velocity"}),
        "length": ("Q", out["length"], {"long_name": "static length"}),
        "state": ("Q", state.astype(str)),
        "status": ("Q", status),
    }, coords={"Q": Q})
    ds.attrs.update(provenance(method="chebyshev_collocation", kind="velocity_force",
                               Q_mu=p.Qmu, Q_s=thr.Q_s, Q_s_status=int(thr.status),
                               Q_s_message=thr.message or MESSAGES[Status.SUCCESS],
                               **{f"param_{k}": float(v) for k, v in p.to_dict().items()}))
    return ds
