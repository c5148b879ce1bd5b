"""Compiled (numba) kernels of the axoplasm, tested against the numpy references.

:func:`rhs_kernel` is :meth:`Discretization.rhs` (:mod:`neurogel.axoplasm.discretization`)
and :func:`rhs_jacobian_kernel` its exact derivatives.  Same formulas as the numpy
references, one loop over the cells.  The compiled stepper of :mod:`neurogel.engine.compiled`
is built from the four kernels the model hands it (:class:`neurogel.engine.protocol.
CompiledKernels`): :func:`residual` (with the border rows ``l, V, S, Q``), the exact
:func:`jacobian`, :func:`admissible` and :func:`error_weights`.  The last two and the border
rows serve the three-field model too (:mod:`neurogel.motors.kernels`), whose unknowns keep the
axoplasm's tip border.

The data they read: ``geo`` packs ``h (n), y (n + 1), dc (n - 1), dual (n), wa, wb,
tip_gap``; ``dims`` is ``(n, per_cell)``; ``par`` packs ``w, a, eps, Qc, Qmu, c0, cQ, cV, cl,
tip_frame, layer`` (the affine tip-load row ``f_Q = c0 + cQ Q + cV V + cl l``; ``tip_frame``
1 for the travelling-wave form, whose ``l`` and ``S`` rows are zero; ``layer`` the velocity
layer width that scales the error weight of ``l``), and a further model's groups after them.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numpy.typing import NDArray

__all__ = ["rhs_kernel", "rhs_jacobian_kernel", "positive_finite", "bernoulli_pair",
           "bernoulli_slope", "residual", "tip_rows", "jacobian", "source_row", "admissible",
           "error_weights", "TIP_FRAME", "LAYER"]

Array = NDArray[np.float64]
#: slots of ``par`` (see the module docstring)
TIP_FRAME, LAYER = 9, 10
# reasons of :func:`admissible`, in the codes of :class:`neurogel.engine.protocol.CompiledKernels`
_NONFINITE, _DENSITY = 1, 2


@numba.njit(cache=True, inline="always")
def bernoulli_pair(z: float) -> tuple[float, float]:
    """``(B(z), B(-z))`` from one exponential, ``B(-z) = B(z) + z``."""
    az = min(abs(z), 600.0)
    if az < 1e-5:
        b = 1.0 - 0.5 * az + az * az / 12.0
    else:
        b = az / math.expm1(az)
    return (b, b + abs(z)) if z >= 0.0 else (b + abs(z), b)


@numba.njit(cache=True, inline="always")
def bernoulli_slope(z: float) -> float:
    """``B'(z)`` of ``B(z) = z / (exp(z) - 1)``, from ``B(|z|)`` as :func:`bernoulli_pair`.

    ``B'(x) = B (1 - B) / x - B`` for ``x > 0`` (``exp(x) = 1 + x / B``), ``-1/2 + x/6``
    near 0, and ``B'(-x) = -B'(x) - 1`` (from ``B(-x) = B(x) + x``)."""
    az = min(abs(z), 600.0)
    if az < 1e-5:
        slope = -0.5 + az / 6.0
    else:
        b = az / math.expm1(az)
        slope = b * (1.0 - b) / az - b
    return slope if z >= 0.0 else -slope - 1.0


@numba.njit(cache=True)
def rhs_kernel(z: NDArray[np.float64], h: NDArray[np.float64], y: NDArray[np.float64],
               dc: NDArray[np.float64], dual: NDArray[np.float64], wa: float, wb: float,
               w: float, a: float, eps: float, Qc: float, Qmu: float, tip_frame: float,
               out: NDArray[np.float64]) -> float:
    """Fill ``out[:2N]`` (matter and momentum rows) and return the Stefan velocity.

    The mesh points move at ``y V`` (the mesh stretches with the neurite), or with
    ``tip_frame = 1`` at ``V`` (it translates with the tip: the travelling-wave form, where
    the material leaves through the base face at the upwind density,
    :attr:`Discretization.tip_frame`)."""
    n = h.size
    length = z[2 * n]
    V = z[2 * n + 1]
    Q = z[2 * n + 3]
    to_peclet = length / (1.0 - w)                # 1 / D, D = (1 - w) / l
    flux_scale = (1.0 - w) / (length * length)    # D / l
    flux_left = -tip_frame * V * z[0] / length
    for i in range(n):
        r = z[2 * i]
        if i < n - 1:
            drift = z[2 * i + 1] - ((1.0 - tip_frame) * y[i + 1] + tip_frame) * V
            pe = drift * dc[i] * to_peclet
            b_plus, b_minus = bernoulli_pair(pe)
            flux_right = flux_scale * (b_minus * r - b_plus * z[2 * i + 2]) / dc[i]
        else:
            flux_right = 0.0
        out[2 * i] = -(flux_right - flux_left) / h[i] + eps * (length - r)
        flux_left = flux_right
    dv_left = z[1] / (length * h[0])              # v = 0 at the base
    log_here = math.log(z[0])
    for k in range(n):
        vk = z[2 * k + 1]
        if k < n - 1:
            dv_right = (z[2 * k + 3] - vk) / (length * h[k + 1])
            log_next = math.log(z[2 * k + 2])
            grad_log = log_next - log_here
            log_here = log_next
        else:
            dv_right = Q - Qc
            grad_log = math.log(length) + Qmu - Q - log_here
        dual_x = length * dual[k]
        out[2 * k + 1] = (w * (dv_right - dv_left) - a * vk * dual_x
                          - (1.0 - w) * grad_log) / dual_x
        dv_left = dv_right                        # the next dual cell's left strain rate
    r_tip = length * math.exp(Qmu - Q)
    dr = wa * (z[2 * n - 2] - r_tip) + wb * (z[2 * n - 4] - r_tip)
    return z[2 * n - 1] - (1.0 - w) * dr / (length * r_tip)


@numba.njit(cache=True)
def rhs_jacobian_kernel(z: NDArray[np.float64], h: NDArray[np.float64],
                        y: NDArray[np.float64], dc: NDArray[np.float64],
                        dual: NDArray[np.float64], wa: float, wb: float, w: float, a: float,
                        eps: float, Qc: float, Qmu: float, tip_frame: float,
                        band: NDArray[np.float64], cols: NDArray[np.float64],
                        stefan: NDArray[np.float64]) -> None:
    """The exact derivatives of :func:`rhs_kernel`: its matter and momentum rows and its
    Stefan velocity.

    ``band[r, c - r + 2]`` is the derivative of row ``r < 2N`` by unknown ``c`` (the rows
    reach two unknowns either side: ``rho_hat`` of the next cells through the fluxes,
    ``v`` of the next faces through the strain rates); ``cols[r, k]`` its derivative by the
    border unknown ``z[2N + k]`` (``l, V, S, Q``: none by ``S``); ``stefan`` the Stefan
    velocity's by ``rho_hat_{N-2}``,
    ``rho_hat_{N-1}``, ``v_N``, ``l`` and ``Q``.  A Scharfetter-Gummel flux
    ``F = (1 - w) (B(-Pe) r_i - B(Pe) r_{i+1}) / (l^2 dc)`` with ``Pe = drift dc l / (1 - w)``
    has ``dF/dPe = (1 - w) ((B'(Pe) + 1) r_i - B'(Pe) r_{i+1}) / (l^2 dc)``
    (:func:`bernoulli_slope`)."""
    n = h.size
    length = z[2 * n]
    V = z[2 * n + 1]
    Q = z[2 * n + 3]
    one_w = 1.0 - w
    to_peclet = length / one_w                    # as in rhs_kernel
    flux_scale = one_w / (length * length)
    band[:, :] = 0.0
    cols[:, :] = 0.0
    # matter rows: -(F_right - F_left) / h_i + eps (l - r_i)
    left_r = left_v = left_l = left_V = left_prev = 0.0     # dF_left by r_{i-1}, v_{i-1}, ...
    if tip_frame != 0.0:                                    # outflow -V r_0 / l at the base
        left_prev = -tip_frame * V / length                  # (by r_0: the row's own unknown)
        left_V = -tip_frame * z[0] / length
        left_l = tip_frame * V * z[0] / (length * length)
    for i in range(n):
        r = z[2 * i]
        row = 2 * i
        inv_h = 1.0 / h[i]
        band[row, 0] = left_r * inv_h
        band[row, 1] = left_v * inv_h
        own = -eps
        own += left_prev * inv_h
        dl = eps + left_l * inv_h
        dV = left_V * inv_h
        if i < n - 1:
            mesh_speed = (1.0 - tip_frame) * y[i + 1] + tip_frame
            drift = z[2 * i + 1] - mesh_speed * V
            scale = dc[i] * to_peclet                        # dPe / d(drift)
            pe = drift * scale
            b_plus, b_minus = bernoulli_pair(pe)
            slope = bernoulli_slope(pe)
            c = flux_scale / dc[i]
            r_next = z[2 * i + 2]
            flux = c * (b_minus * r - b_plus * r_next)
            d_pe = c * ((slope + 1.0) * r - slope * r_next)
            d_r, d_next, d_v = c * b_minus, -c * b_plus, d_pe * scale
            d_V = -d_pe * scale * mesh_speed
            d_l = -2.0 * flux / length + d_pe * pe / length
            own -= d_r * inv_h
            band[row, 3] = -d_v * inv_h
            band[row, 4] = -d_next * inv_h
            dl -= d_l * inv_h
            dV -= d_V * inv_h
            left_r, left_v, left_prev, left_l, left_V = d_r, d_v, d_next, d_l, d_V
        band[row, 2] = own
        cols[row, 0] = dl
        cols[row, 1] = dV
    # momentum rows: (w (dv_right - dv_left) - (1 - w) grad_log) / dual_x - a v_k
    dv_left = z[1] / (length * h[0])                         # v = 0 at the base
    log_here = math.log(z[0])
    for k in range(n):
        row = 2 * k + 1
        dual_x = length * dual[k]
        vk = z[2 * k + 1]
        left = w / (length * h[k] * dual_x)                  # d(w dv_left / dual_x) / dv_k
        if k > 0:
            band[row, 0] = left
        band[row, 1] = one_w / (z[2 * k] * dual_x)
        own = -left - a
        if k < n - 1:
            right = w / (length * h[k + 1] * dual_x)
            dv_right = (z[2 * k + 3] - vk) / (length * h[k + 1])
            own -= right
            band[row, 3] = -one_w / (z[2 * k + 2] * dual_x)
            band[row, 4] = right
            log_next = math.log(z[2 * k + 2])
            grad_log = log_next - log_here
            log_here = log_next
            # the strain-rate terms scale as 1 / l^2, the density term as 1 / l
            cols[row, 0] = (-2.0 * w * (dv_right - dv_left) + one_w * grad_log) / (
                dual_x * length)
            dv_left = dv_right                               # the next cell's left face
        else:
            grad_log = math.log(length) + Qmu - Q - log_here
            cols[row, 0] = (-w * (Q - Qc) + 2.0 * w * dv_left + one_w * grad_log
                            - one_w) / (dual_x * length)
            cols[row, 3] = 1.0 / dual_x
        band[row, 2] = own
    # the Stefan velocity v_N - (1 - w) dr / (l r_tip), r_tip = l exp(Qmu - Q)
    r_tip = length * math.exp(Qmu - Q)
    K = one_w / (length * r_tip)
    dr = wa * (z[2 * n - 2] - r_tip) + wb * (z[2 * n - 4] - r_tip)
    stefan[0] = -K * wb
    stefan[1] = -K * wa
    stefan[2] = 1.0
    stefan[3] = (2.0 * K * dr + K * (wa + wb) * r_tip) / length
    stefan[4] = -K * (dr + (wa + wb) * r_tip)


@numba.njit(cache=True)
def positive_finite(z: NDArray[np.float64], n: int) -> int:
    """0 if ``z`` is finite with ``rho_hat_i = z[2i] > 0`` (``i < n``) and ``l = z[2n] > 0``;
    1 if some entry is not finite; 2 if a density or the length is not positive."""
    bad = 0
    for i in range(z.size):
        if not math.isfinite(z[i]):
            return 1
    for i in range(n):
        if not z[2 * i] > 0.0:
            bad = 2
    if not z[2 * n] > 0.0:
        bad = 2
    return bad


@numba.njit(cache=True)
def tip_rows(z: Array, geo: Array, n: int, par: Array, out: Array) -> None:
    """``f(z)`` of :meth:`Discretization.rhs` with the affine tip-load row, for ``z`` in
    the axoplasm's layout (``2 n + 4`` unknowns)."""
    h = geo[0:n]
    y = geo[n:2 * n + 1]
    dc = geo[2 * n + 1:3 * n]
    dual = geo[3 * n:4 * n]
    wa, wb = geo[4 * n], geo[4 * n + 1]
    stefan = rhs_kernel(z, h, y, dc, dual, wa, wb, par[0], par[1], par[2], par[3], par[4],
                        par[TIP_FRAME], out)
    m = 2 * n
    length, V, Q = z[m], z[m + 1], z[m + 3]
    out[m + 1] = stefan - V
    s = 0.0
    for i in range(n):
        s += h[i] * z[2 * i]
    moving = 1.0 - par[TIP_FRAME]
    out[m] = moving * V
    out[m + 2] = moving * par[2] * (length - s)
    out[m + 3] = par[5] + par[6] * Q + par[7] * V + par[8] * length


@numba.njit(cache=True)
def residual(z: Array, geo: Array, dims: NDArray[np.int64], par: Array, out: Array) -> None:
    """The axoplasm's compiled residual (:func:`tip_rows` on ``n = dims[0]`` cells)."""
    tip_rows(z, geo, dims[0], par, out)


@numba.njit(cache=True)
def source_row(geo: Array, n: int, p: int, par: Array, JC: Array, JD: Array) -> None:
    """Clear the border rows ``JC``, ``JD`` and write the exact source row ``S`` (zero in
    the tip frame), for a model with ``p`` unknowns per cell and the tip border."""
    h = geo[0:n]
    moving = 1.0 - par[TIP_FRAME]
    JC[:, :] = 0.0
    JD[:, :] = 0.0
    eps = moving * par[2]
    for i in range(n):
        JC[2, p * i] = -eps * h[i]
    JD[2, 0] = eps


@numba.njit(cache=True)
def jacobian(z: Array, f0: Array, geo: Array, dims: NDArray[np.int64], par: Array, Jb: Array,
             JB: Array, JC: Array, JD: Array, work: Array, zp: Array) -> None:
    """The axoplasm's exact Jacobian at ``z``: the matter and momentum rows and the Stefan
    velocity from :func:`rhs_jacobian_kernel`, the border rows of :func:`tip_rows` from
    their formulas (``f0``, ``work`` and ``zp`` are not needed)."""
    n = dims[0]
    m = 2 * n
    h = geo[0:n]
    moving = 1.0 - par[TIP_FRAME]
    source_row(geo, n, 2, par, JC, JD)
    stefan = np.empty(5)
    rhs_jacobian_kernel(z, h, geo[n:2 * n + 1], geo[2 * n + 1:3 * n], geo[3 * n:4 * n],
                        geo[4 * n], geo[4 * n + 1], par[0], par[1], par[2], par[3],
                        par[4], par[TIP_FRAME], Jb, JB, stefan)
    JC[1, m - 4], JC[1, m - 2], JC[1, m - 1] = stefan[0], stefan[1], stefan[2]
    JD[0, 1] = moving                        # dl/dt = V
    JD[1, 0], JD[1, 1], JD[1, 3] = stefan[3], -1.0, stefan[4]
    JD[3, 0], JD[3, 1], JD[3, 3] = par[8], par[7], par[6]   # c0 + cQ Q + cV V + cl l


@numba.njit(cache=True)
def admissible(z: Array, geo: Array, dims: NDArray[np.int64], par: Array) -> int:
    """Reason code of :meth:`Discretization.admissible` (0 when ``z`` can be evaluated):
    finite, positive densities ``z[p i]`` and length ``z[p n]``, a representable tip density
    (``p = dims[1]`` unknowns per cell)."""
    n, p, Qmu = dims[0], dims[1], par[4]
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
    return 0


@numba.njit(cache=True)
def error_weights(y: Array, geo: Array, dims: NDArray[np.int64], par: Array, rtol: float,
                  atol: float, out: Array) -> None:
    """Error weights of :meth:`Discretization.error_weights` (and of the motor model's:
    ``c_hat`` like ``rho_hat``, the motor exchange uncontrolled)."""
    n, p, layer = dims[0], dims[1], par[LAYER]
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
