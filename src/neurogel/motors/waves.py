"""Travelling waves (motile states) of the three-field model, solved directly.

In the tip frame ``xi = x - l(t) <= 0`` a wave moving at the constant speed ``V`` has the
microtubule flux ``f = rho (v - V) - (1 - w) rho'`` and the motor flux
``g = c (v - V) - D c'`` (Eqs. Model_final and mot_bal in the moving frame), so that

    (1 - w)(log rho)' = v - V - f / rho,     f' = eps (1 - rho),
    D c'              = c (v - V) - g,       g' = (1 - c) / tau_c,
    w v'              = sigma - w Qc c + (1 - w)(log rho - Qmu),     sigma' = a v,

with, at the tip, ``f = 0`` (Stefan condition), ``rho = exp(Qmu - Q)``, ``c = c_tip``,
``sigma = Q`` and, far behind it (a truncated ``xi = -L``), the base conditions ``v = 0``,
``f = -V rho``, ``g = -V c`` (``rho' = c' = 0``).  ``V`` is the unknown: positive above the
stalling threshold (motile), negative below it (a static state of infinite length is the
``V = 0`` wave).  The system is :class:`.collocation.MotorSteadySystem` with the velocity
unknown on a Chebyshev mesh graded towards the tip, solved by the axoplasm's damped Newton
(:func:`neurogel.axoplasm.collocation.newton`) from the axoplasm's exponential layers with
the meta-model velocity as the first guess.  With homogeneous motors (``c = c_bar``) the
wave and the threshold are those of the axoplasm's steady machinery
(:func:`neurogel.axoplasm.waves.solve_travelling_wave` and
:func:`neurogel.axoplasm.waves.stalling_threshold`, Chebyshev collocation), returned in this
module's result classes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..analytic import metamodel
from ..axoplasm import waves as axoplasm_waves
from ..axoplasm.collocation import SteadySystem, Unknown, layer_guess, newton, stress
from ..axoplasm.mesh import ChebyshevMesh
from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, Status
from .collocation import MotorSteadySystem
from .parameters import MotorParameters
from .steady import _check_mesh, motor_tip_scale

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


def _first_iterate(system: MotorSteadySystem, L: float, V: float,
                   start: MotorWave | None) -> Array:
    """Fields of ``start`` (or of the axoplasm's layer iterate) at ``xi = L (y - 1)``; the far
    field ``rho = c = 1``, ``v = 0`` beyond them, and the motor layer of width
    ``sqrt(D tau_c)`` towards ``c_tip``."""
    p, m, mesh = system.base.p, system.motors, system.base.mesh
    xi = L * (mesh.y - 1.0)
    if start is None:
        zb = layer_guess(system.base, L, V, p.dQ)
        f = system.base.split(zb)
        u, v = f.u, f.v
        lc = max(math.sqrt(m.D * m.tau_c), 1e-3)
        c = 1.0 + (m.c_tip - 1.0) * np.exp(xi / lc)
    else:
        inside = xi >= start.xi[0]
        u, v, c = (np.where(inside, np.interp(xi, start.xi, g), far) for g, far in
                   ((np.log(start.rho), 0.0), (start.v, 0.0), (start.c, 1.0)))
    D1 = mesh.Dy / L
    J = np.exp(u) * (v - V - (1.0 - p.w) * (D1 @ u))
    g = c * (v - V) - m.D * (D1 @ c)
    return system.pack(u, v, J, c, g, L, V, p.dQ)


def _wave(system: MotorSteadySystem, z: Array, status: Status, message: str) -> MotorWave:
    p, mesh = system.base.p, system.base.mesh
    f, c, _ = system.split(z)
    vx = mesh.Dy @ f.v / f.length
    sigma = stress(p, f.u, vx) + p.w * p.Qc * (c - 1.0)
    ok = status.success
    return MotorWave(f.V if ok else math.nan, status, message, f.length,
                     f.length * (mesh.y - 1.0), np.exp(f.u), c, f.v, sigma)


def travelling_wave(
    params: Dimensionless, motors: MotorParameters, V_guess: float | None = None,
    n_widths: float = 12.0, n_nodes: int = 121, tol: float = 1e-9, max_iter: int = 40,
) -> MotorWave:
    """Travelling wave of the three-field model at the load ``params.Q``.

    Parameters
    ----------
    params, motors : Dimensionless, MotorParameters
        The model groups.
    V_guess : float, optional
        First guess of the speed (meta-model velocity by default); it also sets the domain.
    n_widths : float
        Domain length in units of the longest decay length; the domain is re-chosen (at most
        four times) until it is that of the computed speed (to 0.1 %), so the answer does not
        depend on the first guess.
    n_nodes, tol, max_iter : int, float, int
        Collocation points, relative Newton step at convergence and iteration limit (with the
        motor field; homogeneous motors use the axoplasm's solver at its own resolution).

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
    if motors.homogeneous:
        wv = axoplasm_waves.solve_travelling_wave(params, V_guess=V_guess)
        return MotorWave(wv.velocity, wv.status, wv.message, wv.domain_length, wv.xi, wv.rho,
                         np.ones_like(wv.rho), wv.v, wv.sigma)
    p, m = params, motors
    V = metamodel.motile_velocity(p) if V_guess is None else float(V_guess)
    if not math.isfinite(V):
        V = 0.0
    start: MotorWave | None = None
    for _ in range(5):
        L = _domain(p, m, V, n_widths)
        mesh = ChebyshevMesh.for_length(int(n_nodes) - 1, L, motor_tip_scale(p, m, V))
        system = MotorSteadySystem(SteadySystem(p, mesh, Unknown.VELOCITY, length=L), m)
        r = newton(system, _first_iterate(system, L, V, start), tol=min(float(tol), 1e-3),
                   max_iter=max_iter)
        wave = _wave(system, r.z, r.status, r.message)
        if not r.status.success or not math.isfinite(wave.velocity):
            return wave
        V = wave.velocity
        if abs(L / _domain(p, m, V, n_widths) - 1.0) < 1e-3:
            return wave
        start = wave
    msg = (f"{MESSAGES[Status.CONVERGENCE_FAILURE]} The domain length did not settle "
           f"(velocity {V:.6g}).")
    return _wave(system, r.z, Status.CONVERGENCE_FAILURE, msg)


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

    if motors.homogeneous:
        th = axoplasm_waves.stalling_threshold(params)
        return MotorThreshold(th.Q_s, th.status, th.message, th.iterations)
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
