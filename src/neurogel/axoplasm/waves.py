"""Travelling waves of the axoplasm on a semi-infinite domain and the stalling threshold.

In the tip frame ``xi = x - l(t) in (-inf, 0]`` a motile state moving at constant ``V`` solves

    -V rho' + (rho v)' - (1 - w) rho'' = eps (1 - rho),   w v'' - a v = (1 - w) rho'/rho,

with ``v'(0) = Q - Qc``, ``rho(0) = exp(Qmu - Q)``, ``V = v(0) - (1 - w) rho'(0)/rho(0)`` and
``rho -> 1``, ``v -> 0`` as ``xi -> -inf`` (Eqs. Model_final_sim_nd, Model_final_BC_sim_nd and
Stefan_condition_nd in the moving frame).  The far field decays like ``exp(k xi)`` with the
rates of :func:`~neurogel.axoplasm.collocation.decay_rates`; the domain is truncated at
``n_widths / k_min`` with ``v = 0, rho' = 0`` there, and re-solved on a longer domain when the
computed ``V`` changes ``k_min``.

A static state of infinite length is the wave with ``V = 0``.  The stalling threshold
``Q_s(eps)``, the load above which no static state exists, is therefore the root of
``V(Q) = 0``; :func:`stalling_threshold` solves for it directly, with ``V = 0`` imposed and
``Q`` the unknown of the same collocation system.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..analytic import metamodel
from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, Status, physical_kinds, provenance
from .collocation import (
    NewtonResult,
    Resolution,
    SteadySystem,
    Unknown,
    far_field_decay_rate,
    layer_guess,
    newton,
    stress,
    tip_scale,
)
from .mesh import ChebyshevMesh

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["WaveSolution", "solve_travelling_wave", "ThresholdResult", "stalling_threshold",
           "threshold_system", "threshold_newton",
           "threshold_result", "domain_settled", "wave_system", "DOMAIN_SLACK"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class WaveSolution(SolverResult):
    """A travelling wave: velocity, solver status and profiles in the tip frame.

    Attributes
    ----------
    params : Dimensionless
        The parameters solved for.
    velocity : float
        Tip velocity ``V`` (NaN when the solve failed).
    status, message : Status, str
        Solver outcome; ``success`` is ``status >= 0``.
    residual : float
        Norm of the collocation residual at the returned iterate.
    iterations : int
        Newton iterations of the last solve.
    domain_length : float
        Length of the truncated domain, in units of the model.
    xi, rho, v, v_mu, sigma : ndarray, shape (n + 1,)
        Tip-frame coordinate (``<= 0``), density, cortex velocity, microtubule velocity
        ``v - (1 - w) rho'/rho`` and total stress.
    load : float
        Tip load ``Q`` of the wave: ``params.Q``, or with a load that follows the velocity
        the load at the computed velocity (NaN when the solve failed).
    """

    PHYSICAL = physical_kinds(velocities=("velocity",), loads=("load",))

    params: Dimensionless
    velocity: float
    status: Status
    message: str
    residual: float
    iterations: int
    domain_length: float
    xi: Array = field(repr=False)
    rho: Array = field(repr=False)
    v: Array = field(repr=False)
    v_mu: Array = field(repr=False)
    sigma: Array = field(repr=False)
    load: float = math.nan

    def to_xarray(self) -> xr.Dataset:
        """Profiles as a Dataset over ``xi`` with the parameters and provenance as attrs."""
        return _profiles_dataset(self.xi, "xi", self.rho, self.v, self.v_mu, self.sigma,
                                 self.params, kind="travelling_wave", velocity=self.velocity,
                                 load=self.load,
                                 status=int(self.status), message=self.message,
                                 residual=self.residual, domain_length=self.domain_length)


def _profiles_dataset(coord: Array, name: str, rho: Array, v: Array, v_mu: Array,
                      sigma: Array, p: Dimensionless, **attrs: object) -> xr.Dataset:
    """Dataset of the four profiles over one coordinate, with provenance attributes."""
    import xarray as xr

    ds = xr.Dataset(
        {"rho": (name, rho, {"long_name": "microtubule density"}),
         "v": (name, v, {"long_name": "cortex velocity"}),
         "v_mu": (name, v_mu, {"long_name": "microtubule velocity"}),
         "sigma": (name, sigma, {"long_name": "total stress"})},
        coords={name: coord},
    )
    ds.attrs.update(provenance(method="chebyshev_collocation", **attrs,
                               **{f"param_{k}": float(v) for k, v in p.to_dict().items()}))
    return ds


def _velocity_guess(p: Dimensionless) -> float:
    """Meta-model velocity above its threshold, a small negative value below."""
    V = metamodel.motile_velocity(p)
    return V if V > 0 else 0.0


def solve_travelling_wave(p: Dimensionless, V_guess: float | None = None,
                          load_slope: float = 0.0, **opts: object) -> WaveSolution:
    """Travelling wave at the load ``p.Q`` with the velocity ``V`` as unknown.

    Parameters
    ----------
    p : Dimensionless
        Parameters (``Q`` is the tip load; with ``load_slope``, the load at ``V = 0``).
    V_guess : float, optional
        Starting velocity (sets the first domain length); the meta-model value at ``p``
        by default.
    load_slope : float
        A tip load that follows the velocity, ``Q = p.Q + load_slope V``
        (:class:`~neurogel.axoplasm.collocation.SteadySystem`): the wave of the axoplasm
        coupled to a growth cone of compliance ``C`` is that of ``p.Q = Q_gc`` and
        ``load_slope = -C``, solved in one Newton iteration with the coupling.  The load of
        the wave is ``WaveSolution.load``.
    **opts
        :class:`~neurogel.axoplasm.collocation.Resolution` options ``n``, ``n_widths``,
        ``tol``, ``max_iter``.

    Returns
    -------
    WaveSolution
        ``velocity`` is positive above the stalling threshold (motile), negative below it.

    Notes
    -----
    The domain length is re-chosen (at most four times) until it spans ``n_widths`` slowest
    decay lengths at the computed velocity (within :func:`domain_settled`), so the answer
    does not depend on it.  When Newton
    fails from the first guess the wave is continued in ``Q`` from ``Qmu``, each step
    started from the previous wave.  Very fast
    waves at small eps (decay length ``V / eps`` far above the tip scale) need a larger ``n``.

    Examples
    --------
    >>> w = solve_travelling_wave(Dimensionless(w=0.1, a=0.1, eps=1e-3, Q=0.1, Qc=0.3, Qmu=0.0))
    >>> w.success, round(w.velocity, 6)
    (True, 0.007947)
    """
    res = Resolution.from_options(**opts)
    if V_guess is not None and not math.isfinite(V_guess):
        raise ValueError(f"V_guess must be finite, got {V_guess!r}")
    if not math.isfinite(load_slope):
        raise ValueError(f"load_slope must be finite, got {load_slope!r}")
    wave, _ = _solve_wave(p, res, _velocity_guess(p) if V_guess is None else float(V_guess),
                          load_slope=load_slope)
    if wave.success or abs(p.dQ) < 1e-3 or load_slope != 0.0:
        return wave
    return _continued_wave(p, res) or wave


def _continued_wave(p: Dimensionless, res: Resolution) -> WaveSolution | None:
    """Continuation in the load from ``Q = Qmu`` (where ``V = 0``), each wave started from
    the previous one; the step is halved on failure (down to 1/256 of ``Q - Qmu``)."""
    done, step, V = 0.0, 0.125, 0.0
    start: tuple[SteadySystem, Array] | None = None
    while done < 1.0:
        frac = min(1.0, done + step)
        wave, state = _solve_wave(p.replace(Q=p.Qmu + frac * p.dQ), res, V, start)
        if wave.success:
            done, V, start, step = frac, wave.velocity, state, 1.5 * step
        elif step > 1.0 / 256:
            step /= 2.0
        else:
            return None
    return wave


def _solve_wave(p: Dimensionless, res: Resolution, V: float,
                start: tuple[SteadySystem, Array] | None = None, load_slope: float = 0.0
                ) -> tuple[WaveSolution, tuple[SteadySystem, Array]]:
    """Newton from ``start`` (fields of another wave) or from the layer iterate at velocity
    ``V``; the domain is re-chosen from the result.  Returns the wave and its iterate."""
    previous = start
    for _ in range(4):
        system = wave_system(p, res, V, load_slope)
        L = system.length
        z0 = layer_guess(system, L, V, system.dQ_at(V)) if previous is None \
            else _transfer(*previous, system, V)
        r = newton(system, z0, tol=res.tol, max_iter=res.max_iter)
        if not r.status.success:
            return (_wave(system, r.z, r.status, r.message, r.residual, r.iterations, False),
                    (system, r.z))
        V = float(r.z[-1])
        if domain_settled(p, L, V, res.n_widths):
            return (_wave(system, r.z, r.status, r.message, r.residual, r.iterations, True),
                    (system, r.z))
        previous = (system, r.z)
    msg = (f"{MESSAGES[Status.CONVERGENCE_FAILURE]} The domain length did not settle "
           f"(velocity {V:.6g}).")
    return (_wave(system, r.z, Status.CONVERGENCE_FAILURE, msg, r.residual, r.iterations,
                  False), (system, r.z))


def wave_system(p: Dimensionless, res: Resolution, V: float, load_slope: float = 0.0
                ) -> SteadySystem:
    """The collocation system of a wave whose velocity is expected near ``V``: ``V`` the
    unknown, on ``n_widths`` slowest decay lengths at ``V`` with the mesh graded for them
    (the domain :func:`solve_travelling_wave` tries for ``V``); the tip load
    ``p.Q + load_slope V``."""
    L = res.n_widths / far_field_decay_rate(p, V)
    return SteadySystem(p, ChebyshevMesh.for_length(res.n, L, tip_scale(p, V)),
                        Unknown.VELOCITY, length=L, load_slope=load_slope)


#: A wave is accepted when its domain spans between this fraction of ``n_widths`` decay
#: lengths at the computed velocity (the truncation error is then below
#: ``exp(-0.75 n_widths)``) and ``n_widths`` over it (a longer domain leaves the tip layer
#: fewer points of the graded mesh: from a poor first velocity the answer depended on it,
#: by 3e-7 relative at eps = 1e-6).
DOMAIN_SLACK = 0.75


def domain_settled(p: Dimensionless, domain: float, V: float, n_widths: float) -> bool:
    """Whether a wave of velocity ``V`` solved on a domain of length ``domain`` is kept: the
    domain spans between :data:`DOMAIN_SLACK` ``n_widths`` and ``n_widths / DOMAIN_SLACK``
    slowest decay lengths at ``V``, so that its velocity does not depend on where the
    solve started (the domain of the first velocity tried)."""
    widths = domain * far_field_decay_rate(p, V)
    return DOMAIN_SLACK * n_widths <= widths <= n_widths / DOMAIN_SLACK


def _transfer(old: SteadySystem, z: Array, new: SteadySystem, V: float) -> Array:
    """Fields of ``z`` on the mesh of ``new`` (same tip, other length); the far field
    ``rho = 1, v = 0, J = -V`` where the new domain reaches beyond the old one."""
    f = old.split(z)
    y_old = 1.0 + (new.mesh.y - 1.0) * new.length / f.length
    inside = y_old >= 0.0
    u, v, J = np.zeros(new.mesh.n + 1), np.zeros(new.mesh.n + 1), np.full(new.mesh.n + 1, -V)
    for out, g in ((u, f.u), (v, f.v), (J, f.J)):
        out[inside] = old.mesh.interpolate(g, y_old[inside])
    return new.pack(u, v, J, new.length, V, f.dQ)


def _wave(system: SteadySystem, z: Array, status: Status, message: str, residual: float,
          iterations: int, ok: bool) -> WaveSolution:
    p, f = system.p, system.split(z)
    vx = system.mesh.Dy @ f.v / f.length
    return WaveSolution(p, f.V if ok else math.nan, status, message, residual, iterations,
                        f.length, f.length * (system.mesh.y - 1.0), np.exp(f.u), f.v,
                        f.V + f.J * np.exp(-f.u), stress(p, f.u, vx),
                        p.Qmu + f.dQ if ok else math.nan)


@dataclass(frozen=True)
class ThresholdResult(SolverResult):
    """Stalling threshold ``Q_s``: the load of the ``V = 0`` travelling wave.

    Attributes
    ----------
    Q_s : float
        Threshold load (NaN when the solve failed).
    status, message : Status, str
        Solver outcome; ``success`` is ``status >= 0``.
    residual : float
        Norm of the collocation residual.
    iterations : int
        Newton iterations.
    domain_length : float
        Length of the truncated semi-infinite domain.
    """

    PHYSICAL = physical_kinds(loads=("Q_s",))

    Q_s: float
    status: Status
    message: str
    residual: float
    iterations: int
    domain_length: float


def stalling_threshold(p: Dimensionless, Q_guess: float | None = None,
                       **opts: object) -> ThresholdResult:
    """Stalling threshold ``Q_s(eps)``: the root of the wave velocity, ``V(Q_s) = 0``.

    The collocation system of the wave is solved with ``V = 0`` imposed and ``Q`` unknown on
    a domain of ``n_widths`` far-field decay lengths (``p.Q`` is ignored).

    Parameters
    ----------
    p : Dimensionless
        Parameters.
    Q_guess : float, optional
        Starting load; the meta-model threshold by default.
    **opts
        :class:`~neurogel.axoplasm.collocation.Resolution` options.

    Examples
    --------
    >>> r = stalling_threshold(Dimensionless(w=0.1, a=0.1, eps=1e-3, Qc=0.3, Qmu=0.0))
    >>> r.success, f"{r.Q_s:.8f}"
    (True, '0.02744790')
    """
    res = Resolution.from_options(**opts)
    if Q_guess is not None and not math.isfinite(Q_guess):
        raise ValueError(f"Q_guess must be finite, got {Q_guess!r}")
    system = threshold_system(p, res)
    return threshold_result(system, threshold_newton(system, res, Q_guess))


def threshold_system(p: Dimensionless, res: Resolution) -> SteadySystem:
    """The collocation system of :func:`stalling_threshold`: ``V = 0`` imposed, ``Q`` the
    unknown, on ``n_widths`` decay lengths at ``V = 0`` with the mesh graded for them."""
    L = res.n_widths / far_field_decay_rate(p, 0.0)
    return SteadySystem(p, ChebyshevMesh.for_length(res.n, L, tip_scale(p, 0.0)),
                        Unknown.LOAD, length=L, velocity=0.0)


def threshold_newton(system: SteadySystem, res: Resolution, Q_guess: float | None = None
                     ) -> NewtonResult:
    """Newton's method on :func:`threshold_system` from the layer iterate at ``Q_guess``
    (the meta-model threshold by default): the solve of :func:`stalling_threshold`."""
    p = system.p
    Q0 = metamodel.threshold(p) if Q_guess is None else float(Q_guess)
    return newton(system, layer_guess(system, system.length, 0.0, Q0 - p.Qmu), tol=res.tol,
                  max_iter=res.max_iter)


def threshold_result(system: SteadySystem, r: NewtonResult) -> ThresholdResult:
    """The :class:`ThresholdResult` of a Newton solve ``r`` of :func:`threshold_system`."""
    p = system.p
    Q_s = float(r.z[-1]) + p.Qmu if r.status.success else math.nan
    return ThresholdResult(Q_s, r.status, r.message, r.residual, r.iterations, system.length)
