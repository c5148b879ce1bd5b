"""The ESDIRK step loop of :mod:`neurogel.axoplasm.integrator`, compiled whole (numba).

At ``N <= 400`` cells a step of the Python stepper spends most of its time in interpreter
work around the compiled residual and solves (about 0.35 ms per step at ``N = 400``).  Here
everything between two events of the controller of :func:`neurogel.axoplasm.simulate`
(a save time, a state check, a regrid, a collapse, a failure) runs in one compiled call:
the residual with its border rows, the Jacobian written straight into the bordered banded
storage (exact for the axoplasm, :func:`neurogel.axoplasm.kernels.rhs_jacobian_kernel`;
coloured finite differences for the motor model), the factorisation of ``M - h gamma J``,
the Newton solves of the implicit stages of the tableau (:mod:`neurogel.axoplasm.tableaus`),
the embedded error estimate and the step-size control; also the consistent algebraic
unknowns of a new state.  The formulas and the decisions are those of
:class:`neurogel.axoplasm.integrator.ReferenceStepper` and of its controller
:meth:`ReferenceStepper.advance`, against which the tests compare it (the reference keeps
the coloured differences of :meth:`BorderedBandModel.jacobian`, so the two Jacobians are
independent of each other); the reference stays the only path for a tip coupling that is
not affine in ``(Q, V, l)``.

It runs either model of the engine, chosen by the number ``p`` of unknowns per cell: the
axoplasm (``p = 2``: ``rho_hat, v``; band half-width 2, border ``l, V, S, Q``) and the
three-field model with its motor field (``p = 3``: ``rho_hat, c_hat, v``; half-width 3, the
border adds the motor exchange ``M``, whose row is the ``h``-weighted sum of the ``c_hat``
rows), whose residual is the axoplasm's on ``(rho_hat, v)`` plus
:func:`neurogel.axoplasm.kernels.motor_rows_kernel`.  The bandwidths and the border size are
read from the shapes of the Jacobian and factor arrays.  A further model of
:class:`~neurogel.axoplasm.model.BorderedBandModel` runs on the Python reference stepper as it
is; to run compiled it adds its residual to :func:`_residual`.

The tip-load row is the affine law ``f_Q = c0 + cQ Q + cV V + cl l`` (a fixed load:
``(Q, -1, 0, 0)``; the growth cone of Eq. velocity_cone: ``V_gc(Q) - V``).  The state and
the counters live in small arrays (``sc``, ``cnt``; slots below) that the compiled
functions update in place.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

from .integrator import (
    ADVANCE_COLLAPSE,
    ADVANCE_FIXED_FAILED,
    ADVANCE_MAX_STEPS,
    ADVANCE_STEP,
    ADVANCE_UNDERFLOW,
    NEWTON_KAPPA,
    NEWTON_MAX_ITER,
    StepStats,
)
from .kernels import motor_rows_kernel, rhs_jacobian_kernel, rhs_kernel

# NEWTON_KAPPA = 0.1 and NEWTON_MAX_ITER = 6 are compile-time constants of the functions below,
# whose numba cache is keyed on this file: keep these figures equal to integrator.py's, so
# that a change there changes this file and the cache is rebuilt.
from .linalg import _band_factor, _band_solve, row_width
from .model import BorderedBandModel
from .tableaus import Tableau

__all__ = ["CompiledStepper", "affine_load_row"]

Array = NDArray[np.float64]

# failure reasons, in the words of the Python stepper
REASONS = ("", "non-finite", "density", "newton", "error")
_OK, _NONFINITE, _DENSITY, _NEWTON, _ERROR = 0, 1, 2, 3, 4
# slots of the scalar state vector
S_T, S_H, S_LU_H, S_THETA, S_H_PREV, S_T_OLD, S_L_OLD = range(7)
N_SCALARS = 7
# slots of the integer state vector (the first eight are the StepStats counters, in order)
(C_STEPS, C_REJECTED, C_NEWTON_FAILURES, C_JACOBIANS, C_FACTORIZATIONS, C_RHS, C_NEWTON,
 C_REGRIDS, C_LU_VALID, C_JAC_FRESH, C_HISTORY, C_ATTEMPTS, C_REASON) = range(13)
N_COUNTERS = 13
_STAT_NAMES = ("steps", "rejected", "newton_failures", "jacobians", "factorizations",
               "rhs_evaluations", "newton_iterations", "regrids")


# ---------------------------------------------------------------------- residual
@numba.njit(cache=True)
def _axoplasm_residual(z: Array, geo: Array, n: int, par: Array, out: Array) -> None:
    """``f(z)`` of :meth:`Discretization.rhs` with the affine tip-load row.

    ``geo`` packs ``h (n), y (n + 1), dc (n - 1), dual (n), wa, wb, tip_gap``; ``par`` packs
    ``w, a, eps, Qc, Qmu, c0, cQ, cV, cl, D, tau_c, c_tip, tip_frame`` (``D, tau_c, c_tip``
    for the motor field; ``tip_frame`` 1 for the travelling-wave form, whose ``l`` and ``S``
    rows are zero).
    """
    h = geo[0:n]
    y = geo[n:2 * n + 1]
    dc = geo[2 * n + 1:3 * n]
    dual = geo[3 * n:4 * n]
    wa, wb = geo[4 * n], geo[4 * n + 1]
    stefan = rhs_kernel(z, h, y, dc, dual, wa, wb, par[0], par[1], par[2], par[3], par[4],
                        par[12], out)
    m = 2 * n
    length, V, Q = z[m], z[m + 1], z[m + 3]
    out[m + 1] = stefan - V
    s = 0.0
    for i in range(n):
        s += h[i] * z[2 * i]
    moving = 1.0 - par[12]
    out[m] = moving * V
    out[m + 2] = moving * par[2] * (length - s)
    out[m + 3] = par[5] + par[6] * Q + par[7] * V + par[8] * length


@numba.njit(cache=True)
def _residual(z: Array, geo: Array, n: int, p: int, par: Array, out: Array) -> None:
    """``f(z)`` of the model with ``p`` unknowns per cell: the axoplasm (``p = 2``), or the
    axoplasm's rows on ``(rho_hat, v)`` plus the motor field (``p = 3``,
    :meth:`neurogel.motors.discretization.MotorDiscretization.rhs`)."""
    if p == 2:
        _axoplasm_residual(z, geo, n, par, out)
        return
    m = 3 * n
    za = np.empty(2 * n + 4)
    fa = np.empty(2 * n + 4)
    for i in range(n):
        za[2 * i] = z[3 * i]
        za[2 * i + 1] = z[3 * i + 2]
    for k in range(4):
        za[2 * n + k] = z[m + k]
    _axoplasm_residual(za, geo, n, par, fa)
    for i in range(n):
        out[3 * i] = fa[2 * i]
        out[3 * i + 2] = fa[2 * i + 1]
    for k in range(4):
        out[m + k] = fa[2 * n + k]
    motor_rows_kernel(z, geo[0:n], geo[n:2 * n + 1], geo[2 * n + 1:3 * n], geo[3 * n:4 * n],
                      geo[4 * n + 2], par[0], par[3], par[9], par[10], par[11], out)


@numba.njit(cache=True)
def _admissible(z: Array, n: int, p: int, Qmu: float) -> int:
    """Reason code of :meth:`Discretization.admissible` (0 when ``z`` can be evaluated):
    finite, positive densities ``z[p i]`` and length ``z[p n]``, a representable tip density."""
    for k in range(z.size):
        if not math.isfinite(z[k]):
            return _NONFINITE
    bad = False
    for i in range(n + 1):
        if not z[p * i] > 0.0:
            bad = True
    if bad:
        return _DENSITY
    tip = z[p * n] * math.exp(min(Qmu - z[p * n + 3], 700.0))
    if not (1e-300 < tip < 1e300):
        return _DENSITY
    return _OK


@numba.njit(cache=True)
def _weights(y: Array, n: int, p: int, rtol: float, atol: float, layer: float,
             out: Array) -> None:
    """Error weights of :meth:`Discretization.error_weights` (and of the motor model's:
    ``c_hat`` like ``rho_hat``, the motor exchange uncontrolled)."""
    m = p * n
    length = abs(y[m])
    v_scale = abs(y[m + 1])
    for i in range(n):
        v_scale = max(v_scale, abs(y[p * i + p - 1]))
    v_scale = max(v_scale, 1e-12)
    for i in range(n):
        for q in range(p - 1):
            out[p * i + q] = rtol * abs(y[p * i + q]) + atol * length
        out[p * i + p - 1] = rtol * v_scale + atol * v_scale
    out[m] = rtol * abs(y[m]) + atol * layer
    out[m + 1] = rtol * abs(y[m + 1]) + atol * v_scale + atol
    out[m + 2] = math.inf
    out[m + 3] = rtol * abs(y[m + 3]) + atol
    for k in range(m + 4, y.size):
        out[k] = math.inf


@numba.njit(cache=True)
def _rms_norm(x: Array, wgt: Array, mass: Array, n: int, p: int, differential: bool
              ) -> float:
    """:func:`neurogel.axoplasm.integrator.rms_norm`: the root mean square over the cells of
    the largest ``|x_k| / w_k`` of each cell's unknowns, and over the border unknowns of
    finite weight (only the differential rows when ``differential``, an ``np.bool_`` in the
    compiled callers, as ``algebraic`` of :func:`_factor`)."""
    total = 0.0
    count = 0
    for i in range(n):
        e = 0.0
        for q in range(p):
            k = p * i + q
            if not differential or mass[k] > 0.0:
                e = max(e, abs(x[k]) / wgt[k])
        total += e * e
        count += 1
    for k in range(p * n, x.size):
        if wgt[k] < math.inf and (not differential or mass[k] > 0.0):
            e = x[k] / wgt[k]
            total += e * e
            count += 1
    return math.sqrt(total / count)


# ---------------------------------------------------------------------- Jacobian
@numba.njit(cache=True)
def _jacobian(z: Array, f0: Array, geo: Array, n: int, p: int, par: Array, Jb: Array,
              JB: Array, JC: Array, JD: Array, work: Array, zp: Array) -> None:
    """The Jacobian at ``z`` (residual ``f0``), stored as the band ``Jb[r, c - r + kl]``, the
    border columns ``JB``, rows ``JC`` and corner ``JD``.

    For the axoplasm (``p = 2``) exact: the matter and momentum rows and the Stefan velocity
    from :func:`neurogel.axoplasm.kernels.rhs_jacobian_kernel`, the border rows of
    :func:`_axoplasm_residual` from their formulas.  For the motor model coloured forward
    differences of :meth:`BorderedBandModel.jacobian`, the source row exact and the
    motor-exchange row ``h``-weighted sums of the ``c_hat`` rows."""
    m = p * n
    h = geo[0:n]
    moving = 1.0 - par[12]
    JC[:, :] = 0.0
    JD[:, :] = 0.0
    eps = moving * par[2]                        # the source row, exact for either model
    for i in range(n):                           # (zero in the tip frame)
        JC[2, p * i] = -eps * h[i]
    JD[2, 0] = eps
    if p == 2:
        stefan = np.empty(5)
        rhs_jacobian_kernel(z, h, geo[n:2 * n + 1], geo[2 * n + 1:3 * n], geo[3 * n:4 * n],
                            geo[4 * n], geo[4 * n + 1], par[0], par[1], par[2], par[3],
                            par[4], par[12], Jb, JB, stefan)
        JC[1, m - 4], JC[1, m - 2], JC[1, m - 1] = stefan[0], stefan[1], stefan[2]
        JD[0, 1] = moving                        # dl/dt = V
        JD[1, 0], JD[1, 1], JD[1, 3] = stefan[3], -1.0, stefan[4]
        JD[3, 0], JD[3, 1], JD[3, 3] = par[8], par[7], par[6]   # c0 + cQ Q + cV V + cl l
        return
    size = z.size
    kl = (Jb.shape[1] - 1) // 2
    colours = 2 * kl + 1
    nb = JD.shape[0]
    r_typ = 1e-300
    q_typ = 1e-300
    v_typ = max(abs(z[m + 1]), 1e-2)
    for i in range(n):
        r_typ = max(r_typ, abs(z[p * i]))
        v_typ = max(v_typ, abs(z[p * i + p - 1]))
        if p == 3:
            q_typ = max(q_typ, abs(z[3 * i + 1]))
    delta = np.empty(size)
    for j in range(size):
        if j < m:
            kind = j % p
            typ = v_typ if kind == p - 1 else 1e-3 * (r_typ if kind == 0 else q_typ)
        elif j == m:
            typ = z[m]
        elif j == m + 1:
            typ = v_typ
        else:
            typ = 1.0
        delta[j] = 1.5e-8 * max(abs(z[j]), typ)
        if (j < m and j % p == p - 1) or j == m + 1:
            delta[j] *= 100.0
    Jb[:, :] = 0.0
    JB[:, :] = 0.0
    for color in range(colours):                 # the band columns
        for k in range(size):
            zp[k] = z[k]
        for j in range(color, m, colours):
            zp[j] += delta[j]
        _residual(zp, geo, n, p, par, work)
        for j in range(color, m, colours):
            for r in range(max(0, j - kl), min(m, j + kl + 1)):
                Jb[r, j - r + kl] = (work[r] - f0[r]) / delta[j]
        for j in (m - 2 * p, m - p, m - 1):     # the Stefan row
            if j % colours == color:
                JC[1, j] = (work[m + 1] - f0[m + 1]) / delta[j]
    for col in (m, m + 1, m + 3):               # l, V and Q, one column each
        for k in range(size):
            zp[k] = z[k]
        zp[col] += delta[col]
        _residual(zp, geo, n, p, par, work)
        bc = col - m
        if col == m + 3:
            JB[m - 1, bc] = (work[m - 1] - f0[m - 1]) / delta[col]
        else:
            for r in range(m):
                JB[r, bc] = (work[r] - f0[r]) / delta[col]
        for r in range(4):
            if r == 2:
                continue                         # the source row is exact, above
            JD[r, bc] = (work[m + r] - f0[m + r]) / delta[col]
    if nb == 5:                                  # motor exchange: sum of the c_hat rows
        for i in range(n):
            r = 3 * i + 1
            for k in range(colours):
                c = r + k - kl
                if 0 <= c < m:
                    JC[4, c] += h[i] * Jb[r, k]
            for bc in range(4):
                JD[4, bc] += h[i] * JB[r, bc]


@numba.njit(cache=True)
def _solve(W: Array, L: Array, piv: NDArray[np.int64], C: Array, AinvB: Array, Sinv: Array,
           p: int, rhs: Array, out: Array) -> None:
    """``out = K^{-1} rhs`` for the bordered matrix of :func:`_factor`.

    The bordered solve of :class:`neurogel.axoplasm.linalg.BorderedLU` with the border's
    sparsity: of the border rows only ``V`` (the Stefan condition: the last two densities and
    the tip velocity ``v_N``), ``S`` (the densities) and, with the motor field (``p = 3``),
    the motor exchange reach the band, and nothing depends on ``S`` or the exchange (zero
    columns).
    """
    m = W.shape[0]
    nb = Sinv.shape[0]
    for r in range(m):
        out[r] = rhs[r]
    _band_solve(W, L, piv, out)
    r_b = np.empty(nb)
    r_b[0] = rhs[m]
    r_b[1] = rhs[m + 1] - (C[1, m - 2 * p] * out[m - 2 * p] + C[1, m - p] * out[m - p]
                           + C[1, m - 1] * out[m - 1])
    r2 = rhs[m + 2]
    for i in range(0, m, p):
        r2 -= C[2, i] * out[i]
    r_b[2] = r2
    r_b[3] = rhs[m + 3]
    if nb == 5:
        r4 = rhs[m + 4]
        for i in range(m):
            r4 -= C[4, i] * out[i]
        r_b[4] = r4
    for j in range(nb):
        acc = Sinv[j, 0] * r_b[0]
        for k in range(1, nb):
            acc += Sinv[j, k] * r_b[k]
        out[m + j] = acc
    x0, x1, x3 = out[m], out[m + 1], out[m + 3]
    for i in range(m):
        out[i] -= AinvB[0, i] * x0 + AinvB[1, i] * x1 + AinvB[3, i] * x3


@numba.njit(cache=True)
def _invert(M: Array, out: Array) -> bool:
    """``out = M^{-1}`` for the small Schur complement, by Gauss-Jordan elimination with
    partial pivoting (``M`` is overwritten); False when a pivot is zero."""
    k = M.shape[0]
    out[:, :] = 0.0
    for i in range(k):
        out[i, i] = 1.0
    for c in range(k):
        p = c
        for r in range(c + 1, k):
            if abs(M[r, c]) > abs(M[p, c]):
                p = r
        if M[p, c] == 0.0:
            return False
        if p != c:
            for j in range(k):
                M[c, j], M[p, j] = M[p, j], M[c, j]
                out[c, j], out[p, j] = out[p, j], out[c, j]
        inv = 1.0 / M[c, c]
        for j in range(k):
            M[c, j] *= inv
            out[c, j] *= inv
        for r in range(k):
            if r != c and M[r, c] != 0.0:
                f = M[r, c]
                for j in range(k):
                    M[r, j] -= f * M[c, j]
                    out[r, j] -= f * out[c, j]
    return True


@numba.njit(cache=True)
def _factor(Jb: Array, JB: Array, JC: Array, JD: Array, hd: float, mass: Array, p: int,
            Wm: Array, Lm: Array, piv: NDArray[np.int64], C: Array, AinvB: Array, Sinv: Array,
            algebraic: bool) -> bool:
    """Bordered banded LU (:class:`neurogel.axoplasm.linalg.BorderedLU`) of ``M - hd J``, or
    with ``algebraic`` of ``J`` with the differential rows replaced by unit rows (Newton on
    the algebraic unknowns alone); False when it is singular or not finite.  ``AinvB[j]``
    is ``A^{-1}`` times the border column ``j`` (a row per column, so that each is solved by
    :func:`neurogel.axoplasm.linalg._band_solve` in place).

    Compiled callers pass ``algebraic`` as ``np.bool_``: a literal ``True`` or ``False``
    would compile this function once for each value."""
    m = Jb.shape[0]
    kl = (Jb.shape[1] - 1) // 2
    nb = JD.shape[0]
    Wm[:, :] = 0.0
    Lm[:, :] = 0.0
    for r in range(m):
        if algebraic and mass[r] > 0.0:
            Wm[r, kl] = 1.0
            continue
        for k in range(2 * kl + 1):
            c = r + k - kl
            if 0 <= c < m:
                val = -hd * Jb[r, k]
                if c == r and mass[r] > 0.0:
                    val += 1.0
                if not math.isfinite(val):
                    return False
                Wm[r, c - r + kl] = val
    if _band_factor(Wm, Lm, piv):
        return False
    AinvB[:, :] = 0.0                            # columns S, M stay zero: nothing uses them
    for j in (0, 1, 3):
        for r in range(m):
            if not (algebraic and mass[r] > 0.0):
                AinvB[j, r] = -hd * JB[r, j]
        _band_solve(Wm, Lm, piv, AinvB[j])
    for i in range(nb):
        unit = algebraic and mass[m + i] > 0.0
        for r in range(m):
            C[i, r] = 0.0 if unit else -hd * JC[i, r]
    schur = np.empty((nb, nb))
    for i in range(nb):
        unit = algebraic and mass[m + i] > 0.0
        for j in range(nb):
            val = 0.0 if unit else -hd * JD[i, j]
            if i == j and mass[m + i] > 0.0:
                val += 1.0                       # the l, S (and M) rows are differential
            schur[i, j] = val
    for j in range(nb):                          # C A^{-1} B over C's entries only
        schur[1, j] -= (C[1, m - 2 * p] * AinvB[j, m - 2 * p] + C[1, m - p] * AinvB[j, m - p]
                        + C[1, m - 1] * AinvB[j, m - 1])
        acc = 0.0
        for r in range(0, m, p):
            acc += C[2, r] * AinvB[j, r]
        schur[2, j] -= acc
        if nb == 5:
            acc = 0.0
            for r in range(m):
                acc += C[4, r] * AinvB[j, r]
            schur[4, j] -= acc
    for i in range(nb):
        for j in range(nb):
            if not math.isfinite(schur[i, j]):
                return False
    if not _invert(schur, Sinv):
        return False
    for i in range(nb):
        for j in range(nb):
            if not math.isfinite(Sinv[i, j]):
                return False
    return True


@numba.njit(cache=True)
def _consistent(z: Array, mass: Array, geo: Array, n: int, p: int, par: Array, jac: tuple,
                lu: tuple, f: Array, work: Array, zp: Array) -> int:
    """Newton on the algebraic rows (``v``, ``V``, ``Q``) for fixed differential unknowns,
    in place on ``z`` (:func:`neurogel.axoplasm.integrator.consistent_state`).  The
    Jacobian is kept while the steps shrink at least tenfold (simplified Newton; a regrid
    moves the algebraic unknowns little).  Returns 0 on failure, 1 on success with ``jac``
    holding the Jacobian at the state given, 2 on success when it was consistent already
    (no Jacobian computed)."""
    Jb, JB, JC, JD = jac
    Wm, Lm, piv, C, AinvB, Sinv = lu
    size = z.size
    refresh = True
    s_prev = math.inf
    for _ in range(30):
        if _admissible(z, n, p, par[4]):
            return 0
        _residual(z, geo, n, p, par, f)
        f_max, z_max = 0.0, 0.0
        for k in range(size):
            if mass[k] > 0.0:
                continue
            if not math.isfinite(f[k]):
                return 0
            f_max = max(f_max, abs(f[k]))
            z_max = max(z_max, abs(z[k]))
        if f_max < 1e-13 * (1.0 + z_max):
            return 2 if s_prev == math.inf else 1
        if refresh:
            _jacobian(z, f, geo, n, p, par, Jb, JB, JC, JD, work, zp)
            if not _factor(Jb, JB, JC, JD, 1.0, mass, p, Wm, Lm, piv, C, AinvB, Sinv,
                           np.bool_(True)):
                return 0
        for k in range(size):
            if mass[k] > 0.0:
                f[k] = 0.0
        step = zp                                 # (-J_alg) step = f
        _solve(Wm, Lm, piv, C, AinvB, Sinv, p, f, step)
        s_max, z_max = 0.0, 0.0
        for k in range(size):
            z[k] += step[k]
            s_max = max(s_max, abs(step[k]))
        for k in range(size):
            if not mass[k] > 0.0:
                z_max = max(z_max, abs(z[k]))
        if _admissible(z, n, p, par[4]):
            return 0
        if s_max <= 1e-14 * (1.0 + z_max):
            return 1
        refresh = s_max > 0.1 * s_prev
        s_prev = s_max
    _residual(z, geo, n, p, par, f)
    f_max = 0.0
    for k in range(size):
        if not mass[k] > 0.0:
            f_max = max(f_max, abs(f[k]))
    return 1 if f_max < 1e-9 else 0


# ---------------------------------------------------------------------- one step
@numba.njit(cache=True)
def _solve_stage(z: Array, psi: Array, hg: float, wgt: Array, mass: Array, geo: Array,
                 n: int, p: int, par: Array, lu: tuple, sc: Array, cnt: NDArray[np.int64],
                 f: Array, dz: Array) -> tuple[int, float]:
    """Newton for ``M (z - psi) - hg f(z) = 0`` in place on ``z``; ``(reason, rate)``."""
    Wm, Lm, piv, C, AinvB, Sinv = lu
    size = z.size
    prev = math.inf
    rate = 0.0
    converged = False
    for it in range(NEWTON_MAX_ITER):
        reason = _admissible(z, n, p, par[4])
        if reason:
            return reason, rate
        _residual(z, geo, n, p, par, f)
        cnt[C_RHS] += 1
        for k in range(size):
            f[k] = mass[k] * (z[k] - psi[k]) - hg * f[k]
        _solve(Wm, Lm, piv, C, AinvB, Sinv, p, f, dz)
        cnt[C_NEWTON] += 1
        for k in range(size):
            dz[k] = -dz[k]
            z[k] += dz[k]
        norm = _rms_norm(dz, wgt, mass, n, p, np.bool_(False))
        if not math.isfinite(norm):
            return _NONFINITE, rate
        if it > 0:
            rate = norm / prev
            if rate >= 0.9:
                return _NEWTON, rate
            sc[S_THETA] = max(rate, 0.01)
            if rate / (1.0 - rate) * norm < NEWTON_KAPPA:
                converged = True
                break
        elif sc[S_THETA] / (1.0 - sc[S_THETA]) * norm < NEWTON_KAPPA:
            converged = True
            break
        prev = norm
    if not converged:
        return _NEWTON, rate
    return _admissible(z, n, p, par[4]), rate


@numba.njit(cache=True)
def _attempt(y: Array, F1: Array, h: float, out_y: Array, out_F: Array, stage: Array,
             mass: Array, geo: Array, n: int, p: int, par: Array, rtol: float, atol: float,
             layer: float, tab: tuple, jac: tuple, lu: tuple, hist: tuple, sc: Array,
             cnt: NDArray[np.int64], buf: tuple, Fs: Array, Zs: Array
             ) -> tuple[bool, int, float, float]:
    """One ESDIRK step (:meth:`ReferenceStepper.attempt`); ``(accepted, reason, error,
    rate)``.  On success ``out_y``, ``out_F`` hold the new state and its stage derivative
    and ``stage`` the tip velocity ``V`` at every stage; ``Fs`` holds the stage
    derivatives."""
    A, c, E, gamma = tab
    Jb, JB, JC, JD = jac
    Wm, Lm, piv, C, AinvB, Sinv = lu
    y_prev, F_prev = hist
    wgt, psi, f, dz = buf
    size = y.size
    stages = c.size
    hg = h * gamma
    _weights(y, n, p, rtol, atol, layer, wgt)
    if cnt[C_LU_VALID] == 0 or sc[S_LU_H] != h:
        if not _factor(Jb, JB, JC, JD, hg, mass, p, Wm, Lm, piv, C, AinvB, Sinv,
                       np.bool_(False)):
            cnt[C_LU_VALID] = 0
            return False, _NEWTON, math.inf, 0.0    # a singular Newton matrix: smaller h
        cnt[C_FACTORIZATIONS] += 1
        cnt[C_LU_VALID] = 1
        sc[S_LU_H] = h
    for k in range(size):
        Fs[0, k] = F1[k]
    stage[0] = y[p * n + 1]
    rate = 0.0
    for i in range(1, stages):
        # psi, and the guess (:func:`neurogel.axoplasm.integrator._stage_guess` from i = 2)
        for k in range(size):
            if mass[k] > 0.0:
                acc = 0.0
                for j in range(i):
                    acc += A[i, j] * Fs[j, k]
                psi[k] = y[k] + h * acc
            else:
                psi[k] = 0.0
        if i == 1:
            s = c[1] * h
            for k in range(size):
                if mass[k] > 0.0:
                    out_y[k] = y[k] + s * F1[k]
                    if cnt[C_HISTORY]:
                        out_y[k] += 0.5 * s * s * ((F1[k] - F_prev[k]) / sc[S_H_PREV])
                elif cnt[C_HISTORY]:
                    out_y[k] = y[k] + s * ((y[k] - y_prev[k]) / sc[S_H_PREV])
                else:
                    out_y[k] = y[k]
        else:
            j = 1
            for q in range(2, i):
                if c[q] > c[j]:
                    j = q
            T = c[j] * h
            sh = c[i] / c[j]
            h00, h10 = (1 + 2 * sh) * (1 - sh) ** 2, sh * (1 - sh) ** 2
            h01, h11 = sh * sh * (3 - 2 * sh), sh * sh * (sh - 1)
            for k in range(size):
                if mass[k] > 0.0:
                    out_y[k] = (h00 * y[k] + h10 * T * F1[k] + h01 * Zs[j, k]
                                + h11 * T * Fs[j, k])
                else:
                    acc = 0.0
                    for q in range(i):
                        basis = 1.0
                        for r in range(i):
                            if r != q:
                                basis *= (c[i] - c[r]) / (c[q] - c[r])
                        acc += basis * (y[k] if q == 0 else Zs[q, k])
                    out_y[k] = acc
        reason, rate_i = _solve_stage(out_y, psi, hg, wgt, mass, geo, n, p, par, lu, sc,
                                      cnt, f, dz)
        rate = max(rate, rate_i)
        if reason:
            return False, reason, math.inf, rate_i
        for k in range(size):
            Fs[i, k] = (out_y[k] - psi[k]) / hg if mass[k] > 0.0 else 0.0
            Zs[i, k] = out_y[k]
        stage[i] = out_y[p * n + 1]
    for k in range(size):
        out_F[k] = Fs[stages - 1, k]
        acc = 0.0
        if mass[k] > 0.0:
            for j in range(stages):
                acc += E[j] * Fs[j, k]
        f[k] = h * acc
    filtered = dz
    _solve(Wm, Lm, piv, C, AinvB, Sinv, p, f, filtered)
    _weights(out_y, n, p, rtol, atol, layer, wgt)
    error = _rms_norm(filtered, wgt, mass, n, p, np.bool_(True))
    if not math.isfinite(error):
        return False, _NONFINITE, math.inf, rate
    return error <= 1.0, _OK if error <= 1.0 else _ERROR, error, rate


@numba.njit(cache=True)
def _step_factor(error: float) -> float:
    """:func:`neurogel.axoplasm.integrator.next_step_factor`."""
    if error <= 0.0:
        return 4.0
    return min(4.0, max(0.2, 0.9 * error ** (-1.0 / 3.0)))


@numba.njit(cache=True)
def _jacobian_residuals(Jb: Array, p: int) -> int:
    """Residuals :func:`_jacobian` evaluates: none for the axoplasm's exact Jacobian
    (``p = 2``); for differences one per colour of the band, the three border columns and
    the unperturbed one."""
    return 0 if p == 2 else Jb.shape[1] + 4


@numba.njit(cache=True)
def _refresh(z: Array, geo: Array, n: int, p: int, par: Array, jac: tuple, sc: Array,
             cnt: NDArray[np.int64], f: Array, work: Array, zp: Array) -> None:
    Jb, JB, JC, JD = jac
    residuals = _jacobian_residuals(Jb, p)
    if residuals:                                 # differences: the unperturbed residual
        _residual(z, geo, n, p, par, f)
        cnt[C_RHS] += residuals
    _jacobian(z, f, geo, n, p, par, Jb, JB, JC, JD, work, zp)
    sc[S_THETA] = 0.5
    cnt[C_JACOBIANS] += 1
    cnt[C_JAC_FRESH] = 1
    cnt[C_LU_VALID] = 0


@numba.njit(cache=True)
def _advance(z: Array, F: Array, z_old: Array, stage: Array, target: float, next_check: float,
             collapse: float, l_low: float, l_high: float, h_min: float, h_max: float,
             fixed_step: float, max_steps: int, mass: Array, geo: Array, n: int, p: int,
             par: Array,
             rtol: float, atol: float, layer: float, tab: tuple, jac: tuple, lu: tuple, hist: tuple,
             sc: Array, cnt: NDArray[np.int64], buf: tuple, out_y: Array, out_F: Array,
             zp: Array, Fs: Array, Zs: Array) -> int:
    """Steps from ``(sc[S_T], z, F)`` until an accepted step reaches ``target``, passes
    ``next_check``, leaves ``[l_low, l_high]`` or falls below ``collapse``, or a failure;
    the controller of :meth:`ReferenceStepper.advance`."""
    y_prev, F_prev = hist
    wgt, psi, f, dz = buf
    size = z.size
    m = p * n
    while True:
        t, h = sc[S_T], min(sc[S_H], h_max)
        clipped = t + h >= target - 1e-12 * max(1.0, abs(target))
        h_try = target - t if clipped else h
        accepted, reason, error, rate = _attempt(z, F, h_try, out_y, out_F, stage, mass, geo,
                                                 n, p, par, rtol, atol, layer, tab, jac, lu,
                                                 hist, sc, cnt, buf, Fs, Zs)
        if fixed_step > 0.0 and (accepted or reason == _ERROR):
            accepted, error = True, 1.0
        cnt[C_ATTEMPTS] += 1
        if cnt[C_ATTEMPTS] > max_steps:
            return ADVANCE_MAX_STEPS
        if not accepted:
            cnt[C_REJECTED] += 1
            cnt[C_REASON] = reason
            if reason == _ERROR:
                h = h_try * _step_factor(error)
            else:
                cnt[C_NEWTON_FAILURES] += 1
                if cnt[C_JAC_FRESH] and fixed_step > 0.0:
                    return ADVANCE_FIXED_FAILED
                if cnt[C_JAC_FRESH]:
                    h = 0.25 * h_try
                else:
                    _refresh(z, geo, n, p, par, jac, sc, cnt, f, dz, zp)
                    h = h_try
            sc[S_H] = h
            if h < h_min:
                return ADVANCE_UNDERFLOW
            continue
        cnt[C_STEPS] += 1
        sc[S_L_OLD] = z[m]
        sc[S_T_OLD] = t
        for k in range(size):
            y_prev[k] = z[k]
            F_prev[k] = F[k]
            z_old[k] = z[k]
            z[k] = out_y[k]
            F[k] = out_F[k]
        sc[S_H_PREV] = h_try
        cnt[C_HISTORY] = 1
        t = target if clipped else t + h_try
        sc[S_T] = t
        fac = _step_factor(error)
        h_new = h_try * fac
        if clipped and fac >= 1.0:
            h_new = max(h_new, h)
        if not fixed_step > 0.0:
            if not (1.0 <= h_new / h <= 1.5):
                h = min(h_new, h_max)
        sc[S_H] = h
        cnt[C_JAC_FRESH] = 0
        length = z[m]
        if length <= collapse:
            return ADVANCE_COLLAPSE
        if rate > 0.05:
            _refresh(z, geo, n, p, par, jac, sc, cnt, f, dz, zp)
        if clipped or t >= next_check or not (l_low <= length <= l_high):
            return ADVANCE_STEP


# ---------------------------------------------------------------------- Python face
class CompiledStepper:
    """The compiled stepper on one model with a fixed or affine tip load: the axoplasm's
    :class:`~neurogel.axoplasm.discretization.Discretization` or the motor model
    (:class:`~neurogel.motors.discretization.MotorDiscretization`).

    Parameters
    ----------
    disc : BorderedBandModel
        The semi-discretisation; its coupling must be ``None`` or affine
        (:attr:`neurogel.axoplasm.problem.TipCoupling.affine`).
    rtol, atol : float
        Tolerances of the local error estimate (:meth:`ReferenceStepper.weights`).
    tableau : Tableau
        The ESDIRK pair (:mod:`neurogel.axoplasm.tableaus`).
    """

    def __init__(self, disc: BorderedBandModel, rtol: float, atol: float,
                 tableau: Tableau) -> None:
        self.rtol, self.atol = rtol, atol
        self.tableau = tableau
        self.tab = (np.ascontiguousarray(tableau.A), np.ascontiguousarray(tableau.c),
                    np.ascontiguousarray(tableau.E), tableau.gamma)
        self.sc = np.zeros(N_SCALARS)
        self.cnt = np.zeros(N_COUNTERS, dtype=np.int64)
        self._bind(disc)

    def _bind(self, disc: BorderedBandModel) -> None:
        coefficients = affine_load_row(disc)
        if coefficients is None:
            raise ValueError("the compiled stepper needs a fixed or affine tip load")
        self.disc = disc
        p = disc.p
        self.per_cell = disc.per_cell
        m, size, kl, nb = disc.band_size, disc.size, disc.half_band, disc.n_border
        field = disc.motor_field()
        self.geo = np.concatenate((disc.h, disc.y, disc.dc, disc.dual, disc.tip_weights,
                                   [1.0 - disc.c[-1]]))
        self.par = np.array([p.w, p.a, p.eps, p.Qc, p.Qmu, *coefficients, *field,
                             float(disc.tip_frame)])
        self.layer = p.velocity_layer_width
        self.jac = (np.zeros((m, 2 * kl + 1)), np.zeros((m, nb)), np.zeros((nb, m)),
                    np.zeros((nb, nb)))
        self.lu = (np.zeros((m, row_width(kl))), np.zeros((m, kl)), np.zeros(m, dtype=np.int64),
                   np.zeros((nb, m)), np.zeros((nb, m)), np.zeros((nb, nb)))
        self.hist = (np.zeros(size), np.zeros(size))
        self.buf = tuple(np.zeros(size) for _ in range(4))
        self.out_y, self.out_F, self.zp = np.zeros(size), np.zeros(size), np.zeros(size)
        self.z_old, self.stage = np.zeros(size), np.zeros(self.tableau.stages)
        self.Fs = np.zeros((self.tableau.stages, size))
        self.Zs = np.zeros((self.tableau.stages, size))
        # the steady Newton of :meth:`steady_step` keeps its own Jacobian and factors, so
        # the run's factorisation stays valid when a polish is not taken
        self.steady_jac = tuple(np.zeros_like(a) for a in self.jac)
        self.steady_lu = tuple(np.zeros_like(a) for a in self.lu)

    def consistent(self, z: Array) -> tuple[Array, bool]:
        """``z`` with its algebraic unknowns solved for, and whether that succeeded."""
        z = np.array(z, dtype=float)
        code = _consistent(z, self.disc.mass, self.geo, self.disc.N, self.per_cell,
                           self.par, self.jac, self.lu, self.buf[2], self.buf[3], self.zp)
        self.cnt[C_LU_VALID] = 0
        self._jacobian_in_place = code == 1
        return z, code > 0

    def regrid(self, disc: BorderedBandModel, z: Array) -> bool:
        """Continue on a new discretisation from ``z`` remapped onto it: solve for its
        algebraic unknowns and restart there (same time and step size; the counters go
        on).  False when the algebraic unknowns could not be solved for."""
        self.cnt[C_REGRIDS] += 1
        self._bind(disc)
        z, ok = self.consistent(z)
        if not ok:
            self.z = z
            return False
        # the Jacobian the consistent solve computed at the remapped state starts the run
        self.start(z, np.where(disc.differential, disc.rhs(z), 0.0), self.t, self.h,
                   jacobian=not self._jacobian_in_place)
        return True

    def steady_step(self, z: Array, H: float) -> tuple[Array, bool]:
        """One pseudo-transient Newton step towards a steady state: ``(z + dz, ok)``
        with ``(M - H J(z)) dz = H f(z)`` and a fresh Jacobian ``J`` at ``z`` (see
        :mod:`neurogel.axoplasm.polish`); ``ok`` is False when ``M - H J`` is singular or
        ``dz`` is not finite.

        Composed here of the compiled residual, Jacobian, factorisation and solve: a polish
        takes a few steps, while a compiled function of its own would compile all four once
        more (their code is optimised again in every compiled caller) after a fresh install.
        """
        z = np.array(z, dtype=float)
        n, p = self.disc.N, self.per_cell
        f, work, zp, dz = (np.zeros(z.size) for _ in range(4))
        _residual(z, self.geo, n, p, self.par, f)
        _jacobian(z, f, self.geo, n, p, self.par, *self.steady_jac, work, zp)
        if not _factor(*self.steady_jac, H, self.disc.mass, p, *self.steady_lu, False):
            return z, False
        _solve(*self.steady_lu, p, H * f, dz)
        if not np.all(np.isfinite(dz)):
            return z, False
        return z + dz, True

    def shift_invert(self, x: Array) -> Array:
        """``(M - H J)^{-1} M x`` with the factors of the last :meth:`steady_step`."""
        out = np.zeros(x.size)
        _solve(*self.steady_lu, self.per_cell, np.asarray(x, dtype=float) * self.disc.mass,
               out)
        return out

    @property
    def stats(self) -> StepStats:
        """The work counters (a snapshot)."""
        return StepStats(**{k: int(v) for k, v in zip(_STAT_NAMES, self.cnt, strict=False)})

    def start(self, z: Array, F: Array, t: float, h: float, jacobian: bool = True) -> None:
        """Set the state, the stage derivative, the time and the next step size, and
        compute the Jacobian at ``z`` (unless ``jacobian`` is False: the one in place,
        which :meth:`consistent` computed at the state it was given, is taken and counted as
        if computed here)."""
        self.z, self.F = np.array(z, dtype=float), np.array(F, dtype=float)
        self.sc[S_T], self.sc[S_H] = t, h
        self.cnt[C_HISTORY] = 0
        if jacobian:
            _refresh(self.z, self.geo, self.disc.N, self.per_cell, self.par, self.jac,
                     self.sc, self.cnt, self.buf[2], self.buf[3], self.zp)
        else:                                      # state and counts as after _refresh
            self.sc[S_THETA] = 0.5
            self.cnt[C_JAC_FRESH] = 1
            self.cnt[C_LU_VALID] = 0
            self.cnt[C_JACOBIANS] += 1
            self.cnt[C_RHS] += _jacobian_residuals(self.jac[0], self.per_cell)

    def advance(self, target: float, next_check: float, collapse: float, l_low: float,
                l_high: float, h_min: float, h_max: float, fixed_step: float | None,
                max_steps: int) -> int:
        """Run the compiled loop (see :func:`_advance`); returns its code."""
        return int(_advance(self.z, self.F, self.z_old, self.stage, target, next_check,
                            collapse, l_low, l_high, h_min, h_max, fixed_step or 0.0,
                            max_steps,
                            self.disc.mass, self.geo, self.disc.N, self.per_cell, self.par,
                            self.rtol,
                            self.atol, self.layer, self.tab, self.jac, self.lu, self.hist,
                            self.sc, self.cnt, self.buf, self.out_y, self.out_F, self.zp,
                            self.Fs, self.Zs))

    @property
    def t(self) -> float:
        """Time of the current state."""
        return float(self.sc[S_T])

    @property
    def h(self) -> float:
        """The next step size."""
        return float(self.sc[S_H])

    @property
    def t_old(self) -> float:
        """Start of the last accepted step."""
        return float(self.sc[S_T_OLD])

    @property
    def l_old(self) -> float:
        """Length at the start of the last accepted step."""
        return float(self.sc[S_L_OLD])

    @property
    def reason(self) -> str:
        """Why the last rejected attempt failed."""
        return REASONS[int(self.cnt[C_REASON])]


def affine_load_row(disc: BorderedBandModel) -> tuple[float, float, float, float] | None:
    """``(c0, cQ, cV, cl)`` of the tip-load row, or ``None`` when it is not affine."""
    if disc.coupling is None:
        return (disc.p.Q, -1.0, 0.0, 0.0)
    return disc.coupling.affine
