"""Static states of the three-field model, solved directly by the axoplasm's collocation.

A static state has ``dl/dt = 0`` and no time dependence.  With the microtubule flux
``J = rho v_mu = rho v - (1 - w) rho'`` and the motor flux ``g = c v - D c'`` the fields obey,
on ``x = l y``, ``y in [0, 1]`` (Eqs. Model_final and Model_final_BC at steady state),

    (1 - w) (log rho)' = v - J / rho,            J' = eps (1 - rho),
    D c'               = c v - g,                g' = (1 - c) / tau_c,
    w v'' - (1 + a) v + J / rho + w Qc c' = 0,

with ``J(0) = g(0) = v(0) = 0`` at the soma and ``J(l) = 0`` (no flux, i.e. Stefan with
``dl/dt = 0``), ``rho(l) = exp(Qmu - Q)``, ``c(l) = c_tip``, ``v'(l) = Q - Qc c_tip`` at the
tip: the length is the extra unknown.  Motors are not conserved: their turnover balances the
flux ``g(l)`` through the tip.  The system is :class:`.collocation.MotorSteadySystem` on a
Chebyshev mesh graded towards the tip, solved by the axoplasm's damped Newton
(:func:`neurogel.axoplasm.collocation.newton`) from the ``c = c_bar`` static state of the
axoplasm's steady machinery (:func:`neurogel.axoplasm.static.solve_static`) or from the final
state of a time-dependent run.  With homogeneous motors (``c = c_bar``) the state *is* the
axoplasm's, returned in this module's :class:`StaticState`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..axoplasm.collocation import SteadySystem, Unknown, newton, stress, tip_scale
from ..axoplasm.mesh import ChebyshevMesh
from ..axoplasm.static import solve_static
from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, Status
from .collocation import MotorSteadySystem
from .parameters import MotorParameters
from .result import MotorResult

__all__ = ["StaticState", "static_state", "motor_tip_scale", "transfer"]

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


def _failed(status: Status, message: str) -> StaticState:
    nan = np.full(1, math.nan)
    return StaticState(math.nan, status, message, nan, nan, nan, nan, nan, nan, nan, math.nan,
                       math.nan)


def motor_tip_scale(p: Dimensionless, m: MotorParameters, V: float) -> float:
    """Finest scale at the tip: the axoplasm's, or the fast motor layer
    ``2 D / (|V| + sqrt(V^2 + 4 D / tau_c))`` of ``D c'' + V c' = c / tau_c`` if narrower."""
    motor = 2.0 * m.D / (abs(V) + math.sqrt(V * V + 4.0 * m.D * m.turnover_rate))
    return min(tip_scale(p, V), motor)


def _check_mesh(n_nodes: int, tol: float) -> None:
    """Validate the collocation options before any work."""
    if isinstance(n_nodes, bool) or int(n_nodes) != n_nodes or n_nodes < 10:
        raise ValueError(f"parameter 'n_nodes' given {n_nodes!r}; allowed values are "
                         "integers >= 10")
    if not 0.0 < float(tol) < 1.0:
        raise ValueError(f"parameter 'tol' given {tol!r}; allowed range is (0, 1)")


def _axoplasm_static(params: Dimensionless, guess: MotorResult | None) -> StaticState:
    """The static state of the ``c = c_bar`` model from the axoplasm's steady machinery."""
    sol = solve_static(params, length_guess=None if guess is None else float(guess.length[-1]))
    if not sol.success or sol.mesh is None:
        return _failed(sol.status, sol.message)
    ones = np.ones_like(sol.rho)
    return StaticState(sol.length, sol.status, sol.message, sol.x, sol.rho, ones, sol.v,
                       sol.sigma, sol.rho * sol.v_mu, np.zeros_like(ones),
                       sol.mesh.integrate(sol.rho) - 1.0, 0.0)


def _start(params: Dimensionless, motors: MotorParameters, guess: MotorResult | None,
           n_nodes: int) -> tuple[MotorSteadySystem, Array] | None:
    """First iterate on a mesh for its length: the ``c = c_bar`` static state (``c = 1``)
    or the final state of ``guess``; ``None`` when neither is available."""
    if guess is not None:
        length = float(guess.length[-1])
        y, yf = guess.y[-1], guess.y_face[-1]
        fields = (np.log(guess.rho[-1]), guess.v[-1], guess.c[-1])
        coords = (y, yf, y)
    else:
        sol = solve_static(params)
        if not sol.success or sol.mesh is None:
            return None
        length, y = sol.length, sol.mesh.y
        fields, coords = (np.log(sol.rho), sol.v, np.ones_like(sol.rho)), (y, y, y)
    mesh = ChebyshevMesh.for_length(int(n_nodes) - 1, length,
                                    motor_tip_scale(params, motors, 0.0))
    u, v, c = (np.interp(mesh.y, s, f) for s, f in zip(coords, fields, strict=True))
    system = MotorSteadySystem(SteadySystem(params, mesh, Unknown.LENGTH), motors)
    D1 = mesh.Dy / length
    J = np.exp(u) * (v - (1.0 - params.w) * (D1 @ u))
    g = c * v - motors.D * (D1 @ c)
    return system, system.pack(u, v, J, c, g, length, 0.0, params.dQ)


def _state(system: MotorSteadySystem, z: Array, status: Status, message: str
           ) -> StaticState:
    p, m, mesh = system.base.p, system.motors, system.base.mesh
    f, c, g = system.split(z)
    rho = np.exp(f.u)
    vx = mesh.Dy @ f.v / f.length
    sigma = stress(p, f.u, vx) + p.w * p.Qc * (c - 1.0)
    motor_res = f.length * mesh.integrate((1.0 - c) / m.tau_c) - float(g[-1])
    return StaticState(f.length, status, message, f.length * mesh.y, rho, c, f.v, sigma, f.J,
                       g, mesh.integrate(rho) - 1.0, motor_res)


def static_state(
    params: Dimensionless, motors: MotorParameters, guess: MotorResult | None = None,
    n_nodes: int = 81, tol: float = 1e-9, max_iter: int = 40,
) -> StaticState:
    """Static state of the three-field model at the load ``params.Q``.

    Parameters
    ----------
    params, motors : Dimensionless, MotorParameters
        The model groups.
    guess : MotorResult, optional
        A time-dependent run whose final state starts the iteration; by default the
        ``c = c_bar`` static state of the axoplasm's steady machinery is used.
    n_nodes, tol, max_iter : int, float, int
        Collocation points, relative Newton step at convergence and iteration limit (with the
        motor field; homogeneous motors use the axoplasm's solver at its own resolution).

    Returns
    -------
    StaticState
        ``status`` is ``NO_SOLUTION`` when no guess is available, a failure status of the
        Newton iteration when it fails, with ``length = nan``.

    Examples
    --------
    >>> from neurogel.analytic import static_eps0
    >>> p = Dimensionless(eps=1e-6, Q=0.04)
    >>> st = static_state(p, MotorParameters(D=math.inf))
    >>> st.success, abs(st.length / static_eps0.static_length(p).length - 1) < 1e-5
    (True, True)
    """
    _check_mesh(n_nodes, tol)
    if motors.homogeneous:
        return _axoplasm_static(params, guess)
    start = _start(params, motors, guess, n_nodes)
    if start is None:
        return _failed(Status.NO_SOLUTION, f"{MESSAGES[Status.NO_SOLUTION]} No initial guess: "
                       "the c = c_bar static state does not exist at this load; pass a "
                       "time-dependent run as guess.")
    system, z = start
    made_for = system.split(z)[0].length
    for _ in range(3):        # re-mesh when the length moved far from the mesh's
        r = newton(system, z, tol=min(float(tol), 1e-3), max_iter=max_iter)
        length = system.split(r.z)[0].length
        if not r.status.success or not length > 0.0:
            return _failed(r.status if not r.status.success else Status.CONVERGENCE_FAILURE,
                           f"{r.message} (l = {length:.6g})")
        if abs(math.log(length / made_for)) < math.log(1.2):
            break
        system, z = transfer(system, r.z, ChebyshevMesh.for_length(
            system.base.mesh.n, length, motor_tip_scale(params, motors, 0.0)), length)
        made_for = length
    return _state(system, r.z, r.status, r.message)


def transfer(old: MotorSteadySystem, z: Array, mesh: ChebyshevMesh, length: float
             ) -> tuple[MotorSteadySystem, Array]:
    """The system on another mesh of the same ``y`` interval and ``z`` interpolated onto it."""
    f, c, g = old.split(z)
    base = old.base
    new = MotorSteadySystem(SteadySystem(base.p, mesh, base.unknown, base.length,
                                         base.velocity), old.motors)
    u, v, J, c, g = (base.mesh.interpolate(h, mesh.y) for h in (f.u, f.v, f.J, c, g))
    return new, new.pack(u, v, J, c, g, length, f.V, f.dQ)
