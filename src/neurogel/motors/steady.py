"""Static states of the three-field model, solved directly as a boundary-value problem.

A static state has ``dl/dt = 0`` and no time dependence.  With the microtubule flux
``f = rho v_mu = rho v - (1 - w) rho'`` and the motor flux ``g = c v - D c'`` the fields obey,
on ``x = l s``, ``s in [0, 1]`` (Eqs. Model_final and Model_final_BC at steady state),

    (1 - w) (log rho)' = v - f / rho,            f' = eps (1 - rho),
    D c'               = c v - g,                g' = (1 - c) / tau_c,
    w v'               = sigma - w Qc c + (1 - w)(log rho - Qmu),    sigma' = a v,

with ``f(0) = g(0) = v(0) = 0`` at the soma and ``f(l) = 0`` (no flux, i.e. Stefan with
``dl/dt = 0``), ``rho(l) = exp(Qmu - Q)``, ``c(l) = c_tip``, ``sigma(l) = Q`` at the tip: seven
conditions for six equations and the unknown length.  Motors are not conserved: their
turnover balances the flux ``g(l)`` through the tip.  With ``c`` homogeneous the ``c, g``
pair is dropped.  The system is solved by ``scipy.integrate.solve_bvp`` (collocation, fourth
order) from an initial guess: the eps -> 0 closed form of :mod:`neurogel.analytic.static_eps0`
or the final state of a time-dependent run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.integrate import solve_bvp

from ..analytic import static_eps0
from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, Status
from .parameters import MotorParameters
from .result import MotorResult

__all__ = ["StaticState", "static_state"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class StaticState(SolverResult):
    """A static state: length, profiles on ``x`` (shape (n,)), residuals and status."""

    length: float
    status: Status
    message: str
    x: Array
    rho: Array
    c: Array
    v: Array
    sigma: Array
    mt_flux: Array
    motor_flux: Array
    mass_residual: float
    motor_residual: float


def _odes(p: Dimensionless, m: MotorParameters):  # type: ignore[no-untyped-def]
    w = p.w

    def fun(s: Array, Y: Array, par: Array) -> Array:
        ell = par[0]
        L, f, v, sig = Y[0], Y[1], Y[2], Y[3]
        rho = np.exp(L)
        c = np.ones_like(L) if m.homogeneous else Y[4]
        out = [ell * (v - f / rho) / (1.0 - w), ell * p.eps * (1.0 - rho),
               ell * (sig - w * p.Qc * c + (1.0 - w) * (L - p.Qmu)) / w, ell * p.a * v]
        if not m.homogeneous:
            g = Y[5]
            out += [ell * (c * v - g) / m.D, ell * (1.0 - c) / m.tau_c]
        return np.vstack(out)

    def bc(ya: Array, yb: Array, par: Array) -> Array:
        out = [ya[1], ya[2], yb[1], yb[0] - (p.Qmu - p.Q), yb[3] - p.Q]
        if not m.homogeneous:
            out += [ya[5], yb[4] - m.c_tip]
        return np.array(out)

    return fun, bc


def _guess_eps0(p: Dimensionless, m: MotorParameters, s: Array) -> tuple[Array, float] | None:
    r = static_eps0.static_length(p)
    if not r.success:
        return None
    x = s * r.length
    rows = [np.log(static_eps0.density(x, r.length, p)), np.zeros_like(s),
            static_eps0.velocity(x, r.length, p), static_eps0.stress(x, r.length, p)]
    if not m.homogeneous:
        rows += [np.ones_like(s), np.zeros_like(s)]
    return np.vstack(rows), r.length


def _guess_run(run: MotorResult, m: MotorParameters, s: Array) -> tuple[Array, float]:
    n = run.y.size
    yf = np.arange(n + 1) / n
    rows = [np.interp(s, run.y, np.log(run.rho[-1])), np.zeros_like(s),
            np.interp(s, yf, run.v[-1]), np.interp(s, run.y, run.sigma[-1])]
    if not m.homogeneous:
        rows += [np.interp(s, run.y, run.c[-1]), np.zeros_like(s)]
    return np.vstack(rows), float(run.length[-1])


def _check_mesh(n_nodes: int, tol: float) -> None:
    """Validate the collocation options before any work."""
    if isinstance(n_nodes, bool) or int(n_nodes) != n_nodes or n_nodes < 10:
        raise ValueError(f"parameter 'n_nodes' given {n_nodes!r}; allowed values are "
                         "integers >= 10")
    if not 0.0 < float(tol) < 1.0:
        raise ValueError(f"parameter 'tol' given {tol!r}; allowed range is (0, 1)")


def static_state(
    params: Dimensionless, motors: MotorParameters, guess: MotorResult | None = None,
    n_nodes: int = 200, tol: float = 1e-8, max_nodes: int = 100_000,
) -> StaticState:
    """Static state of the three-field model at the load ``params.Q``.

    Parameters
    ----------
    params, motors : Dimensionless, MotorParameters
        The model groups.
    guess : MotorResult, optional
        A time-dependent run whose final state starts the iteration; by default the eps -> 0
        static state of the ``c = c_bar`` model (Eq. eq_integ_length) is used.
    n_nodes, tol, max_nodes : int, float, int
        Initial mesh size, collocation tolerance and mesh limit of ``solve_bvp``.

    Returns
    -------
    StaticState
        ``status`` is ``NO_SOLUTION`` when no guess is available, ``CONVERGENCE_FAILURE`` when
        the collocation fails, with ``length = nan``.

    Examples
    --------
    >>> from neurogel.analytic import static_eps0
    >>> p = Dimensionless(eps=1e-6, Q=0.04)
    >>> st = static_state(p, MotorParameters(D=math.inf))
    >>> st.success, abs(st.length / static_eps0.static_length(p).length - 1) < 1e-5
    (True, True)
    """
    _check_mesh(n_nodes, tol)
    s = np.linspace(0.0, 1.0, n_nodes)
    start = _guess_run(guess, motors, s) if guess is not None else _guess_eps0(params, motors, s)
    nan = np.full(1, math.nan)
    if start is None:
        msg = (f"{MESSAGES[Status.NO_SOLUTION]} No initial guess: the eps -> 0 static state "
               "does not exist at this load; pass a time-dependent run as guess.")
        return StaticState(math.nan, Status.NO_SOLUTION, msg, nan, nan, nan, nan, nan, nan, nan,
                           math.nan, math.nan)
    Y0, l0 = start
    fun, bc = _odes(params, motors)
    sol = solve_bvp(fun, bc, s, Y0, p=[l0], tol=tol, max_nodes=max_nodes)
    ell = float(sol.p[0])
    if not sol.success or not ell > 0.0:
        msg = f"{MESSAGES[Status.CONVERGENCE_FAILURE]} ({sol.message}; l = {ell:.6g})"
        return StaticState(math.nan, Status.CONVERGENCE_FAILURE, msg, nan, nan, nan, nan, nan,
                           nan, nan, math.nan, math.nan)
    x = sol.x * ell
    Y = sol.y
    rho = np.exp(Y[0])
    c = np.ones_like(rho) if motors.homogeneous else Y[4]
    g = np.zeros_like(rho) if motors.homogeneous else Y[5]
    mass = float(np.trapezoid(rho, x))
    motor_res = 0.0 if motors.homogeneous else \
        float(np.trapezoid((1.0 - c) / motors.tau_c, x) - g[-1])
    return StaticState(ell, Status.SUCCESS, MESSAGES[Status.SUCCESS], x, rho, c, Y[2], Y[3],
                       Y[1], g, mass / ell - 1.0, motor_res)
