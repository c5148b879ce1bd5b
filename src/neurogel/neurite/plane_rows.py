"""Continuation along a row of a whole-neurite plane whose axoplasm changes from point to point.

In the planes of Figs. 6 and 8 a row varies an axoplasm group (``eps``, ``Qmu``, ``Qc`` or
``a``), so every point has its own stalling threshold, static state and travelling waves
(Sec. IV.A, :func:`neurogel.neurite.whole.solve_neurite_full`).  A :class:`PlaneRow` solves
them by Newton's method on the solvers' own collocation systems, each started from the
polynomial in the row's coordinate ``s`` (the group, or its logarithm for a group that is
positive by its range, :func:`neurogel.parameters.positive_by_range`) through the last
:data:`~neurogel.sweep.continuation.HISTORY` solutions of the consecutive points before it:

* the threshold ``Q_s``: the ``V = 0``, ``Q``-unknown system of
  :func:`~neurogel.axoplasm.waves.stalling_threshold` on the point's own domain and mesh
  (:func:`~neurogel.axoplasm.waves.threshold_system`), predicted node by node
  (:func:`~neurogel.sweep.continuation.predict_nodal`: the meshes of a row are graded
  alike), its chord steps started from the last factorisation on the same mesh (the point
  above, in a plane whose columns keep ``w``, ``a`` and ``eps``), kept when Newton converges
  within :data:`~neurogel.sweep.continuation.CONTINUED_FACTORISATIONS` factorisations (the
  point solver keeps any converged solve of that system);
* the static state at ``Q = Q_gc``: the static branch of a
  :class:`~neurogel.sweep.continuation.RowContinuation` followed in ``s``
  (``classify(..., at=s)``), with that class's acceptance rules;
* the travelling waves of the coupling equation: the wave branch of the point's own
  :class:`~neurogel.sweep.continuation.RowContinuation` (which continues them in ``Q`` within
  the point) started from the last waves of its neighbours
  (:meth:`~neurogel.sweep.continuation.RowContinuation.start_waves`), and the coupling itself
  from the tip load predicted by theirs (``solve_neurite_full(Q_guess=...)``).

A point whose axoplasm was met before in the block (a row along ``vp``, Fig. 7, or the point
above in a plane whose rows leave the axoplasm alone) shares that axoplasm's threshold and
continues its row in ``Q``, as the plane did before.  A point that does not continue the row
(another group changed: a new row of the block; or its neighbour failed) restarts the
branches, and every solve that is not kept is done by the point solver, whose solution
restarts its branch.  The states are decided by the thresholds as for a point solved alone
(:func:`neurogel.results.classify`), so the continuation changes the cost of a point, its
thresholds, lengths and velocities only within the solvers' tolerance (tests:
``tests/neurite/test_plane_rows.py``).

A *path* (``PlaneRow(None)``) is a row along which any group may change, each point's
coordinate given with it: the doses of a drug regimen
(:func:`neurogel.neurite.dose_response.dose_response` with ``continued=True``).

Examples
--------
>>> from neurogel.parameters import PAPER_DEFAULTS
>>> row, shared = PlaneRow("eps"), {}
>>> [row.solve(PAPER_DEFAULTS.replace(eps=e), shared).state.state.value
...  for e in (1e-3, 2e-3, 4e-3)]
['static', 'static', 'static']
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from ..axoplasm.collocation import NewtonResult, Resolution, SteadySystem, newton
from ..axoplasm.steady import SteadyClassification
from ..axoplasm.waves import ThresholdResult, threshold_newton, threshold_result, threshold_system
from ..parameters import Dimensionless, positive_by_range
from ..results import State, classify
from ..sweep.continuation import (
    CONTINUED_FACTORISATIONS,
    BranchSolution,
    RowContinuation,
    extended,
    lagrange_weights,
    predict_nodal,
)
from ..sweep.methods import threshold_key
from .whole import FullNeuriteResult, solve_neurite_full

__all__ = ["KEPT", "PlaneRow"]

#: What a plane keeps per distinct axoplasm ``(w, a, eps, Qc, Qmu)`` of a block: its
#: threshold and the row of its static states and waves in ``Q``.
Axoplasms = dict[tuple[float, ...], tuple[ThresholdResult, RowContinuation]]


#: Meshes (one per column of a plane) whose last threshold a :class:`PlaneRow` keeps, and
#: axoplasms whose threshold and rows it keeps (a solved axoplasm holds a few hundred kB).
KEPT = 64


@dataclass(frozen=True)
class _TipLoad:
    """The tip load ``Q`` of a motile point at the coordinate ``s`` of its row."""

    s: float
    Q: float


@dataclass(frozen=True)
class _Solved:
    """A converged threshold: its unknown vector and the factorisation of its last step."""

    z: NDArray[np.float64]
    factors: object | None


@dataclass(frozen=True)
class _PointBranches:
    """The ``row`` of :func:`~neurogel.neurite.whole.solve_neurite_full` at one point: its
    static state from ``static`` (at the coordinate ``at``), its waves from ``waves``."""

    static: RowContinuation
    waves: RowContinuation
    at: float | None

    def classify(self, p: Dimensionless, Q_s: float) -> SteadyClassification:
        if classify(p.Qmu, Q_s, p.Q) is State.STATIC:
            return self.static.classify(p, Q_s, self.at)
        return self.waves.classify(p, Q_s)

    def coupled_wave(self, p: Dimensionless, Q_s: float, load_slope: float, at: float
                     ) -> SteadyClassification | None:
        return self.waves.coupled_wave(p, Q_s, load_slope, at)


@dataclass
class PlaneRow:
    """The threshold, static and wave branches along the rows of ``axis`` of a plane.

    One object serves a block: its points in order, a row being consecutive points that
    differ in ``axis`` only.  :meth:`solve` is
    :func:`~neurogel.neurite.whole.solve_neurite_full` with the threshold computed once per
    distinct axoplasm of the block (``shared``), at a fraction of the cost.  With ``axis``
    None the points form one path: each continues the one before it, whatever groups
    change, at the coordinate ``at`` given to :meth:`solve`.
    """

    axis: str | None
    resolution: Resolution = field(default_factory=Resolution)
    _last: Dimensionless | None = field(default=None, init=False, repr=False)
    _thresholds: list[BranchSolution] = field(default_factory=list, init=False, repr=False)
    _on_mesh: dict[float, _Solved] = field(default_factory=dict, init=False, repr=False)
    _static: RowContinuation = field(default_factory=RowContinuation, init=False, repr=False)
    _waves: list[BranchSolution] = field(default_factory=list, init=False, repr=False)
    _tip_loads: list[_TipLoad] = field(default_factory=list, init=False, repr=False)

    def solve(self, p: Dimensionless, shared: Axoplasms, at: float | None = None
              ) -> FullNeuriteResult:
        """The whole neurite at ``p`` (``p.Q`` ignored); ``shared`` holds the thresholds and
        rows of the axoplasms met last in the block (updated: at most :data:`KEPT`); ``at``
        is the point's coordinate along a path (``axis`` None), unused on a row."""
        s = self._advance(p, at)
        key = threshold_key(p)
        fresh = key not in shared
        # the axoplasms met last are kept (a row's, the row above's), at most KEPT of them
        shared[key] = shared.pop(key) if not fresh \
            else (self._threshold(p, s), RowContinuation(self.resolution))
        while len(shared) > KEPT:
            del shared[next(iter(shared))]
        threshold, waves = shared[key]
        if fresh and self._waves and threshold.success:
            waves.start_waves(p, self._waves, s)
        # a repeated axoplasm continues its own row in Q; a new one the plane's row in s
        branches = _PointBranches(self._static, waves, s) if fresh \
            else _PointBranches(waves, waves, None)
        # a failed threshold is left to solve_neurite_full, which reports it as alone
        r = solve_neurite_full(p, Q_s=threshold.Q_s if threshold.success else None,
                               row=branches, Q_guess=self._tip_load(s))
        self._keep(r, waves if fresh else None, s)
        return r

    def restart(self) -> None:
        """Forget the branches: the next point is solved alone."""
        self._last = None
        self._thresholds.clear()
        self._waves.clear()
        self._tip_loads.clear()
        self._static = RowContinuation(self.resolution)

    def _tip_load(self, s: float) -> float | None:
        """The tip load of the motile state at ``s`` predicted by the polynomial through
        those of the motile points before it (None when there are none)."""
        if not self._tip_loads:
            return None
        weights = lagrange_weights([t.s for t in self._tip_loads], s)
        return sum(w * t.Q for w, t in zip(weights, self._tip_loads, strict=True))

    def _advance(self, p: Dimensionless, at: float | None) -> float:
        """The coordinate of ``p`` along its row, restarting the branches when ``p`` does
        not continue the row of the point before it (on a path, ``at``: every point
        continues it)."""
        if self.axis is None:
            if at is None or not math.isfinite(at):
                raise ValueError(f"a point of a path needs a finite coordinate, got {at!r}")
            self._last = p
            return at
        last, self._last = self._last, p
        if last is not None and any(getattr(p, n) != getattr(last, n)
                                    for n in Dimensionless.names() if n not in ("Q", self.axis)):
            self.restart()
            self._last = p
        value = getattr(p, self.axis)
        return math.log(value) if positive_by_range(self.axis) else value

    def _threshold(self, p: Dimensionless, s: float) -> ThresholdResult:
        """``Q_s`` at ``p``: continued from the row's thresholds (or, first in its row, from
        the last threshold on the same mesh), or by the point solver."""
        res = self.resolution
        system = threshold_system(p, res)
        # the last solve on the same mesh (the point above in a plane whose columns keep
        # w, a and eps, which set the mesh) gives the chord steps their factorisation
        above = self._on_mesh.get(system.mesh.beta)
        start = predict_nodal(self._thresholds, s) if self._thresholds \
            else above.z if above is not None else None
        if start is not None:  # the plane keeps Q_s, not the residual norm at it
            r = newton(system, start, tol=res.tol,
                       max_iter=min(CONTINUED_FACTORISATIONS, res.max_iter),
                       factors=above.factors if above is not None else None,
                       final_residual=False)
            if r.status.success:
                self._thresholds[:] = extended(self._thresholds,
                                               BranchSolution(s, system.mesh, r.z))
                self._keep_on_mesh(system, r)
                return threshold_result(system, r)
        r = threshold_newton(system, res)
        self._thresholds[:] = [BranchSolution(s, system.mesh, r.z)] if r.status.success \
            else []
        if r.status.success:
            self._keep_on_mesh(system, r)
        return threshold_result(system, r)

    def _keep_on_mesh(self, system: SteadySystem, r: NewtonResult) -> None:
        """Keep ``r`` as the last threshold solved on its mesh (at most
        :data:`KEPT` meshes, the oldest dropped)."""
        self._on_mesh.pop(system.mesh.beta, None)
        self._on_mesh[system.mesh.beta] = _Solved(r.z, r.factors)
        if len(self._on_mesh) > KEPT:
            del self._on_mesh[next(iter(self._on_mesh))]

    def _keep(self, r: FullNeuriteResult, waves: RowContinuation | None, s: float) -> None:
        """Keep the point's tip load, and its last wave when its axoplasm is new
        (``waves``), for its neighbours; a point that is not motile breaks the branches it
        does not continue."""
        state = r.state.state
        if state is State.MOTILE:
            self._tip_loads[:] = extended(self._tip_loads, _TipLoad(s, r.state.Q_tip))
            last = waves.last_wave if waves is not None else None
            if last is not None:
                self._waves[:] = extended(self._waves, BranchSolution(s, last.mesh, last.z))
        else:
            self._waves.clear()
            self._tip_loads.clear()
        if state is not State.STATIC and waves is not None:
            self._static = RowContinuation(self.resolution)
        if state is State.FAILED:
            self.restart()

