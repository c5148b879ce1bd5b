"""Travelling waves (motile states) of the three-field model, solved directly.

In the tip frame ``xi = x - l(t) <= 0`` a wave moving at the constant speed ``V`` has the
microtubule flux ``f = rho (v - V) - (1 - w) rho'`` and the motor flux
``g = c (v - V) - D c'`` (Eqs. Model_final and mot_bal in the moving frame), so that

    (1 - w)(log rho)' = v - V - f / rho,     f' = eps (1 - rho),
    D c'              = c (v - V) - g,       g' = (1 - c) / tau_c,
    w v'              = sigma - w Qc c + (1 - w)(log rho - Qmu),     sigma' = a v,

with, at the tip, ``f = 0`` (Stefan condition), ``rho = exp(Qmu - Q)``, ``c = c_tip``,
``sigma = Q`` and, far behind it (a truncated ``xi = -L``), the homogeneous state
``v = 0``, ``f = -V``, ``g = -V`` (``rho = c = 1`` at rest in the lab frame).  ``V`` is the
unknown parameter: positive above the stalling threshold (motile), negative below it (a
static state of infinite length is the ``V = 0`` wave).  Solved by
``scipy.integrate.solve_bvp`` on a mesh graded towards the tip, from exponential layers with
the meta-model velocity as the first guess.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_bvp

from ..analytic import metamodel
from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, Status
from .parameters import MotorParameters
from .steady import _check_mesh

__all__ = ["MotorWave", "travelling_wave", "MotorThreshold", "stalling_threshold"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class MotorWave(SolverResult):
    """A travelling wave: speed ``velocity``, status, and tip-frame profiles (``xi <= 0``)."""

    velocity: float
    status: Status
    message: str
    domain_length: float
    xi: Array
    rho: Array
    c: Array
    v: Array
    sigma: Array


def _decay(diffusivity: float, V: float, rate: float) -> float:
    """Decay length behind the tip of ``diffusivity u'' + V u' - rate u = 0``."""
    return 2.0 * diffusivity / (-V + math.sqrt(V * V + 4.0 * diffusivity * rate))


def _domain(p: Dimensionless, m: MotorParameters, V: float, n_widths: float) -> float:
    widths = [p.density_layer_width, p.velocity_layer_width,
              _decay(1.0 - p.w, V, p.eps), 1.0]
    if not m.homogeneous:
        widths.append(_decay(m.D, V, m.turnover_rate))
    return n_widths * max(widths)


def travelling_wave(
    params: Dimensionless, motors: MotorParameters, V_guess: float | None = None,
    n_widths: float = 8.0, n_nodes: int = 400, tol: float = 1e-7, max_nodes: int = 200_000,
) -> MotorWave:
    """Travelling wave of the three-field model at the load ``params.Q``.

    Parameters
    ----------
    params, motors : Dimensionless, MotorParameters
        The model groups.
    V_guess : float, optional
        First guess of the speed (meta-model velocity by default); it also sets the domain.
    n_widths : float
        Domain length in units of the longest decay length.
    n_nodes, tol, max_nodes : int, float, int
        Initial mesh, tolerance and mesh limit of ``solve_bvp``.

    Examples
    --------
    >>> p = Dimensionless(eps=1.0, Q=0.5)
    >>> wv = travelling_wave(p, MotorParameters(D=math.inf))
    >>> wv.success, wv.velocity > 0
    (True, True)
    """
    _check_mesh(n_nodes, tol)
    if not float(n_widths) > 0.0:
        raise ValueError(f"parameter 'n_widths' given {n_widths!r}; allowed range is (0, inf)")
    p, m = params, motors
    V0 = metamodel.motile_velocity(p) if V_guess is None else float(V_guess)
    if not math.isfinite(V0):
        V0 = 0.0
    length = _domain(p, m, V0, n_widths)
    s = 1.0 - (1.0 - np.linspace(0.0, 1.0, n_nodes)) ** 3   # graded towards the tip s = 1
    xi = length * (s - 1.0)
    lr, lv = p.density_layer_width, p.velocity_layer_width
    L = (p.Qmu - p.Q) * np.exp(xi / lr)
    v = (p.Q - p.Qc * m.c_tip) * lv * np.exp(xi / lv)
    sig_inf = p.w * p.Qc + (1.0 - p.w) * p.Qmu
    rows = [L, -V0 * (1.0 - np.exp(xi / lr)), v, sig_inf + (p.Q - sig_inf) * np.exp(xi / lv)]
    if not m.homogeneous:
        lc = max(math.sqrt(m.D * m.tau_c), 1e-3)
        rows += [1.0 + (m.c_tip - 1.0) * np.exp(xi / lc), -V0 * np.ones_like(xi)]
    w = p.w

    def fun(ss: Array, Y: Array, par: Array) -> Array:
        V = par[0]
        Lg, f, vv, sig = Y[0], Y[1], Y[2], Y[3]
        rho = np.exp(Lg)
        c = np.ones_like(Lg) if m.homogeneous else Y[4]
        out = [length * (vv - V - f / rho) / (1.0 - w), length * p.eps * (1.0 - rho),
               length * (sig - w * p.Qc * c + (1.0 - w) * (Lg - p.Qmu)) / w,
               length * p.a * vv]
        if not m.homogeneous:
            out += [length * (c * (vv - V) - Y[5]) / m.D, length * (1.0 - c) / m.tau_c]
        return np.vstack(out)

    def bc(ya: Array, yb: Array, par: Array) -> Array:
        V = par[0]
        out = [ya[2], ya[1] + V, yb[1], yb[0] - (p.Qmu - p.Q), yb[3] - p.Q]
        if not m.homogeneous:
            out += [ya[5] + V, yb[4] - m.c_tip]
        return np.array(out)

    sol = solve_bvp(fun, bc, s, np.vstack(rows), p=[V0], tol=tol, max_nodes=max_nodes)
    nan = np.full(1, math.nan)
    if not sol.success or not math.isfinite(float(sol.p[0])):
        msg = f"{MESSAGES[Status.CONVERGENCE_FAILURE]} ({sol.message})"
        return MotorWave(math.nan, Status.CONVERGENCE_FAILURE, msg, length, nan, nan, nan, nan,
                         nan)
    Y = sol.y
    c = np.ones_like(Y[0]) if m.homogeneous else Y[4]
    return MotorWave(float(sol.p[0]), Status.SUCCESS, MESSAGES[Status.SUCCESS], length,
                     length * (sol.x - 1.0), np.exp(Y[0]), c, Y[2], Y[3])


@dataclass(frozen=True)
class MotorThreshold(SolverResult):
    """Stalling threshold ``Q_s`` of the three-field model: the load of the ``V = 0`` wave."""

    Q_s: float
    status: Status
    message: str
    evaluations: int


def stalling_threshold(params: Dimensionless, motors: MotorParameters, xtol: float = 1e-10,
                       max_expansions: int = 12) -> MotorThreshold:
    """Root of ``V(Q) = 0`` for the travelling waves of :func:`travelling_wave`.

    A static state of infinite length is the ``V = 0`` wave, so this is the threshold above
    which the axoplasm is motile.  The root is bracketed upwards from ``Q = Qmu`` and polished
    by Brent's method; each wave starts from the speed of the previous one.

    Examples
    --------
    >>> th = stalling_threshold(Dimensionless(eps=1.0), MotorParameters(D=math.inf))
    >>> th.success, th.Q_s > Dimensionless().Qmu
    (True, True)
    """
    from scipy.optimize import brentq

    count = [0]
    last = [0.0]

    def speed(q: float) -> float:
        count[0] += 1
        wv = travelling_wave(params.replace(Q=q), motors, V_guess=last[0])
        if not wv.success:
            raise RuntimeError(f"no travelling wave at Q = {q:.6g}: {wv.message}")
        last[0] = wv.velocity
        return wv.velocity

    lo = params.Qmu
    step = max(metamodel.threshold(params) - params.Qmu, 1e-3)
    try:
        v_lo = speed(lo)
        hi, v_hi = lo + step, speed(lo + step)
        for _ in range(max_expansions):
            if v_lo < 0.0 < v_hi:
                break
            if v_lo >= 0.0:
                hi, v_hi, lo = lo, v_lo, lo - step
                v_lo = speed(lo)
            else:
                lo, v_lo, hi = hi, v_hi, hi + step
                v_hi = speed(hi)
            step *= 2.0
        else:
            msg = f"{MESSAGES[Status.NO_SOLUTION]} V(Q) kept its sign up to Q = {hi:.6g}."
            return MotorThreshold(math.nan, Status.NO_SOLUTION, msg, count[0])
        root = brentq(speed, lo, hi, xtol=xtol)
    except RuntimeError as exc:
        msg = f"{MESSAGES[Status.CONVERGENCE_FAILURE]} ({exc})"
        return MotorThreshold(math.nan, Status.CONVERGENCE_FAILURE, msg, count[0])
    return MotorThreshold(float(root), Status.SUCCESS, MESSAGES[Status.SUCCESS], count[0])
