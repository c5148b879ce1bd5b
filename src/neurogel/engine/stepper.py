"""Stiffly accurate ESDIRK steps for the index-1 DAE ``M z' = f(z)`` (Python reference).

One step of size ``h`` from ``y_n`` with the tableau ``(A, c, E)`` of
:mod:`neurogel.engine.tableaus` (``trbdf2`` or ``esdirk3``): ``F_1`` is the derivative
at ``y_n`` (the last stage of the previous step), and for ``i = 2..s``

    M (z_i - y_n - h sum_{j<i} a_ij F_j) = h gamma f(z_i),   F_i = (z_i - psi_i) / (h gamma)

on the differential rows, the algebraic rows solved exactly at every stage; ``y_{n+1} = z_s``
(stiff accuracy).  All stages share the Newton matrix ``M - h gamma J`` (one bordered banded
LU per step size, :mod:`neurogel.engine.linalg`).  The error estimate
``e = h sum_j E_j F_j`` is filtered as ``(M - h gamma J)^{-1} M e`` so that stiff components
are not over-estimated.  Any linear invariant ``c^T M z`` with ``c^T f = 0`` is preserved
up to round-off because the Newton corrections satisfy ``c^T M dz = -c^T (residual)``
exactly.  :class:`ReferenceStepper` is the readable reference of the compiled loop of
:mod:`neurogel.engine.compiled`, and the path of a model without compiled kernels.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy import sparse
from scipy.sparse.linalg import spsolve

from ..results import Status
from .protocol import BorderedBandModel
from .tableaus import Tableau

__all__ = ["ReferenceStepper", "StepStats", "StepOutcome", "ADVANCE_STEP",
           "ADVANCE_COLLAPSE", "ADVANCE_MAX_STEPS", "ADVANCE_UNDERFLOW",
           "ADVANCE_FIXED_FAILED", "FAILURE_STATUS", "consistent_state", "interpolate_tip",
           "next_step_factor", "rms_norm"]

Array = NDArray[np.float64]

#: The status of a run that a stepper's failure reason ends.
FAILURE_STATUS = {"non-finite": Status.NON_FINITE, "density": Status.DENSITY_OUT_OF_RANGE,
                  "newton": Status.CONVERGENCE_FAILURE, "error": Status.STEP_UNDERFLOW}

# Newton stops when the estimated remaining error of a stage is below NEWTON_KAPPA times the
# tolerance (the usual 0.1 of stiff codes: the error estimate is then off by at most a tenth).
# The compiled loop freezes these two at compilation and its numba cache is keyed on
# compiled.py alone: a change here must come with a change there (its note below the imports).
NEWTON_MAX_ITER = 6
NEWTON_KAPPA = 0.1
# what :meth:`ReferenceStepper.advance` (and its compiled twin) stopped for
ADVANCE_STEP = 0            # an accepted step that the controller must look at
ADVANCE_COLLAPSE = 1        # an accepted step that took l below the collapse length
ADVANCE_MAX_STEPS = -1      # more attempts than allowed
ADVANCE_UNDERFLOW = -2      # the step fell below h_min (``reason`` says why)
ADVANCE_FIXED_FAILED = -3   # a fixed step failed with a fresh Jacobian


@dataclass
class StepStats:
    """Work counters of a run."""

    steps: int = 0
    rejected: int = 0
    newton_failures: int = 0
    jacobians: int = 0
    factorizations: int = 0
    rhs_evaluations: int = 0
    newton_iterations: int = 0
    regrids: int = 0

    def to_dict(self) -> dict[str, int]:
        """Plain mapping."""
        return dict(self.__dict__)


@dataclass
class StepOutcome:
    """Result of one attempted step: ``accepted`` with ``y``, ``F`` and ``error`` (norm)."""

    accepted: bool
    y: Array | None = None
    F: Array | None = None
    error: float = math.inf
    reason: str = ""
    newton_rate: float = 0.0
    stage: Array | None = None


@dataclass
class ReferenceStepper:
    """Stepper state: the model (any :class:`~neurogel.engine.protocol.BorderedBandModel`:
    the axoplasm's discretisation or the motor model's), the tableau, tolerances, the current
    Jacobian and its LU, the current state and the last accepted step."""

    disc: BorderedBandModel
    rtol: float
    atol: float
    tableau: Tableau
    stats: StepStats = field(default_factory=StepStats)
    jac: sparse.csc_matrix | None = None
    jac_fresh: bool = False
    _lu: object | None = None
    _lu_h: float = math.nan
    _theta: float = 0.5
    _history: tuple[Array, Array, float] | None = None   # (y, F, h) of the last step
    _steady_lu: object | None = None                     # of the last steady_step
    z: Array = field(default_factory=lambda: np.zeros(0))       # current state
    F: Array = field(default_factory=lambda: np.zeros(0))       # its stage derivative
    t: float = 0.0
    h: float = 0.0                                              # next step size
    z_old: Array = field(default_factory=lambda: np.zeros(0))   # start of the last step
    stage: Array = field(default_factory=lambda: np.zeros(0))   # V at its stages
    t_old: float = 0.0
    l_old: float = 0.0
    reason: str = ""                                            # of the last rejection
    attempts: int = 0

    # ------------------------------------------------------------------ norms
    def weights(self, y: Array) -> Array:
        """Error weights ``atol_k + rtol |y_k|`` in the natural scale of each unknown
        (:meth:`~neurogel.engine.protocol.BorderedBandModel.error_weights` of the model)."""
        return self.disc.error_weights(y, self.rtol, self.atol)

    def evaluate(self, z: Array) -> Array:
        """``f(z)`` with counting."""
        self.stats.rhs_evaluations += 1
        return self.disc.rhs(z)

    def refresh_jacobian(self, y: Array, f: Array | None = None,
                         computed: sparse.csc_matrix | None = None) -> None:
        """Recompute ``J`` at ``y`` (and drop the LU); ``computed``: a Jacobian already
        computed there (without ``f``), taken and counted as if computed here."""
        self._theta = 0.5
        self.jac = self.disc.jacobian(y, f) if computed is None else computed
        self.stats.jacobians += 1
        self.stats.rhs_evaluations += self.disc.n_colors + (f is None)
        self.jac_fresh = True
        self._lu = None

    def _factor(self, h: float) -> object:
        if self._lu is None or self._lu_h != h:
            assert self.jac is not None
            self._lu = self.disc.newton_factor(self.jac, h * self.tableau.gamma)
            self._lu_h = h
            self.stats.factorizations += 1
        return self._lu

    # ------------------------------------------------------------------ Newton
    def _solve_stage(self, guess: Array, psi: Array, h: float, wgt: Array
                     ) -> tuple[Array | None, str, float]:
        """Solve ``M (z - psi) - h gamma f(z) = 0``; returns ``(z, reason, rate)``."""
        d = self.disc
        try:
            lu = self._factor(h)
        except np.linalg.LinAlgError:
            return None, "newton", 0.0          # a singular Newton matrix: a smaller step
        z = guess.copy()
        mass = d.mass
        hg = h * self.tableau.gamma
        prev = math.inf
        rate = 0.0
        for it in range(NEWTON_MAX_ITER):
            reason = d.admissible(z)
            if reason:
                return None, reason, rate
            res = mass * (z - psi) - hg * self.evaluate(z)
            dz = -lu.solve(res)
            self.stats.newton_iterations += 1
            z = z + dz
            norm = rms_norm(dz, wgt, d.N, d.per_cell)
            if not math.isfinite(norm):
                return None, "non-finite", rate
            if it > 0:
                rate = norm / prev
                if rate >= 0.9:
                    return None, "newton", rate
                self._theta = max(rate, 0.01)
                if rate / (1.0 - rate) * norm < NEWTON_KAPPA:
                    break
            elif self._theta / (1.0 - self._theta) * norm < NEWTON_KAPPA:
                break               # the contraction of the previous stage vouches for it
            prev = norm
        else:
            return None, "newton", rate
        reason = d.admissible(z)
        return (None, reason, rate) if reason else (z, "", rate)

    # ------------------------------------------------------------------ one step
    def attempt(self, y: Array, F1: Array, h: float) -> StepOutcome:
        """Try one step of size ``h`` from ``y`` with stage derivative ``F1``.

        Stage guesses: the first implicit stage extrapolates the previous step (second
        order); the later ones interpolate the stages already solved
        (:func:`_stage_guess`).
        """
        d, tab = self.disc, self.tableau
        diff = d.differential
        wgt = self.weights(y)
        hg = h * tab.gamma
        A, c = tab.A, tab.c
        Fs, zs = [F1], [y]
        rate = 0.0
        for i in range(1, tab.stages):
            psi = np.where(diff, y + h * sum(A[i, j] * Fs[j] for j in range(i)), 0.0)
            if i == 1:
                s = c[1] * h
                guess = np.where(diff, y + s * F1, y)
                if self._history is not None and self._history[0].size == y.size:
                    y_prev, F_prev, h_prev = self._history
                    dF = (F1 - F_prev) / h_prev
                    dalg = (y - y_prev) / h_prev
                    guess = np.where(diff, guess + 0.5 * s * s * dF, y + s * dalg)
            else:
                guess = _stage_guess(i, c, h, zs, Fs, diff)
            z, reason, rate_i = self._solve_stage(guess, psi, h, wgt)
            rate = max(rate, rate_i)
            if z is None:
                return StepOutcome(False, reason=reason, newton_rate=rate_i)
            zs.append(z)
            Fs.append(np.where(diff, (z - psi) / hg, 0.0))
        est = h * sum(e * F for e, F in zip(tab.E, Fs, strict=True))
        filtered = self._lu.solve(d.mass * est)  # type: ignore[attr-defined]
        error = rms_norm(filtered, self.weights(zs[-1]), d.N, d.per_cell, diff)
        if not math.isfinite(error):
            return StepOutcome(False, reason="non-finite")
        return StepOutcome(error <= 1.0, zs[-1], Fs[-1], error,
                           "" if error <= 1.0 else "error", rate,
                           np.array([zk[d.iV] for zk in zs]))

    # ------------------------------------------------------------------ controller
    def start(self, z: Array, F: Array, t: float, h: float,
              jacobian: sparse.csc_matrix | None = None) -> None:
        """Set the state, its stage derivative, the time and the next step size; drop the
        step history and compute the Jacobian at ``z`` (or take ``jacobian``, see
        :meth:`refresh_jacobian`)."""
        self.z, self.F, self.t, self.h = z, F, t, h
        self._history = None
        self.refresh_jacobian(z, computed=jacobian)

    def consistent(self, z: Array) -> tuple[Array, bool]:
        """``z`` with its algebraic unknowns solved for, and whether that succeeded."""
        return consistent_state(self.disc, z)

    def steady_step(self, z: Array, H: float) -> tuple[Array, bool]:
        """One pseudo-transient Newton step towards a steady state: ``(z + dz, ok)``
        with ``(M - H J(z)) dz = H f(z)`` (see :mod:`neurogel.axoplasm.polish`)."""
        f = self.disc.rhs(z)
        try:
            self._steady_lu = self.disc.newton_factor(self.disc.jacobian(z, f), H)
            dz = self._steady_lu.solve(H * f)
        except np.linalg.LinAlgError:
            return z, False
        return z + dz, bool(np.all(np.isfinite(dz)))

    def shift_invert(self, x: Array) -> Array:
        """``(M - H J)^{-1} M x`` with the factors of the last :meth:`steady_step`."""
        return self._steady_lu.solve(self.disc.mass * x)

    def regrid(self, disc: BorderedBandModel, z: Array) -> bool:
        """Continue on a new discretisation from ``z`` remapped onto it: solve for its
        algebraic unknowns and restart there (same time and step size; the counters go
        on).  False when the algebraic unknowns could not be solved for."""
        self.stats.regrids += 1
        self.disc = disc
        jac = disc.jacobian(z)
        z, ok = consistent_state(disc, z, jac)
        if not ok:
            self.z = z
            return False
        # the Jacobian at the remapped state (that the consistent solve used) starts the run
        self.start(z, np.where(disc.differential, disc.rhs(z), 0.0), self.t, self.h, jac)
        return True

    def advance(self, target: float, next_check: float, collapse: float, l_low: float,
                l_high: float, h_min: float, h_max: float, fixed_step: float | None,
                max_steps: int) -> int:
        """Take steps until one needs the caller; returns an ``ADVANCE_*`` code.

        Steps are clipped to end exactly at ``target``.  The loop returns after an accepted
        step that reaches ``target``, passes ``next_check`` or takes ``l`` out of
        ``[l_low, l_high]`` (``ADVANCE_STEP``), or below ``collapse``
        (``ADVANCE_COLLAPSE``); and on failure: more than ``max_steps`` attempts, a step
        below ``h_min``, or a failed fixed step.  Steps are at most ``h_max``.  A rejected
        step is retried with the step factor of its error estimate, or, after a Newton
        failure, with a fresh Jacobian (then a quarter of the step).  After an accepted step
        the step size changes only when the factor leaves [1, 1.5] (the LU is kept), and the
        Jacobian is renewed when Newton contracted slower than 0.05 (a fresh Jacobian costs
        a few Newton iterations and saves more).
        """
        while True:
            t, h, z = self.t, min(self.h, h_max), self.z
            clipped = t + h >= target - 1e-12 * max(1.0, abs(target))
            h_try = target - t if clipped else h
            out = self.attempt(z, self.F, h_try)
            if fixed_step and out.y is not None:
                out.accepted, out.error = True, 1.0
            self.attempts += 1
            if self.attempts > max_steps:
                return ADVANCE_MAX_STEPS
            if not out.accepted:
                self.stats.rejected += 1
                self.reason = out.reason
                if out.reason == "error":
                    h = h_try * next_step_factor(out.error)
                else:
                    self.stats.newton_failures += 1
                    if self.jac_fresh and fixed_step:
                        return ADVANCE_FIXED_FAILED
                    if self.jac_fresh:
                        h = 0.25 * h_try
                    else:
                        self.refresh_jacobian(z)
                        h = h_try
                self.h = h
                if h < h_min:
                    return ADVANCE_UNDERFLOW
                continue
            assert out.y is not None and out.F is not None and out.stage is not None
            self.stats.steps += 1
            self.l_old, self.t_old, self.z_old, self.stage = float(z[self.disc.il]), t, z, \
                out.stage
            self._history = (z, self.F, h_try)
            self.t = target if clipped else t + h_try
            self.z, self.F = out.y, out.F
            fac = next_step_factor(out.error)
            h_new = h_try * fac
            if clipped and fac >= 1.0:
                h_new = max(h_new, h)
            if not fixed_step and not 1.0 <= h_new / h <= 1.5:
                self.h = min(h_new, h_max)
            self.jac_fresh = False
            length = float(self.z[self.disc.il])
            if length <= collapse:
                return ADVANCE_COLLAPSE
            if out.newton_rate > 0.05:
                self.refresh_jacobian(self.z)
            if clipped or self.t >= next_check or not l_low <= length <= l_high:
                return ADVANCE_STEP


def _stage_guess(i: int, c: Array, h: float, zs: list[Array], Fs: list[Array],
                 diff: NDArray[np.bool_]) -> Array:
    """Guess of stage ``i >= 2`` from the stages ``0 .. i-1`` already solved.

    Differential rows: the cubic Hermite interpolant (values and derivatives) between the
    start of the step and the latest solved stage ``j`` (the largest ``c_j``), at
    ``c_i``; algebraic rows: the polynomial through their values at ``c_0 .. c_{i-1}``.
    """
    j = max(range(1, i), key=lambda q: c[q])
    T, s = c[j] * h, c[i] / c[j]
    h00, h10 = (1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2
    h01, h11 = s * s * (3 - 2 * s), s * s * (s - 1)
    hermite = h00 * zs[0] + h10 * T * Fs[0] + h01 * zs[j] + h11 * T * Fs[j]
    algebraic = np.zeros_like(zs[0])
    for q in range(i):
        basis = 1.0
        for r in range(i):
            if r != q:
                basis *= (c[i] - c[r]) / (c[q] - c[r])
        algebraic = algebraic + basis * zs[q]
    return np.where(diff, hermite, algebraic)


def consistent_state(disc: BorderedBandModel, z: Array,
                     jacobian: sparse.csc_matrix | None = None) -> tuple[Array, bool]:
    """Solve the algebraic rows for fixed differential unknowns by Newton.

    The Jacobian (``jacobian`` at ``z`` when given) is kept while the steps shrink at least
    tenfold (simplified Newton), as in the compiled twin."""
    alg = ~disc.differential
    block = None if jacobian is None else jacobian.tocsr()[alg][:, alg].tocsc()
    s_prev = math.inf
    for _ in range(30):
        if disc.admissible(z):
            return z, False
        f = disc.rhs(z)
        if not np.all(np.isfinite(f)):
            return z, False
        if np.max(np.abs(f[alg])) < 1e-13 * (1.0 + np.max(np.abs(z[alg]))):
            return z, True
        if block is None:
            block = disc.jacobian(z, f).tocsr()[alg][:, alg].tocsc()
        step = spsolve(block, -f[alg])
        z = z.copy()
        z[alg] += step
        if disc.admissible(z):
            return z, False
        s_max = float(np.max(np.abs(step)))
        if s_max <= 1e-14 * (1.0 + np.max(np.abs(z[alg]))):
            return z, True
        if s_max > 0.1 * s_prev:
            block = None
        s_prev = s_max
    return z, bool(np.max(np.abs(disc.rhs(z)[alg])) < 1e-9)


def interpolate_tip(t: float, h: float, y0: Array, y1: Array, stage_v: Array, c: Array,
                    il: int, iV: int, tau: float) -> tuple[float, float]:
    """``(l, V)`` at ``t + tau`` inside an accepted step: cubic Hermite for ``l`` (``l' = V``),
    and for ``V`` the polynomial through its values ``stage_v`` at the stage times
    ``t + c_i h`` (the algebraic rows hold at every stage)."""
    s = tau / h
    l0, l1, v0, v1 = float(y0[il]), float(y1[il]), float(y0[iV]), float(y1[iV])
    h00, h10 = (1 + 2 * s) * (1 - s) ** 2, s * (1 - s) ** 2
    h01, h11 = s * s * (3 - 2 * s), s * s * (s - 1)
    length = h00 * l0 + h10 * h * v0 + h01 * l1 + h11 * h * v1
    V = 0.0
    nodes, values = c.tolist(), stage_v.tolist()
    for i, ci in enumerate(nodes):
        basis = 1.0
        for j, cj in enumerate(nodes):
            if j != i:
                basis *= (s - cj) / (ci - cj)
        V += values[i] * basis
    return length, V


def rms_norm(x: Array, weights: Array, n: int, p: int,
             rows: NDArray[np.bool_] | None = None) -> float:
    """Norm of the Newton corrections and of the local error estimate: the root mean square
    over the ``n`` cells of the largest ``|x_k| / w_k`` among each cell's ``p`` unknowns,
    and over the border unknowns of finite weight; only ``rows`` count when given.  An error
    confined to the few cells of a tip layer counts by its share of the cells (as in the
    standard stiff codes' weighted RMS norms); a field added to the model that is resolved
    more accurately than the others (the motor field near ``c_bar``) does not change it."""
    scaled = np.abs(x) / weights
    if rows is not None:
        scaled = np.where(rows, scaled, 0.0)
    cells = np.max(scaled[:p * n].reshape(n, p), axis=1)
    border = scaled[p * n:]
    keep = np.isfinite(weights[p * n:]) & (True if rows is None else rows[p * n:])
    border = border[keep]
    return float(np.sqrt((cells @ cells + border @ border) / (n + border.size)))


def next_step_factor(error: float) -> float:
    """Step-size factor ``0.9 error^{-1/3}`` limited to [0.2, 4]."""
    if error <= 0.0:
        return 4.0
    return min(4.0, max(0.2, 0.9 * error ** (-1.0 / 3.0)))
