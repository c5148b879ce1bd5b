"""Static states of the axoplasm at finite eps (Eq. static_syst) and the static branch.

A static state has ``dl/dt = 0`` and ``rho_t = 0``: the collocation system of
:mod:`neurogel.axoplasm.collocation` with ``V = 0`` and the length ``l`` as unknown (Newton
on ``log l``).  The branch ``Q(l)`` is the same system with ``l`` fixed and ``Q`` unknown;
it rises from ``Q -> Qmu`` as ``l -> 0`` to the stalling threshold ``Q_s(eps)`` as
``l -> inf`` (:func:`~neurogel.axoplasm.waves.stalling_threshold`).

The first iterate comes from the eps -> 0 solution (:mod:`neurogel.analytic.static_eps0`).
When Newton fails from it, the branch is followed in ``l`` until it brackets the load and the
length is polished from the bracket.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..analytic import static_eps0
from ..parameters import Dimensionless
from ..results import (
    MESSAGES,
    SolverResult,
    Status,
    classify,
    physical_kinds,
    provenance,
    threshold_bounds,
)
from .collocation import (
    NewtonResult,
    Resolution,
    SteadySystem,
    Unknown,
    far_field_decay_rate,
    flux,
    newton,
    stress,
    tip_scale,
)
from .mesh import ChebyshevMesh
from .waves import _profiles_dataset, stalling_threshold

if TYPE_CHECKING:
    import xarray as xr

__all__ = ["StaticSolution", "solve_static", "static_branch", "branch_load", "REMESH_FACTOR"]

#: A static solution is moved to a mesh graded for its length when it leaves this factor of
#: the length its mesh was graded for.
REMESH_FACTOR = 1.5

Array = NDArray[np.float64]


@dataclass(frozen=True)
class StaticSolution(SolverResult):
    """A static state: its length, solver status and profiles on ``0 <= x <= l``.

    Attributes
    ----------
    params : Dimensionless
        The parameters solved for (``Q`` is the tip load).
    length : float
        Static length ``l_s(Q, eps)`` (NaN unless ``success``).
    status, message : Status, str
        Solver outcome.
    residual : float
        Norm of the collocation residual.
    iterations : int
        Newton iterations of the last solve.
    x, rho, v, v_mu, sigma : ndarray, shape (n + 1,)
        Position, density, cortex velocity, microtubule velocity and total stress.
    mesh : ChebyshevMesh or None
        Collocation mesh of the profiles (``x = length * mesh.y``); None when failed.
    """

    PHYSICAL = physical_kinds(lengths=("length",))

    params: Dimensionless
    length: float
    status: Status
    message: str
    residual: float
    iterations: int
    x: Array = field(repr=False)
    rho: Array = field(repr=False)
    v: Array = field(repr=False)
    v_mu: Array = field(repr=False)
    sigma: Array = field(repr=False)
    mesh: ChebyshevMesh | None = field(default=None, repr=False, compare=False)

    def to_xarray(self) -> xr.Dataset:
        """Profiles as a Dataset over ``x`` with parameters and provenance as attrs."""
        return _profiles_dataset(self.x, "x", self.rho, self.v, self.v_mu, self.sigma,
                                 self.params, kind="static_state", length=self.length,
                                 status=int(self.status), message=self.message,
                                 residual=self.residual)


def _empty(p: Dimensionless, status: Status, message: str) -> StaticSolution:
    e = np.empty(0)
    return StaticSolution(p, math.nan, status, message, math.nan, 0, e, e, e, e, e)


def _solution(system: SteadySystem, r: NewtonResult) -> StaticSolution:
    p, f = system.p, system.split(r.z)
    vx = system.mesh.Dy @ f.v / f.length
    ok = r.status.success
    return StaticSolution(p, f.length if ok else math.nan, r.status, r.message, r.residual,
                          r.iterations, f.length * system.mesh.y, np.exp(f.u), f.v,
                          f.J * np.exp(-f.u), stress(p, f.u, vx), system.mesh)


def _mesh(p: Dimensionless, length: float, n: int) -> ChebyshevMesh:
    return ChebyshevMesh.for_length(n, length, tip_scale(p, 0.0))


def _eps0_iterate(system: SteadySystem, length: float) -> NDArray[np.float64]:
    """The eps -> 0 profiles at length ``length`` as an iterate of ``system``."""
    p = system.p
    x = length * system.mesh.y
    u = np.log(static_eps0.density(x, length, p))
    v = static_eps0.velocity(x, length, p)
    return system.pack(u, v, flux(p, system.mesh, length, u, v, 0.0), length, 0.0, p.dQ)


def _transfer(old: SteadySystem, z: Array, new: SteadySystem, length: float, dQ: float) -> Array:
    """Interpolate the fields of ``z`` (mesh of ``old``) onto the mesh of ``new``."""
    f = old.split(z)
    u, v, J = (old.mesh.interpolate(g, new.mesh.y) for g in (f.u, f.v, f.J))
    return new.pack(u, v, J, length, 0.0, dQ)


#: Newton steps allowed to the direct static solve before the branch search takes over.
_DIRECT_ITERATIONS = 16


def _solve_length(p: Dimensionless, z0: Array, system: SteadySystem,
                  res: Resolution) -> tuple[SteadySystem, NewtonResult]:
    """Newton with ``log l`` unknown; re-mesh (at most three times) when ``l`` moved far.

    Newton is given at most :data:`_DIRECT_ITERATIONS` steps: a slower start means ``l`` is
    long and ill-determined (``Q`` near ``Q_s``), where the branch search is faster.
    """
    iterations = min(res.max_iter, _DIRECT_ITERATIONS)
    r = newton(system, z0, tol=res.tol, max_iter=iterations, max_theta_step=1.0)
    guess_length = system.split(z0).length
    for _ in range(3):
        if not r.status.success:
            break
        length = system.split(r.z).length
        if abs(math.log(length / guess_length)) < math.log(REMESH_FACTOR):
            break
        new = SteadySystem(p, _mesh(p, length, res.n), Unknown.LENGTH)
        z0 = _transfer(system, r.z, new, length, p.dQ)
        system, guess_length = new, length
        r = newton(system, z0, tol=res.tol, max_iter=iterations, max_theta_step=1.0)
    return system, r


def branch_load(p: Dimensionless, length: float, Q_guess: float | None = None,
                **opts: object) -> tuple[float, Status, str]:
    """Load ``Q(l)`` of the static branch at the length ``length`` (``p.Q`` is ignored).

    Returns ``(Q, status, message)``; ``Q`` is NaN when the solve failed.

    Examples
    --------
    >>> Q, status, _ = branch_load(Dimensionless(eps=1e-3), 0.5)
    >>> status.success, round(Q, 6)
    (True, 0.04148)
    """
    res = Resolution.from_options(**opts)
    if not (math.isfinite(length) and length > 0):
        raise ValueError(f"length must be finite and > 0, got {length!r}")
    Q0 = static_eps0.threshold(p) * 0.5 + 0.5 * p.Qmu if Q_guess is None else Q_guess
    system, r = _branch_solve(p.replace(Q=Q0), length, res, None)
    Q = float(r.z[-1]) + p.Qmu if r.status.success else math.nan
    return Q, r.status, r.message


def _branch_solve(p: Dimensionless, length: float, res: Resolution,
                  previous: tuple[SteadySystem, Array] | None
                  ) -> tuple[SteadySystem, NewtonResult]:
    system = SteadySystem(p, _mesh(p, length, res.n), Unknown.LOAD, length=length)
    if previous is None:
        z0 = _eps0_iterate(system, length)
    else:
        old, z = previous
        z0 = _transfer(old, z, system, length, float(z[-1]))
    return system, newton(system, z0, tol=res.tol, max_iter=res.max_iter)


def solve_static(p: Dimensionless, length_guess: float | None = None,
                 **opts: object) -> StaticSolution:
    """Static state at the load ``p.Q``: ``rho``, ``v`` and the length ``l`` (Eq. static_syst).

    Parameters
    ----------
    p : Dimensionless
        Parameters; a static state exists for ``Qmu < Q < Q_s(eps)``.
    length_guess : float, optional
        First length tried; the eps -> 0 length by default.
    **opts
        :class:`~neurogel.axoplasm.collocation.Resolution` options.

    Returns
    -------
    StaticSolution
        ``status`` is ``NO_SOLUTION`` outside ``(Qmu, Q_s)``.

    Notes
    -----
    Newton on ``(rho, v, log l)`` from the eps -> 0 state is tried first; a result is kept
    only when ``l`` is shorter than the truncated semi-infinite domain of the threshold
    solver.  Otherwise ``Q_s`` is computed and, for ``Q < Q_s``, ``l`` is the root of
    ``log(Q_s - Q(l)) = log(Q_s - Q)`` along the static branch (Brent's method; the left side
    is linear in ``l`` once ``l`` exceeds the density layer, so few branch points are needed).

    Examples
    --------
    >>> s = solve_static(Dimensionless(w=0.1, a=0.1, eps=1e-3, Q=0.04, Qc=0.3, Qmu=0.03))
    >>> s.success, round(s.length, 6)
    (True, 0.43527)
    """
    res = Resolution.from_options(**opts)
    if length_guess is not None and not (math.isfinite(length_guess) and length_guess > 0):
        raise ValueError(f"length_guess must be finite and > 0, got {length_guess!r}")
    lo, hi = threshold_bounds(p.Qmu, p.Qc)
    if not lo < p.Q < hi:  # Q_s lies in [lo, hi]: no static state outside (Qmu, Q_s)
        return _empty(p, Status.NO_SOLUTION, f"{MESSAGES[Status.NO_SOLUTION]} A static state "
                      f"needs Q strictly between Qmu = {p.Qmu:.6g} and Q_s, which lies between "
                      f"Qmu and Qc = {p.Qc:.6g}; got Q = {p.Q:.6g} "
                      f"({'collapse' if p.Q <= lo else 'motile'}).")
    l0 = length_guess
    if l0 is None:
        eps0 = static_eps0.static_length(p, rtol=1e-4)  # a first iterate only
        l0 = eps0.length if eps0.success else None
    longest = res.n_widths / far_field_decay_rate(p, 0.0)
    if l0 is not None and l0 < longest:
        system = SteadySystem(p, _mesh(p, l0, res.n), Unknown.LENGTH)
        system, r = _solve_length(p, _eps0_iterate(system, l0), system, res)
        if r.status.success and system.split(r.z).length < longest:
            return _solution(system, r)
    return _solve_by_branch(p, res, l0 if l0 is not None and l0 < longest else None)


def _solve_by_branch(p: Dimensionless, res: Resolution, l0: float | None) -> StaticSolution:
    """``l`` as the root of ``Q(l) - Q`` along the branch, after checking ``Q < Q_s``."""
    thr = stalling_threshold(p, n=res.n, n_widths=res.n_widths, tol=res.tol)
    if not thr.success:
        return _empty(p, thr.status, thr.message)
    if not min(p.Qmu, thr.Q_s) < p.Q < max(p.Qmu, thr.Q_s):
        state_here = classify(p.Qmu, thr.Q_s, p.Q)
        return _empty(p, Status.NO_SOLUTION, f"{MESSAGES[Status.NO_SOLUTION]} A static state "
                      f"needs Q strictly between Qmu = {p.Qmu:.6g} and Q_s = {thr.Q_s:.8g}; "
                      f"got Q = {p.Q:.6g} ({state_here}).")
    state: dict[str, tuple[SteadySystem, NewtonResult]] = {}
    log_target = math.log(abs(thr.Q_s - p.Q))

    def gap(length: float) -> float:
        """``log|Q_s - Q(l)| - log|Q_s - Q|``: decreasing (the branch runs monotonically from
        ``Qmu`` to ``Q_s``, on either side of it), and linear in ``l`` for long ``l``."""
        previous = state.get("last")
        system, r = _branch_solve(p, length, res,
                                  (previous[0], previous[1].z) if previous else None)
        if not r.status.success:
            raise _BranchFailure(r)
        state["last"] = (system, r)
        return math.log(max(abs(thr.Q_s - p.Qmu - float(r.z[-1])), 1e-300)) - log_target

    shortest, longest = 1e-6 * tip_scale(p, 0.0), thr.domain_length
    k = far_field_decay_rate(p, 0.0)
    a = l0 if l0 is not None else tip_scale(p, 0.0)
    try:
        ga = gap(a)
        b, gb = a, ga
        while gb * ga > 0:  # bracket the root; upward steps follow the far-field decay
            a, ga = b, gb
            b = a + max(ga / k, 0.5 * a) if ga > 0 else a / 2.0
            if not shortest < b < longest:
                return _empty(p, Status.NO_SOLUTION, f"{MESSAGES[Status.NO_SOLUTION]} The "
                              f"static branch does not reach Q = {p.Q:.8g} for l in "
                              f"({shortest:.3g}, {longest:.6g}).")
            gb = gap(b)
        lo, hi = min(a, b), max(a, b)
        from scipy import optimize  # loaded by a branch solve only

        root = optimize.brentq(gap, lo, hi, xtol=1e-13 * hi, rtol=1e-14)
        system, r = _branch_solve(p, root, res, (state["last"][0], state["last"][1].z))
    except _BranchFailure as exc:
        r = exc.result
        return _empty(p, r.status, r.message + " (static branch)")
    if not r.status.success:
        return _empty(p, r.status, r.message + " (static branch)")
    return _solution(system, r)


class _BranchFailure(Exception):
    """Raised inside the root search when a branch point fails to converge."""

    def __init__(self, result: NewtonResult) -> None:
        super().__init__(result.message)
        self.result = result


def static_branch(p: Dimensionless, lengths: NDArray[np.float64] | None = None,
                  n_points: int = 60, **opts: object) -> xr.Dataset:
    """The static branch ``Q(l)`` at finite eps (the length-force relation).

    Parameters
    ----------
    p : Dimensionless
        Parameters (``p.Q`` is ignored).
    lengths : array_like, optional
        Increasing positive lengths; by default ``n_points`` values spaced geometrically from
        ``0.01`` of the tip scale to the truncated semi-infinite domain.
    n_points : int
        Number of default lengths, >= 2.
    **opts
        :class:`~neurogel.axoplasm.collocation.Resolution` options.

    Returns
    -------
    xarray.Dataset
        ``Q`` and ``status`` over ``length``; attrs ``Q_mu``, ``Q_s`` (the ``l -> inf`` limit
        from :func:`~neurogel.axoplasm.waves.stalling_threshold`) and provenance.
    """
    res = Resolution.from_options(**opts)
    thr = stalling_threshold(p, n=res.n, n_widths=res.n_widths, tol=res.tol)
    if lengths is None:
        if not (isinstance(n_points, int) and n_points >= 2):
            raise ValueError(f"n_points must be an integer >= 2, got {n_points!r}")
        top = thr.domain_length if thr.success else 1e3 * tip_scale(p, 0.0)
        lengths = np.geomspace(0.01 * tip_scale(p, 0.0), top, n_points)
    lengths = np.asarray(lengths, dtype=float)
    if lengths.ndim != 1 or lengths.size < 1 or not np.all(np.isfinite(lengths)) \
            or np.any(lengths <= 0) or np.any(np.diff(lengths) <= 0):
        raise ValueError("lengths must be a 1-d increasing array of finite positive values")
    Q = np.full(lengths.size, np.nan)
    status = np.zeros(lengths.size, dtype=int)
    previous = None
    q = p.replace(Q=0.5 * (p.Qmu + static_eps0.threshold(p)))
    for i, length in enumerate(lengths):
        system, r = _branch_solve(q, float(length), res, previous)
        status[i] = int(r.status)
        if r.status.success:
            Q[i] = float(r.z[-1]) + p.Qmu
            previous = (system, r.z)
        else:
            previous = None
    import xarray as xr

    ds = xr.Dataset({"Q": ("length", Q, {"long_name": "tip load of the static state"}),
                     "status": ("length", status)}, coords={"length": lengths})
    ds.attrs.update(provenance(method="chebyshev_collocation", kind="static_branch",
                               Q_mu=p.Qmu, Q_s=thr.Q_s, Q_s_status=int(thr.status),
                               **{f"param_{k}": float(v) for k, v in p.to_dict().items()}))
    return ds
