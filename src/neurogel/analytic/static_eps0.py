"""Static states in the limit eps -> 0 (Sec. II.F, Eqs. static_density, eq_integ_length,
eq_thresh_static and Appendix A).

With ``eps = 0`` the flux ``rho v_mu`` of Eq. static_syst_2 is constant and vanishes at both
ends, so ``v = (1 - w) (log rho)'`` and Eq. static_syst_1 becomes ``w v'' - (1 + a) v = 0``:

    v(x)     = (Q - Qc) lam sinh(x/lam) / cosh(l/lam),        lam = sqrt(w / (1 + a)),
    sigma(x) = Q - a w/(1+a) (Q - Qc) [1 - cosh(x/lam)/cosh(l/lam)],
    rho(x)   = exp(Qmu - Q + (sigma(x) - Q) / (a (1 - w))).

The length follows from mass balance, ``(1/l) int_0^l rho dx = 1`` (Eq. eq_integ_length),
which has exactly one root for ``Qmu < Q < Qs0 = (Qmu + f0 Qc)/(1 + f0)``,
``f0 = w / ((1 + a)(1 - w))`` (Appendix A).  The printed sigma(x) lacks the additive ``Q``
and Appendix A's ``l_w`` carries a spurious factor ``a``; see docs/errata.md.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, Status, physical_kinds
from .roots import brent

__all__ = [
    "f0",
    "decay_length",
    "threshold",
    "velocity",
    "stress",
    "density",
    "mass_residual",
    "StaticLength",
    "static_length",
]


def f0(w: float, a: float) -> float:
    """``f0 = w / ((1 + a)(1 - w))`` of Eq. eq_integ_length."""
    return w / ((1.0 + a) * (1.0 - w))


def decay_length(w: float, a: float) -> float:
    """``lam = sqrt(w / (1 + a))``, the decay length of the static velocity."""
    return math.sqrt(w / (1.0 + a))


def threshold(p: Dimensionless) -> float:
    """Static threshold ``Qs0 = (Qmu + f0 Qc) / (1 + f0)`` (Eq. eq_thresh_static).

    Examples
    --------
    >>> round(threshold(Dimensionless(w=0.1, a=0.1, Qc=0.3, Qmu=0.03)), 6)
    0.054771
    """
    f = f0(p.w, p.a)
    return (p.Qmu + f * p.Qc) / (1.0 + f)


def _cosh_ratio(x: NDArray[np.float64], length: float, lam: float) -> NDArray[np.float64]:
    """``cosh(x/lam) / cosh(l/lam)`` for 0 <= x <= l, without overflow."""
    inv = 1.0 / lam
    ratio = np.exp((x - length) * inv) * (1.0 + np.exp(x * (-2.0 * inv)))
    ratio /= 1.0 + math.exp(-2.0 * length * inv)
    return ratio


def velocity(x: ArrayLike, length: float, p: Dimensionless) -> NDArray[np.float64]:
    """Static cortical velocity ``v(x)`` (Sec. II.F)."""
    lam = decay_length(p.w, p.a)
    x = np.asarray(x, dtype=float)
    ratio = (np.exp((x - length) / lam) - np.exp(-(x + length) / lam)) / (
        1.0 + np.exp(-2.0 * length / lam)
    )
    return (p.Q - p.Qc) * lam * ratio


def stress(x: ArrayLike, length: float, p: Dimensionless) -> NDArray[np.float64]:
    """Total stress ``sigma(x) = Q - a int_x^l v``; ``sigma(l) = Q``."""
    lam = decay_length(p.w, p.a)
    x = np.asarray(x, dtype=float)
    return p.Q - p.a * p.w / (1.0 + p.a) * (p.Q - p.Qc) * (1.0 - _cosh_ratio(x, length, lam))


def density(x: ArrayLike, length: float, p: Dimensionless) -> NDArray[np.float64]:
    """Static density, Eq. static_density, with the stress of :func:`stress`."""
    sig = stress(x, length, p)
    return np.exp(p.Qmu - p.Q + (sig - p.Q) / (p.a * (1.0 - p.w)))


_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(20)


@functools.lru_cache(maxsize=64)
def _panels(n_panels: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss-Legendre points of ``n_panels`` panels of width 2 on ``[0, 2 n_panels]``, and
    their weights, as flat read-only arrays."""
    points = ((2.0 * np.arange(n_panels) + 1.0)[:, None] + _GL_NODES[None, :]).ravel()
    weights = np.tile(_GL_WEIGHTS, n_panels)
    points.flags.writeable = weights.flags.writeable = False
    return points, weights


def _log_mean_density(length: float, p: Dimensionless) -> float:
    """``log((1/l) int_0^l rho dx)`` computed stably for any l > 0.

    Writing ``rho = rho_tip exp(B g)`` with ``B = f0 (Qc - Q)`` and ``1 - g = c(s)`` decaying
    away from the tip (``s = l - x``), the mean is ``rho_tip e^B (1 - J/l)`` with
    ``J = int_0^l (1 - e^{-B c(s)}) ds`` bounded as l grows.
    """
    lam = decay_length(p.w, p.a)
    B = f0(p.w, p.a) * (p.Qc - p.Q)
    # composite Gauss-Legendre on panels of width lam: the integrand varies on that scale only,
    # and beyond 40 lam it is below e^-40 of its tip value
    upper = min(length, 40.0 * lam)
    n_panels = max(1, math.ceil(upper / lam))
    half = 0.5 * upper / n_panels
    points, weights = _panels(n_panels)
    c = _cosh_ratio(length - half * points, length, lam)
    J = -half * float(np.expm1(-B * c) @ weights)
    frac = 1.0 - J / length
    if frac > 0.5:
        return p.Qmu - p.Q + B + math.log(frac)
    # 1 - J/l cancels when B is large (w -> 1): use 1 - J/l = ((l - upper) + int e^{-B c}) / l,
    # a sum of positive terms, in logarithms
    terms = np.log(half * weights) - B * c
    if length > upper:
        terms = np.append(terms, math.log(length - upper))
    top = float(np.max(terms))  # log-sum-exp, shifted by the largest term
    log_sum = top + math.log(float(np.sum(np.exp(terms - top))))
    return p.Qmu - p.Q + B + log_sum - math.log(length)


def mass_residual(length: float, p: Dimensionless) -> float:
    """Residual of Eq. eq_integ_length in log form: ``log((1/l) int_0^l rho) = 0`` at a root."""
    return _log_mean_density(length, p)


@dataclass(frozen=True)
class StaticLength(SolverResult):
    """Result of :func:`static_length`: ``length`` is NaN unless ``status`` succeeded."""

    PHYSICAL = physical_kinds(lengths=("length",), loads=("Q_s0",))

    length: float
    status: Status
    message: str
    residual: float
    Q_s0: float


def static_length(p: Dimensionless, rtol: float = 1e-12) -> StaticLength:
    """Solve Eq. eq_integ_length for the static length at load ``p.Q``.

    The root is bracketed on a logarithmic scale of ``l`` and polished by Brent's method
    (:func:`.roots.brent`); it exists for ``Q`` strictly between ``Qmu`` and ``Qs0`` and
    nowhere else: stable for ``Qmu < Q < Qs0``, unstable (the length that separates collapse
    from motion, :func:`neurogel.results.bistable`) for ``Qs0 < Q < Qmu``.  The mean density
    tends to ``exp(Qmu - Q)`` as ``l -> 0`` and to ``exp(Qmu - Q + f0 (Qc - Q))`` as
    ``l -> inf``; the residual changes sign between the two in either ordering.

    Examples
    --------
    >>> r = static_length(Dimensionless(w=0.1, a=0.1, Q=0.04, Qc=0.3, Qmu=0.03))
    >>> r.success, round(r.length, 6)
    (True, 0.435267)
    """
    qs0 = threshold(p)
    if not min(p.Qmu, qs0) < p.Q < max(p.Qmu, qs0):
        msg = (f"{MESSAGES[Status.NO_SOLUTION]} A static state at eps -> 0 needs Q strictly "
               f"between Qmu = {p.Qmu:.6g} and Qs0 = {qs0:.6g}; got Q = {p.Q:.6g}.")
        return StaticLength(math.nan, Status.NO_SOLUTION, msg, math.nan, qs0)
    sign = 1.0 if p.Q > p.Qmu else -1.0  # the residual rises with l when Q > Qmu, else falls
    lam = decay_length(p.w, p.a)
    log_lo, log_hi = math.log(0.25 * lam), math.log(lam)

    def residual(s: float) -> float:
        return sign * mass_residual(math.exp(s), p)

    f_lo = residual(log_lo)
    while f_lo > 0.0 and log_lo > -690.0:             # down to l ~ 1e-300
        log_lo -= math.log(100.0)
        f_lo = residual(log_lo)
    f_hi = residual(log_hi)
    while f_hi < 0.0:
        log_hi += math.log(4.0)
        if log_hi > 690.0:                             # l ~ 1e300
            msg = f"{MESSAGES[Status.NO_SOLUTION]} No sign change of the mass residual found."
            return StaticLength(math.nan, Status.NO_SOLUTION, msg, math.nan, qs0)
        f_hi = residual(log_hi)
    info = brent(residual, log_lo, log_hi, xtol=1e-15,
                 rtol=max(rtol, 4 * np.finfo(float).eps), fa=f_lo, fb=f_hi)
    length = math.exp(info.root)
    if not info.converged:
        return StaticLength(length, Status.CONVERGENCE_FAILURE,
                            MESSAGES[Status.CONVERGENCE_FAILURE], math.nan, qs0)
    return StaticLength(length, Status.SUCCESS, MESSAGES[Status.SUCCESS],
                        mass_residual(length, p), qs0)
