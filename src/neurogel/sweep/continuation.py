"""The full model's steady states continued along one row of a sweep.

A row of a sweep varies the tip load ``Q`` alone, so its static points lie on one branch of
static states (Eq. static_syst) and its motile points on one branch of travelling waves.  A
:class:`RowContinuation` solves each point of a branch by Newton's method
(:func:`neurogel.axoplasm.collocation.newton`) on the collocation system of
:mod:`neurogel.axoplasm.collocation`, started from the polynomial in ``Q`` through the last
:data:`HISTORY` solutions of the branch (a static branch needs two, a wave branch one), so
that a point costs one or two factorisations instead of a solve from the eps -> 0 state or
the layer iterate.

A continued solution is kept only when Newton converges within
:data:`CONTINUED_FACTORISATIONS` factorisations and the solution lies where the point solvers
of :mod:`neurogel.axoplasm.steady` would keep theirs:

* a static length shorter than the truncated semi-infinite domain, ``n_widths / k`` with the
  far-field decay rate ``k`` at ``V = 0``, on a mesh graded for a length within a factor
  :data:`neurogel.axoplasm.static.REMESH_FACTOR` of it (the branch moves to a mesh graded
  for the predicted length before the solve, and for the solved length after it, as
  :func:`~neurogel.axoplasm.steady.solve_static` re-meshes);
* a wave whose domain spans about ``n_widths`` decay lengths at its velocity
  (:func:`neurogel.axoplasm.waves.domain_settled`, the acceptance rule of
  :func:`~neurogel.axoplasm.steady.solve_travelling_wave`),
  on a domain and mesh chosen, as that solver chooses them, from the velocity of the
  previous point.

A branch may also be followed along another coordinate than ``Q`` (``classify(..., at=s)``,
:meth:`RowContinuation.start_waves`): the rows of the whole-neurite planes, whose axoplasm
changes from point to point (:mod:`neurogel.neurite.plane_rows`).  The motile whole
neurite is a wave whose tip load follows its velocity (:meth:`RowContinuation.coupled_wave`,
the growth cone's law in the system): it is continued on the same branch, and joins it at
its own load.

Any other point is solved by the point solver (:func:`~neurogel.axoplasm.steady.solve_static`,
or :func:`~neurogel.axoplasm.steady.solve_travelling_wave` started from the previous velocity)
and its solution restarts the branch.  The states themselves are decided before any solve, by
the row's stalling threshold (:func:`neurogel.results.classify`): continuation changes the
cost of a point, never its state, and its length or velocity only within the solver
tolerance (tests: ``tests/sweep/test_continuation.py``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol, TypeVar

import numpy as np
from numpy.typing import NDArray

from ..axoplasm.collocation import (
    NewtonResult,
    Resolution,
    SteadySystem,
    Unknown,
    far_field_decay_rate,
    layer_guess,
    newton,
    tip_scale,
)
from ..axoplasm.mesh import ChebyshevMesh
from ..axoplasm.static import REMESH_FACTOR
from ..axoplasm.steady import (
    StaticSolution,
    SteadyClassification,
    classify_steady,
    solve_static,
)
from ..axoplasm.waves import domain_settled, wave_system
from ..parameters import Dimensionless
from ..results import State, classify

__all__ = ["CONTINUED_FACTORISATIONS", "HISTORY", "SEPARATION", "BranchSolution",
           "RowContinuation", "extended", "lagrange_weights", "predict", "predict_nodal"]

Array = NDArray[np.float64]

#: Factorisations a continued Newton solve may use before the point solver takes over.
CONTINUED_FACTORISATIONS = 3

#: Solutions of a branch that the prediction of the next one interpolates.
HISTORY = 3


@dataclass(frozen=True)
class BranchSolution:
    """A converged point of a branch: its coordinate along the branch (the load ``Q`` on a
    row of a sweep) and its unknown vector on ``mesh``."""

    s: float
    mesh: ChebyshevMesh
    z: Array


def _on_mesh(b: BranchSolution, mesh: ChebyshevMesh) -> Array:
    """The fields of ``b`` interpolated onto ``mesh`` (same ``y = x / l``), scalar kept."""
    if b.mesh is mesh:
        return b.z
    m = b.mesh.n + 1
    fields = b.mesh.interpolate(b.z[:3 * m].reshape(3, m).T, mesh.y)
    return np.concatenate([fields.T.ravel(), b.z[-1:]])


#: Solutions of a branch closer than this (relative to ``1 + |s|``) to a newer one are
#: dropped: the polynomial through nearly equal coordinates would amplify their round-off.
SEPARATION = 1e-6


class _AtCoordinate(Protocol):
    """Anything a branch keeps: it has a coordinate ``s`` along the branch."""

    @property
    def s(self) -> float: ...


BranchPoint = TypeVar("BranchPoint", bound=_AtCoordinate)


def extended(history: list[BranchPoint], b: BranchPoint) -> list[BranchPoint]:
    """The last points of ``history`` followed by ``b``, :data:`HISTORY` at most; those
    within :data:`SEPARATION` of ``b`` (a load that a coupling tries again, or its last
    secant steps) give way to it, so that the prediction stays well conditioned."""
    kept = [old for old in history if abs(old.s - b.s) > SEPARATION * (1.0 + abs(b.s))]
    return [*kept[len(kept) + 1 - HISTORY:], b]


def lagrange_weights(at: Sequence[float], s: float) -> list[float]:
    """Weights at ``s`` of the polynomial through values at the coordinates ``at``.

    Examples
    --------
    >>> lagrange_weights([0.0, 1.0], 2.0)
    [-1.0, 2.0]
    """
    return [math.prod((s - at[k]) / (at[j] - at[k]) for k in range(len(at)) if k != j)
            for j in range(len(at))]


def predict_nodal(history: list[BranchSolution], s: float) -> Array:
    """The polynomial through the unknown vectors of ``history`` at the coordinate ``s``,
    node by node: on meshes of one degree whose grading follows the solutions (the meshes
    built for each point of a row of axoplasms), the fields at the same node vary smoothly
    along the row, and no interpolation is needed."""
    out = np.zeros_like(history[-1].z)
    for weight, b in zip(lagrange_weights([b.s for b in history], s), history,
                             strict=True):
        out += weight * b.z
    return out


def predict(history: list[BranchSolution], mesh: ChebyshevMesh, s: float) -> Array:
    """The polynomial through the solutions of ``history`` (at most :data:`HISTORY`) at the
    coordinate ``s``, on ``mesh`` (Lagrange form; the fields of each solution are taken at
    the same ``y = x / l``, whatever its length)."""
    combined: dict[int, tuple[BranchSolution, Array]] = {}  # one interpolation per mesh
    for weight, b in zip(lagrange_weights([b.s for b in history], s), history,
                             strict=True):
        first, z = combined.get(id(b.mesh), (b, np.zeros_like(b.z)))
        combined[id(b.mesh)] = (first, z + weight * b.z)
    out = np.zeros_like(history[-1].z)
    for first, z in combined.values():
        out += _on_mesh(BranchSolution(first.s, first.mesh, z), mesh)
    return out


@dataclass
class RowContinuation:
    """The static and travelling-wave branches of one row, each point started from the last.

    One object serves one row: the points of a row with the same ``(w, a, eps, Qc, Qmu)``,
    given in any order of ``Q`` (a grid row gives them in order, where the prediction is
    best).
    :meth:`classify` is :func:`~neurogel.axoplasm.steady.classify_steady` with the row's
    stalling threshold, at a fraction of its cost.

    The static branch may also follow a row along which the axoplasm changes (a row of a
    whole-neurite plane, :mod:`neurogel.neurite.plane_rows`): ``classify(..., at=s)`` then
    predicts in the row's coordinate ``s`` instead of ``Q``, and the mesh follows the tip
    scale of each point.  :meth:`start_waves` starts the wave branch from the waves of
    neighbouring axoplasms.

    Examples
    --------
    >>> row = RowContinuation()
    >>> p = Dimensionless(w=0.1, a=0.1, eps=1e-3, Qc=0.3, Qmu=0.0)
    >>> [row.classify(p.replace(Q=Q), Q_s=0.0274479).state.value for Q in (-0.01, 0.01, 0.05)]
    ['collapse', 'static', 'motile']
    """

    resolution: Resolution = field(default_factory=Resolution)
    #: The static branch's last solutions, and its mesh with the length and the tip scale it
    #: is graded for.
    _static: list[BranchSolution] = field(default_factory=list, init=False, repr=False)
    _static_mesh: tuple[ChebyshevMesh, float, float] | None = field(default=None, init=False,
                                                                    repr=False)
    #: The wave branch's last solutions, its mesh and domain length, the factorisation of its
    #: last solve (the next continued solve starts from it: same mesh and domain) and its
    #: last velocity; ``_started`` when its one solution is a prediction of
    #: :meth:`start_waves`, not a solve.
    _waves: list[BranchSolution] = field(default_factory=list, init=False, repr=False)
    _wave_domain: tuple[ChebyshevMesh, float] | None = field(default=None, init=False,
                                                             repr=False)
    _wave_factors: object | None = field(default=None, init=False, repr=False)
    _velocity: float | None = field(default=None, init=False, repr=False)
    _started: bool = field(default=False, init=False, repr=False)

    def classify(self, p: Dimensionless, Q_s: float, at: float | None = None
                 ) -> SteadyClassification:
        """Collapse, static or motile at the load ``p.Q`` given the row's threshold ``Q_s``,
        with the static length or the wave velocity (the result of
        :func:`~neurogel.axoplasm.steady.classify_steady`).

        ``at`` is the point's coordinate along the row when the row is not one of loads
        (default ``p.Q``)."""
        state = classify(p.Qmu, Q_s, p.Q)  # the solves; the answer's rule is steady_rule's
        s = p.Q if at is None else at
        if state is State.STATIC:
            return self._static_point(p, Q_s, s)
        if state is State.MOTILE:
            return self._wave_point(p, Q_s, s)
        return classify_steady(p, Q_s=Q_s)

    @property
    def last_wave(self) -> BranchSolution | None:
        """The last wave solved on this row (coordinate ``Q``), None when there is none."""
        return self._waves[-1] if self._waves and not self._started else None

    def start_waves(self, p: Dimensionless, history: list[BranchSolution], at: float) -> None:
        """Start the wave branch at the axoplasm of ``p`` from the waves ``history`` of its
        neighbours along a row (coordinates ``s``), predicted at ``at``.

        The prediction (:func:`predict_nodal`: the neighbours' meshes are graded as this
        one) sets the velocity, and so the domain and mesh that the point solver builds from
        it; the first continued solve starts from the predicted fields and is kept,
        as any other, only where the point solver would keep its own.
        """
        z = predict_nodal(history, at)
        V = float(z[-1])
        system = wave_system(p, self.resolution, V)
        self._waves[:] = [BranchSolution(p.Q, system.mesh, z)]
        self._wave_domain = (system.mesh, system.length)
        self._wave_factors, self._velocity, self._started = None, V, True

    # ------------------------------------------------------------------------- static
    def _static_point(self, p: Dimensionless, Q_s: float, at: float) -> SteadyClassification:
        longest = self.resolution.n_widths / far_field_decay_rate(p, 0.0)
        if len(self._static) >= 2 and self._static_mesh is not None:
            solved = self._continue_static(p, longest, at)
            if solved is not None:
                system, r = solved
                return SteadyClassification(State.STATIC, system.split(r.z).length, 0.0, Q_s,
                                            r.status, r.message)
        s = solve_static(p, **self._options())
        if s.success and s.mesh is not None:
            self._restart_static(p, s, at)
            return SteadyClassification(State.STATIC, s.length, 0.0, Q_s, s.status, s.message)
        self._static.clear()
        return SteadyClassification(State.FAILED, math.nan, math.nan, Q_s, s.status, s.message)

    def _continue_static(self, p: Dimensionless, longest: float, at: float
                         ) -> tuple[SteadySystem, NewtonResult] | None:
        mesh, graded_for, tip = self._static_mesh  # type: ignore[misc]
        z0 = predict(self._static, mesh, at)
        predicted = math.exp(z0[-1])
        if abs(math.log(predicted / graded_for)) >= math.log(REMESH_FACTOR) \
                or tip != tip_scale(p, 0.0):
            mesh, graded_for, _ = self._regrade(p, predicted)
            z0 = predict(self._static, mesh, at)
        system = SteadySystem(p, mesh, Unknown.LENGTH)
        r = self._newton(system, z0, max_theta_step=1.0)
        if r is None:
            return None
        length = system.split(r.z).length
        if abs(math.log(length / graded_for)) >= math.log(REMESH_FACTOR):
            mesh, _, _ = self._regrade(p, length)
            moved = _on_mesh(BranchSolution(at, system.mesh, r.z), mesh)
            system = SteadySystem(p, mesh, Unknown.LENGTH)
            r = self._newton(system, moved, max_theta_step=1.0)
            if r is None:
                return None
            length = system.split(r.z).length
        if not length < longest:
            return None
        self._static[:] = extended(self._static, BranchSolution(at, system.mesh, r.z))
        return system, r

    def _restart_static(self, p: Dimensionless, s: StaticSolution, at: float) -> None:
        """Add the point solver's solution ``s`` to the branch and grade the mesh for it."""
        assert s.mesh is not None
        system = SteadySystem(p, s.mesh, Unknown.LENGTH)
        z = system.pack(np.log(s.rho), s.v, s.v_mu * s.rho, s.length, 0.0, p.dQ)
        self._static[:] = extended(self._static, BranchSolution(at, s.mesh, z))
        self._regrade(p, s.length)

    def _regrade(self, p: Dimensionless, length: float) -> tuple[ChebyshevMesh, float, float]:
        """Move the static branch to a mesh graded for ``length`` at the tip scale of ``p``
        (the static solver's mesh for that length), its solutions interpolated onto it."""
        tip = tip_scale(p, 0.0)
        mesh = ChebyshevMesh.for_length(self.resolution.n, length, tip)
        self._static[:] = [BranchSolution(b.s, mesh, _on_mesh(b, mesh)) for b in self._static]
        self._static_mesh = (mesh, length, tip)
        return self._static_mesh

    # -------------------------------------------------------------------------- waves
    def coupled_wave(self, p: Dimensionless, Q_s: float, load_slope: float, at: float
                     ) -> SteadyClassification | None:
        """The wave whose tip load follows its velocity, ``Q = p.Q + load_slope V``
        (:class:`~neurogel.axoplasm.collocation.SteadySystem`: the axoplasm coupled to a
        growth cone), continued from the branch predicted at the load ``at``, or from the
        point solver's first pass at the branch's last velocity.

        The solution joins the branch at its own load.  None when neither solve is kept
        (a branch continued in ``Q`` then solves the coupling point by point).
        """
        return self._continued_wave(p, Q_s, at, load_slope)

    def _wave_point(self, p: Dimensionless, Q_s: float, at: float) -> SteadyClassification:
        c = self._continued_wave(p, Q_s, at, 0.0)
        if c is not None:
            return c
        self._waves.clear()
        self._wave_domain, self._wave_factors, self._started = None, None, False
        c = classify_steady(p, Q_s=Q_s, V_guess=self._velocity, **self._options())
        if c.state is State.MOTILE:
            self._velocity = c.velocity
        return c

    def _continued_wave(self, p: Dimensionless, Q_s: float, at: float, load_slope: float
                        ) -> SteadyClassification | None:
        """The wave continued from the branch predicted at ``at``, else from the point
        solver's first pass at the last velocity (its iterate kept); None when neither is
        kept.  A kept wave joins the branch at ``at``, or with a load that follows the
        velocity (``load_slope``) at its own load."""
        def joins_at(r: NewtonResult) -> float:
            return at if load_slope == 0.0 else p.Q + load_slope * float(r.z[-1])

        if self._waves and self._wave_domain is not None:
            mesh, domain = self._wave_domain
            system = SteadySystem(p, mesh, Unknown.VELOCITY, length=domain,
                                  load_slope=load_slope)
            r = self._newton(system, predict(self._waves, mesh, at),
                             factors=self._wave_factors)
            if r is not None and self._keeps_wave(p, domain, r):
                return self._wave_result(p, Q_s, system, r, joins_at(r))
        if self._velocity is not None:
            V = self._velocity
            system = wave_system(p, self.resolution, V, load_slope)
            r = newton(system, layer_guess(system, system.length, V, system.dQ_at(V)),
                       tol=self.resolution.tol, max_iter=self.resolution.max_iter)
            if r.status.success and self._keeps_wave(p, system.length, r):
                self._waves.clear()
                return self._wave_result(p, Q_s, system, r, joins_at(r))
        return None

    def _keeps_wave(self, p: Dimensionless, domain: float, r: NewtonResult) -> bool:
        return domain_settled(p, domain, float(r.z[-1]), self.resolution.n_widths)

    def _wave_result(self, p: Dimensionless, Q_s: float, system: SteadySystem,
                     r: NewtonResult, at: float) -> SteadyClassification:
        V = float(r.z[-1])
        if self._started:  # the prediction that started the branch is no solution: drop it
            self._waves.clear()
            self._started = False
        self._waves[:] = extended(self._waves, BranchSolution(at, system.mesh, r.z))
        self._wave_domain = (system.mesh, system.length)
        self._wave_factors = r.factors
        self._velocity = V
        return SteadyClassification(State.MOTILE, math.inf, V, Q_s, r.status, r.message)

    # ------------------------------------------------------------------------ helpers
    def _newton(self, system: SteadySystem, z0: Array, max_theta_step: float = math.inf,
                factors: object | None = None) -> NewtonResult | None:
        """A continued solve (from ``factors``, a neighbour's factorisation on the same
        mesh, when given): its result when it converged, None otherwise (the branch keeps
        the solution, not its residual norm)."""
        r = newton(system, z0, tol=self.resolution.tol,
                   max_iter=min(CONTINUED_FACTORISATIONS, self.resolution.max_iter),
                   max_theta_step=max_theta_step, factors=factors, final_residual=False)
        return r if r.status.success else None

    def _options(self) -> dict[str, object]:
        res = self.resolution
        return {"n": res.n, "n_widths": res.n_widths, "tol": res.tol, "max_iter": res.max_iter}
