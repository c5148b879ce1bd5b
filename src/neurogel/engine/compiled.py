"""The ESDIRK step loop of :mod:`neurogel.engine.stepper`, compiled whole (numba), built from
a model's own kernels.

At ``N <= 400`` cells a step of the Python stepper spends most of its time in interpreter
work around the compiled residual and solves (about 0.35 ms per step at ``N = 400``).  Here
everything between two events of a controller (a save time, a state check, a regrid, a
collapse, a failure) runs in one compiled call: the model's residual, its Jacobian written
straight into the bordered banded storage, the factorisation of ``M - h gamma J``, the Newton
solves of the implicit stages of the tableau (:mod:`neurogel.engine.tableaus`), the embedded
error estimate and the step-size control; also the consistent algebraic unknowns of a new
state.  The formulas and the decisions are those of
:class:`neurogel.engine.stepper.ReferenceStepper` and of its controller
:meth:`ReferenceStepper.advance`, against which the tests compare it.

The loop knows no model.  A model hands it its compiled residual, Jacobian, admissibility and
error weights with their data (:class:`neurogel.engine.protocol.CompiledKernels`); they are
called through first-class function pointers of fixed signatures, so the loop is compiled
once for every model (and cached), and a model's kernels compile only when it runs.  The
bandwidths and the border size are read from the shapes of the Jacobian and factor arrays,
the border's reach into the band from the model's declared pattern
(:meth:`~neurogel.engine.protocol.BorderedBandModel.border_layout`), the unknowns per cell
(the groups of the error norm), the length ``l`` and its rate ``V`` from the model's indices.
A model without compiled kernels runs on the Python reference stepper.

The state and the counters live in small arrays (``sc``, ``cnt``; slots below) that the
compiled functions update in place.
"""

from __future__ import annotations

import math
import sys
import threading
import warnings
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

import numba
import numpy as np
from numba import types
from numba.core import cgutils
from numba.core.errors import NumbaExperimentalFeatureWarning
from numba.extending import intrinsic
from numpy.typing import NDArray

from .linalg import _band_factor, _band_solve, row_width
from .protocol import BorderedBandModel, CompiledKernels
from .stepper import (
    ADVANCE_COLLAPSE,
    ADVANCE_FIXED_FAILED,
    ADVANCE_MAX_STEPS,
    ADVANCE_STEP,
    ADVANCE_UNDERFLOW,
    NEWTON_KAPPA,
    NEWTON_MAX_ITER,
    ReferenceStepper,
    StepStats,
)
from .tableaus import Tableau

# NEWTON_KAPPA = 0.1 and NEWTON_MAX_ITER = 6 are compile-time constants of the functions below,
# whose numba cache is keyed on this file: keep these figures equal to stepper.py's, so
# that a change there changes this file and the cache is rebuilt.

__all__ = ["CompiledStepper", "KERNEL_SIGNATURES", "engine_stepper", "compile_notice"]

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
# slots of the model's index vector ``ix``
I_N, I_P, I_L, I_V, I_JRES = range(5)

_V1 = types.float64[::1]
_V2 = types.float64[:, ::1]
_I1 = types.int64[::1]
#: The signatures of :class:`~neurogel.engine.protocol.CompiledKernels`' functions.
KERNEL_SIGNATURES = (
    types.void(_V1, _V1, _I1, _V1, _V1),                                   # residual
    types.void(_V1, _V1, _V1, _I1, _V1, _V2, _V2, _V2, _V2, _V1, _V1),     # jacobian
    types.int64(_V1, _V1, _I1, _V1),                                       # admissible
    types.void(_V1, _V1, _I1, _V1, types.float64, types.float64, _V1),     # weights
)
# numba calls its first-class function types experimental; they are what lets one compiled
# loop call any model's kernels
warnings.filterwarnings("ignore", category=NumbaExperimentalFeatureWarning,
                        message="First-class function type")


def _function_of(signature: types.Signature) -> object:
    """An intrinsic that makes the first-class function of ``signature`` from the addresses
    of a compiled kernel (its C wrapper and its native function, as numba stores them), so
    that Python hands the loop plain integers (no lookup per call) and the loop calls the
    kernel natively."""
    ftype = types.FunctionType(signature)

    @intrinsic
    def make(typingctx: object, c_addr: types.Type, jit_addr: types.Type) -> tuple:
        def codegen(context: object, builder: object, sig: object, args: tuple) -> object:
            voidptr = context.get_value_type(types.voidptr)
            value = cgutils.create_struct_proxy(ftype)(context, builder)
            value.c_addr = builder.inttoptr(args[0], voidptr)
            value.jit_addr = builder.inttoptr(args[1], voidptr)
            value.py_addr = context.get_constant_null(types.voidptr)
            return value._getvalue()
        return ftype(types.int64, types.int64), codegen

    return make


_RESIDUAL, _JACOBIAN, _ADMISSIBLE, _WEIGHTS = (_function_of(s) for s in KERNEL_SIGNATURES)


@numba.njit(cache=True)
def _kernels(addr: NDArray[np.int64]) -> tuple:
    """The model's four kernels from their addresses (see :class:`_Kernel`)."""
    return (_RESIDUAL(addr[0], addr[1]), _JACOBIAN(addr[2], addr[3]),
            _ADMISSIBLE(addr[4], addr[5]), _WEIGHTS(addr[6], addr[7]))


@numba.njit(cache=True)
def _rms_norm(x: Array, wgt: Array, mass: Array, n: int, p: int, differential: bool
              ) -> float:
    """:func:`neurogel.engine.stepper.rms_norm`: the root mean square over the cells of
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


@numba.njit(cache=True)
def _solve(W: Array, L: Array, piv: NDArray[np.int64], C: Array, AinvB: Array, Sinv: Array,
           layout: tuple, rhs: Array, out: Array) -> None:
    """``out = K^{-1} rhs`` for the bordered matrix of :func:`_factor`.

    The bordered solve of :class:`neurogel.engine.linalg.BorderedLU` over the border's
    entries only (``layout``: the border columns that reach the band, and for each border
    row the band columns it reaches; :class:`~neurogel.engine.protocol.BorderLayout`).
    """
    columns, row_ptr, row_cols = layout
    m = W.shape[0]
    nb = Sinv.shape[0]
    for r in range(m):
        out[r] = rhs[r]
    _band_solve(W, L, piv, out)
    r_b = np.empty(nb)
    for i in range(nb):
        acc = 0.0
        for q in range(row_ptr[i], row_ptr[i + 1]):
            acc += C[i, row_cols[q]] * out[row_cols[q]]
        r_b[i] = rhs[m + i] - acc
    for j in range(nb):
        acc = Sinv[j, 0] * r_b[0]
        for k in range(1, nb):
            acc += Sinv[j, k] * r_b[k]
        out[m + j] = acc
    if columns.size == 3:                      # written out (no scratch vector) for three
        j0, j1, j2 = columns[0], columns[1], columns[2]
        x0, x1, x2 = out[m + j0], out[m + j1], out[m + j2]
        for i in range(m):
            out[i] -= AinvB[j0, i] * x0 + AinvB[j1, i] * x1 + AinvB[j2, i] * x2
        return
    acc = np.zeros(m)                          # (A^{-1} B) x_2, summed as the columns come
    for j in columns:
        x = out[m + j]
        for i in range(m):
            acc[i] += AinvB[j, i] * x
    for i in range(m):
        out[i] -= acc[i]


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
def _factor(Jb: Array, JB: Array, JC: Array, JD: Array, hd: float, mass: Array,
            layout: tuple, Wm: Array, Lm: Array, piv: NDArray[np.int64], C: Array,
            AinvB: Array, Sinv: Array, algebraic: bool) -> bool:
    """Bordered banded LU (:class:`neurogel.engine.linalg.BorderedLU`) of ``M - hd J``, or
    with ``algebraic`` of ``J`` with the differential rows replaced by unit rows (Newton on
    the algebraic unknowns alone); False when it is singular or not finite.  ``AinvB[j]``
    is ``A^{-1}`` times the border column ``j`` (a row per column, so that each is solved by
    :func:`neurogel.engine.linalg._band_solve` in place).

    Compiled callers pass ``algebraic`` as ``np.bool_``: a literal ``True`` or ``False``
    would compile this function once for each value."""
    columns, row_ptr, row_cols = layout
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
    AinvB[:, :] = 0.0                            # columns off the band stay zero
    for j in columns:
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
                val += 1.0                       # the differential border rows
            schur[i, j] = val
    for j in range(nb):                          # C A^{-1} B over C's entries only
        for i in range(nb):
            acc = 0.0
            for q in range(row_ptr[i], row_ptr[i + 1]):
                acc += C[i, row_cols[q]] * AinvB[j, row_cols[q]]
            schur[i, j] -= acc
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
def _consistent(z: Array, mass: Array, addr: NDArray[np.int64], data: tuple,
                ix: NDArray[np.int64], layout: tuple, jac: tuple, lu: tuple, f: Array,
                work: Array, zp: Array) -> int:
    """Newton on the algebraic rows for fixed differential unknowns,
    in place on ``z`` (:func:`neurogel.engine.stepper.consistent_state`).  The
    Jacobian is kept while the steps shrink at least tenfold (simplified Newton; a regrid
    moves the algebraic unknowns little).  Returns 0 on failure, 1 on success with ``jac``
    holding the Jacobian at the state given, 2 on success when it was consistent already
    (no Jacobian computed)."""
    residual, jacobian, admissible, weights = _kernels(addr)
    geo, dims, par = data
    Jb, JB, JC, JD = jac
    Wm, Lm, piv, C, AinvB, Sinv = lu
    size = z.size
    refresh = True
    s_prev = math.inf
    for _ in range(30):
        if admissible(z, geo, dims, par):
            return 0
        residual(z, geo, dims, par, f)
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
            jacobian(z, f, geo, dims, par, Jb, JB, JC, JD, work, zp)
            if not _factor(Jb, JB, JC, JD, 1.0, mass, layout, Wm, Lm, piv, C, AinvB, Sinv,
                           np.bool_(True)):
                return 0
        for k in range(size):
            if mass[k] > 0.0:
                f[k] = 0.0
        step = zp                                 # (-J_alg) step = f
        _solve(Wm, Lm, piv, C, AinvB, Sinv, layout, f, step)
        s_max, z_max = 0.0, 0.0
        for k in range(size):
            z[k] += step[k]
            s_max = max(s_max, abs(step[k]))
        for k in range(size):
            if not mass[k] > 0.0:
                z_max = max(z_max, abs(z[k]))
        if admissible(z, geo, dims, par):
            return 0
        if s_max <= 1e-14 * (1.0 + z_max):
            return 1
        refresh = s_max > 0.1 * s_prev
        s_prev = s_max
    residual(z, geo, dims, par, f)
    f_max = 0.0
    for k in range(size):
        if not mass[k] > 0.0:
            f_max = max(f_max, abs(f[k]))
    return 1 if f_max < 1e-9 else 0


@numba.njit(cache=True)
def _solve_stage(z: Array, psi: Array, hg: float, wgt: Array, mass: Array, kern: tuple,
                 data: tuple, ix: NDArray[np.int64], layout: tuple, lu: tuple, sc: Array,
                 cnt: NDArray[np.int64], f: Array, dz: Array) -> tuple[int, float]:
    """Newton for ``M (z - psi) - hg f(z) = 0`` in place on ``z``; ``(reason, rate)``."""
    residual, jacobian, admissible, weights = kern
    geo, dims, par = data
    Wm, Lm, piv, C, AinvB, Sinv = lu
    size = z.size
    prev = math.inf
    rate = 0.0
    converged = False
    for it in range(NEWTON_MAX_ITER):
        reason = admissible(z, geo, dims, par)
        if reason:
            return reason, rate
        residual(z, geo, dims, par, f)
        cnt[C_RHS] += 1
        for k in range(size):
            f[k] = mass[k] * (z[k] - psi[k]) - hg * f[k]
        _solve(Wm, Lm, piv, C, AinvB, Sinv, layout, f, dz)
        cnt[C_NEWTON] += 1
        for k in range(size):
            dz[k] = -dz[k]
            z[k] += dz[k]
        norm = _rms_norm(dz, wgt, mass, ix[I_N], ix[I_P], np.bool_(False))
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
    return admissible(z, geo, dims, par), rate


@numba.njit(cache=True)
def _attempt(y: Array, F1: Array, h: float, out_y: Array, out_F: Array, stage: Array,
             mass: Array, kern: tuple, data: tuple, ix: NDArray[np.int64], layout: tuple,
             rtol: float, atol: float, tab: tuple, jac: tuple, lu: tuple, hist: tuple,
             sc: Array, cnt: NDArray[np.int64], buf: tuple, Fs: Array, Zs: Array
             ) -> tuple[bool, int, float, float]:
    """One ESDIRK step (:meth:`ReferenceStepper.attempt`); ``(accepted, reason, error,
    rate)``.  On success ``out_y``, ``out_F`` hold the new state and its stage derivative
    and ``stage`` the rate ``V`` of the length at every stage; ``Fs`` holds the stage
    derivatives."""
    A, c, E, gamma = tab
    weights = kern[3]
    geo, dims, par = data
    Jb, JB, JC, JD = jac
    Wm, Lm, piv, C, AinvB, Sinv = lu
    y_prev, F_prev = hist
    wgt, psi, f, dz = buf
    size = y.size
    stages = c.size
    hg = h * gamma
    weights(y, geo, dims, par, rtol, atol, wgt)
    if cnt[C_LU_VALID] == 0 or sc[S_LU_H] != h:
        if not _factor(Jb, JB, JC, JD, hg, mass, layout, Wm, Lm, piv, C, AinvB, Sinv,
                       np.bool_(False)):
            cnt[C_LU_VALID] = 0
            return False, _NEWTON, math.inf, 0.0    # a singular Newton matrix: smaller h
        cnt[C_FACTORIZATIONS] += 1
        cnt[C_LU_VALID] = 1
        sc[S_LU_H] = h
    for k in range(size):
        Fs[0, k] = F1[k]
    stage[0] = y[ix[I_V]]
    rate = 0.0
    for i in range(1, stages):
        # psi, and the guess (:func:`neurogel.engine.stepper._stage_guess` from i = 2)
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
        reason, rate_i = _solve_stage(out_y, psi, hg, wgt, mass, kern, data, ix, layout,
                                      lu, sc, cnt, f, dz)
        rate = max(rate, rate_i)
        if reason:
            return False, reason, math.inf, rate_i
        for k in range(size):
            Fs[i, k] = (out_y[k] - psi[k]) / hg if mass[k] > 0.0 else 0.0
            Zs[i, k] = out_y[k]
        stage[i] = out_y[ix[I_V]]
    for k in range(size):
        out_F[k] = Fs[stages - 1, k]
        acc = 0.0
        if mass[k] > 0.0:
            for j in range(stages):
                acc += E[j] * Fs[j, k]
        f[k] = h * acc
    filtered = dz
    _solve(Wm, Lm, piv, C, AinvB, Sinv, layout, f, filtered)
    weights(out_y, geo, dims, par, rtol, atol, wgt)
    error = _rms_norm(filtered, wgt, mass, ix[I_N], ix[I_P], np.bool_(True))
    if not math.isfinite(error):
        return False, _NONFINITE, math.inf, rate
    return error <= 1.0, _OK if error <= 1.0 else _ERROR, error, rate


@numba.njit(cache=True)
def _step_factor(error: float) -> float:
    """:func:`neurogel.engine.stepper.next_step_factor`."""
    if error <= 0.0:
        return 4.0
    return min(4.0, max(0.2, 0.9 * error ** (-1.0 / 3.0)))


@numba.njit(cache=True)
def _refresh(z: Array, kern: tuple, data: tuple, ix: NDArray[np.int64], jac: tuple,
             sc: Array, cnt: NDArray[np.int64], f: Array, work: Array, zp: Array) -> None:
    """A fresh Jacobian at ``z`` (and its counts)."""
    residual, jacobian, admissible, weights = kern
    geo, dims, par = data
    Jb, JB, JC, JD = jac
    residuals = ix[I_JRES]
    if residuals:                                 # differences: the unperturbed residual
        residual(z, geo, dims, par, f)
        cnt[C_RHS] += residuals
    jacobian(z, f, geo, dims, par, Jb, JB, JC, JD, work, zp)
    sc[S_THETA] = 0.5
    cnt[C_JACOBIANS] += 1
    cnt[C_JAC_FRESH] = 1
    cnt[C_LU_VALID] = 0


@numba.njit(cache=True)
def _refresh_entry(z: Array, addr: NDArray[np.int64], data: tuple, ix: NDArray[np.int64],
                   jac: tuple, sc: Array, cnt: NDArray[np.int64], f: Array, work: Array,
                   zp: Array) -> None:
    """:func:`_refresh` for a caller in Python."""
    _refresh(z, _kernels(addr), data, ix, jac, sc, cnt, f, work, zp)


@numba.njit(cache=True)
def _advance(z: Array, F: Array, z_old: Array, stage: Array, target: float, next_check: float,
             collapse: float, l_low: float, l_high: float, h_min: float, h_max: float,
             fixed_step: float, max_steps: int, mass: Array, addr: NDArray[np.int64],
             data: tuple,
             ix: NDArray[np.int64], layout: tuple, rtol: float, atol: float, tab: tuple,
             jac: tuple, lu: tuple, hist: tuple, sc: Array, cnt: NDArray[np.int64], buf: tuple,
             out_y: Array, out_F: Array, zp: Array, Fs: Array, Zs: Array) -> int:
    """Steps from ``(sc[S_T], z, F)`` until an accepted step reaches ``target``, passes
    ``next_check``, leaves ``[l_low, l_high]`` or falls below ``collapse``, or a failure;
    the controller of :meth:`ReferenceStepper.advance`."""
    kern = _kernels(addr)
    y_prev, F_prev = hist
    wgt, psi, f, dz = buf
    size = z.size
    il = ix[I_L]
    while True:
        t, h = sc[S_T], min(sc[S_H], h_max)
        clipped = t + h >= target - 1e-12 * max(1.0, abs(target))
        h_try = target - t if clipped else h
        accepted, reason, error, rate = _attempt(z, F, h_try, out_y, out_F, stage, mass, kern,
                                                 data, ix, layout, rtol, atol, tab, jac, lu,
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
                    _refresh(z, kern, data, ix, jac, sc, cnt, f, dz, zp)
                    h = h_try
            sc[S_H] = h
            if h < h_min:
                return ADVANCE_UNDERFLOW
            continue
        cnt[C_STEPS] += 1
        sc[S_L_OLD] = z[il]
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
        length = z[il]
        if length <= collapse:
            return ADVANCE_COLLAPSE
        if rate > 0.05:
            _refresh(z, kern, data, ix, jac, sc, cnt, f, dz, zp)
        if clipped or t >= next_check or not (l_low <= length <= l_high):
            return ADVANCE_STEP


# ---------------------------------------------------------------------- Python face
class CompiledStepper:
    """The compiled stepper on a model that supplies compiled kernels
    (:meth:`~neurogel.engine.protocol.BorderedBandModel.compiled_kernels`).

    Parameters
    ----------
    disc : BorderedBandModel
        The semi-discretisation.
    rtol, atol : float
        Tolerances of the local error estimate (:meth:`ReferenceStepper.weights`).
    tableau : Tableau
        The ESDIRK pair (:mod:`neurogel.engine.tableaus`).

    Raises
    ------
    ValueError
        When the model supplies no compiled kernels (it runs on the reference stepper).
    """

    def __init__(self, disc: BorderedBandModel, rtol: float, atol: float,
                 tableau: Tableau) -> None:
        self.rtol, self.atol = float(rtol), float(atol)
        self.tableau = tableau
        self.tab = (np.ascontiguousarray(tableau.A), np.ascontiguousarray(tableau.c),
                    np.ascontiguousarray(tableau.E), tableau.gamma)
        self.sc = np.zeros(N_SCALARS)
        self.cnt = np.zeros(N_COUNTERS, dtype=np.int64)
        self._bind(disc)

    def _bind(self, disc: BorderedBandModel) -> None:
        kernels = disc.compiled_kernels()
        if kernels is None:
            raise ValueError("the model supplies no compiled kernels: "
                             f"{disc.uncompiled_reason()}")
        self.disc = disc
        self.kernels = kernels
        self.kern = _pointers(kernels)
        self.addr = np.array([a for k in self.kern for a in k.addresses], dtype=np.int64)
        self.data = (kernels.geo, kernels.dims, kernels.par)
        self.ix = np.array([disc.N, disc.per_cell, disc.il, disc.iV,
                            kernels.jacobian_residuals], dtype=np.int64)
        key = (type(disc), disc.N, disc.size)     # the structure, see border_layout
        self.layout = _LAYOUTS.get(key)
        if self.layout is None:
            layout = disc.border_layout()
            self.layout = _LAYOUTS[key] = (layout.columns, layout.row_ptr, layout.row_cols)
        m, size, kl, nb = disc.band_size, disc.size, disc.half_band, disc.n_border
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
        args = self._consistent_args(z)
        code = _consistent(*args)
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
        residual, jacobian = self.kern[0], self.kern[1]
        geo, dims, par = self.data
        f, work, zp, dz = (np.zeros(z.size) for _ in range(4))
        residual(z, geo, dims, par, f)
        jacobian(z, f, geo, dims, par, *self.steady_jac, work, zp)
        if not _factor(*self.steady_jac, H, self.disc.mass, self.layout, *self.steady_lu,
                       False):
            return z, False
        _solve(*self.steady_lu, self.layout, H * f, dz)
        if not np.all(np.isfinite(dz)):
            return z, False
        return z + dz, True

    def shift_invert(self, x: Array) -> Array:
        """``(M - H J)^{-1} M x`` with the factors of the last :meth:`steady_step`."""
        out = np.zeros(x.size)
        _solve(*self.steady_lu, self.layout, np.asarray(x, dtype=float) * self.disc.mass,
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
            args = self._refresh_args(self.z)
            _refresh_entry(*args)
        else:                                      # state and counts as after _refresh
            self.sc[S_THETA] = 0.5
            self.cnt[C_JAC_FRESH] = 1
            self.cnt[C_LU_VALID] = 0
            self.cnt[C_JACOBIANS] += 1
            self.cnt[C_RHS] += self.ix[I_JRES]

    def advance(self, target: float, next_check: float, collapse: float, l_low: float,
                l_high: float, h_min: float, h_max: float, fixed_step: float | None,
                max_steps: int) -> int:
        """Run the compiled loop (see :func:`_advance`); returns its code."""
        args = self._advance_args(self.z, self.F, target, next_check, collapse, l_low,
                                  l_high, h_min, h_max, fixed_step or 0.0, max_steps)
        return int(_advance(*args))

    def _consistent_args(self, z: Array) -> tuple:
        return (z, self.disc.mass, self.addr, self.data, self.ix, self.layout, self.jac,
                self.lu, self.buf[2], self.buf[3], self.zp)

    def _refresh_args(self, z: Array) -> tuple:
        return (z, self.addr, self.data, self.ix, self.jac, self.sc, self.cnt, self.buf[2],
                self.buf[3], self.zp)

    def _advance_args(self, z: Array, F: Array, target: float, next_check: float,
                      collapse: float, l_low: float, l_high: float, h_min: float,
                      h_max: float, fixed_step: float, max_steps: int) -> tuple:
        return (z, F, self.z_old, self.stage, float(target), float(next_check),
                float(collapse), float(l_low), float(l_high), float(h_min), float(h_max),
                float(fixed_step), int(max_steps), self.disc.mass, self.addr, self.data,
                self.ix, self.layout, self.rtol, self.atol, self.tab, self.jac, self.lu,
                self.hist, self.sc, self.cnt, self.buf, self.out_y, self.out_F, self.zp,
                self.Fs, self.Zs)

    def prepare(self) -> None:
        """Compile (or load from numba's cache) the step loop for this model's kernels, and
        the factorisation and solve of :meth:`steady_step`, without stepping."""
        z = self.out_y
        for dispatcher, args in (
                (_consistent, self._consistent_args(z)), (_refresh_entry, self._refresh_args(z)),
                (_advance, self._advance_args(z, self.out_F, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                                              0.0, 1)),
                (_factor, (*self.steady_jac, 1.0, self.disc.mass, self.layout,
                           *self.steady_lu, False)),
                (_solve, (*self.steady_lu, self.layout, z, self.zp))):
            dispatcher.compile(tuple(numba.typeof(a) for a in args))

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


class _Kernel:
    """A model's compiled kernel for the step loop: the addresses of its C wrapper and of
    its native function (looked up once; the loop makes the function of them, see
    :func:`_function_of`), and the dispatcher for calls from Python."""

    def __init__(self, dispatcher: object, signature: types.Signature) -> None:
        dispatcher.compile(signature)                     # or load it from the cache
        result = dispatcher.get_compile_result(signature)
        library, names = result.library, result.fndesc
        self.addresses = (library.get_pointer_to_function(names.llvm_cfunc_wrapper_name),
                          library.get_pointer_to_function(names.llvm_func_name))
        self.dispatcher = dispatcher

    def __call__(self, *args: object) -> object:
        return self.dispatcher(*args)


_KERNELS: dict[object, _Kernel] = {}
#: border layouts by (model class, cells, size): a regrid, a polish and a wave polish build
#: new models of a structure already seen
_LAYOUTS: dict[tuple[type, int, int], tuple] = {}


def _pointers(kernels: CompiledKernels) -> tuple[_Kernel, ...]:
    """The model's four kernels as pointers, each compiled for its signature of
    :data:`KERNEL_SIGNATURES` (loaded from the cache after the first run)."""
    funcs = (kernels.residual, kernels.jacobian, kernels.admissible, kernels.weights)
    out = []
    for func, signature in zip(funcs, KERNEL_SIGNATURES, strict=True):
        kernel = _KERNELS.get(func)                     # one signature per kernel
        if kernel is None:
            kernel = _KERNELS[func] = _Kernel(func, signature)
        out.append(kernel)
    return tuple(out)


def engine_stepper(model: BorderedBandModel, rtol: float, atol: float, tableau: Tableau,
                   compiled: bool = True) -> CompiledStepper | ReferenceStepper:
    """The compiled stepper for a model that supplies compiled kernels (when ``compiled``),
    else the Python :class:`~neurogel.engine.stepper.ReferenceStepper`."""
    if compiled and model.compiled_kernels() is not None:
        return CompiledStepper(model, rtol, atol, tableau)
    return ReferenceStepper(model, rtol, atol, tableau)


@contextmanager
def compile_notice(what: str, seconds: float, after: float = 0.5,
                   stream: TextIO | None = None) -> Iterator[None]:
    """Say on ``stream`` (standard error), in one line, that ``what`` is being compiled and
    takes about ``seconds``, when the block is still running ``after`` seconds in (numba's
    cache then missed: a first run after an install or a change of the code)."""
    out = sys.stderr if stream is None else stream

    def say() -> None:
        print(f"compiling {what} (numba, once: about {seconds:.0f} s of CPU; later runs load "
              "it from the cache)", file=out, flush=True)

    timer = threading.Timer(after, say)
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
