"""Linear stability of the homogeneous cortex of a long neurite (the contractile instability).

Far from both ends of a long neurite the state ``rho = 1``, ``c = 1``, ``v = 0`` solves
Eqs. Model_final / mot_bal (scaled).  Perturbing it by ``(r, gamma, V) exp(i k x + s t)`` and
eliminating the cortical velocity with the linearised Eq. Model_final_1,
``i k V = G(k) [(1 - w) r - w Qc gamma]``, ``G = k^2 / (a + w k^2)``, gives

    s r     = -[eps + (1 - w)(k^2 + G)] r + w Qc G gamma,
    s gamma = -(1 - w) G r - [1/tau_c + D k^2 - w Qc G] gamma.

With ``A = eps + (1 - w)(k^2 + G)``, ``B = 1/tau_c + D k^2`` and ``E = eps + (1 - w) k^2``
the trace and determinant are ``T = w Qc G - A - B`` and ``Delta = A B - w Qc G E``.  The mode
``k`` is unstable once ``Qc`` passes the smaller of

    Qc_stationary(k) = A B / (w G E)      (Delta = 0, a real eigenvalue crosses zero),
    Qc_oscillatory(k) = (A + B) / (w G)   (T = 0 with Delta > 0, a Hopf pair crosses),

and the contractility threshold of the homogeneous cortex is the minimum over ``k``; its
minimiser is the critical wavenumber, ``2 pi / k`` the selected wavelength.  Microtubules
stabilise: they add ``(1 - w) G`` to ``A`` and, through the pressure they exert on the cortex,
the ratio ``A / E > 1``; with ``w -> 1`` the classical active-gel threshold
``w Qc G = 1/tau_c + D k^2`` is recovered.  With homogeneous motors (``D = inf`` or
``tau_c = 0``) the single eigenvalue ``-A`` is negative: no instability.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize_scalar

from ..parameters import Dimensionless
from .parameters import MotorParameters

__all__ = ["growth_matrix", "dispersion", "growth_rate", "Threshold", "threshold",
           "fastest_mode", "unstable", "Instability", "instability"]

Array = NDArray[np.float64]


def _terms(k: Array, p: Dimensionless, m: MotorParameters) -> tuple[Array, ...]:
    k2 = k * k
    G = k2 / (p.a + p.w * k2)
    A = p.eps + (1.0 - p.w) * (k2 + G)
    B = m.turnover_rate + m.D * k2
    E = p.eps + (1.0 - p.w) * k2
    return G, A, B, E


def growth_matrix(k: ArrayLike, p: Dimensionless, m: MotorParameters) -> Array:
    """Matrix of the linearised (microtubule, motor) system, shape ``k.shape + (2, 2)``.

    Examples
    --------
    >>> M = growth_matrix(1.0, Dimensionless(), MotorParameters())
    >>> M.shape
    (2, 2)
    """
    if m.homogeneous:
        raise ValueError("parameter 'motors' is homogeneous (D = inf or tau_c = 0): the motor "
                         "equation is absent; use dispersion() for the single eigenvalue")
    k = np.asarray(k, dtype=float)
    G, A, B, _ = _terms(k, p, m)
    M = np.empty(k.shape + (2, 2))
    M[..., 0, 0] = -A
    M[..., 0, 1] = p.w * p.Qc * G
    M[..., 1, 0] = -(1.0 - p.w) * G
    M[..., 1, 1] = -B + p.w * p.Qc * G
    return M


def dispersion(k: ArrayLike, p: Dimensionless, m: MotorParameters) -> Array:
    """Growth rates ``s(k)`` (complex, shape ``k.shape + (2,)``, largest real part first).

    ``s = T/2 +- sqrt(T^2/4 - Delta)`` from the trace and determinant of
    :func:`growth_matrix`.  For homogeneous motors the shape is ``k.shape + (1,)`` with
    ``s = -A(k)``.

    Examples
    --------
    >>> s = dispersion([0.5, 3.0], Dimensionless(Qc=5.0), MotorParameters(D=0.1, tau_c=1.0))
    >>> bool(s[1, 0].real > 0 > s[0, 0].real)
    True
    """
    k = np.asarray(k, dtype=float)
    G, A, B, E = _terms(k, p, m)
    if m.homogeneous:
        return (-A)[..., None].astype(complex)
    T = p.w * p.Qc * G - A - B
    det = A * B - p.w * p.Qc * G * E
    root = np.sqrt((0.25 * T * T - det).astype(complex))
    return np.stack([0.5 * T + root, 0.5 * T - root], axis=-1)


def growth_rate(k: ArrayLike, p: Dimensionless, m: MotorParameters) -> Array:
    """Largest real part of ``s(k)``."""
    return dispersion(k, p, m)[..., 0].real


def _onset(k: Array, p: Dimensionless, m: MotorParameters) -> tuple[Array, Array]:
    """Onset contractility of the modes ``k`` and whether it is stationary."""
    G, A, B, E = _terms(k, p, m)
    q_st = A * B / (p.w * G * E)
    q_os = (A + B) / (p.w * G)
    return np.minimum(q_st, q_os), q_st <= q_os


@dataclass(frozen=True)
class Threshold:
    """Contractility threshold of the homogeneous cortex.

    ``Qc`` is the smallest ``chi c_bar / E`` at which a mode grows, ``k`` its wavenumber,
    ``wavelength = 2 pi / k``, ``kind`` "stationary" or "oscillatory" (``frequency`` is the
    Hopf frequency at onset, 0 for a stationary onset).  ``Qc = inf`` for homogeneous motors.
    """

    Qc: float
    k: float
    wavelength: float
    kind: str
    frequency: float


def threshold(p: Dimensionless, m: MotorParameters) -> Threshold:
    """Minimum over ``k`` of the onset contractility (independent of ``p.Qc``).

    Examples
    --------
    >>> th = threshold(Dimensionless(w=0.1, a=0.1, eps=1.0), MotorParameters(D=0.1, tau_c=1.0))
    >>> round(th.Qc, 3), round(th.wavelength, 3), th.kind
    (3.99, 2.099, 'stationary')
    """
    if m.homogeneous:
        return Threshold(math.inf, math.nan, math.nan, "none", 0.0)
    # the onset curve is smooth in log k, tends to infinity at both ends (D > 0)
    grid = np.logspace(-4, 4, 801)
    i = int(np.argmin(_onset(grid, p, m)[0]))
    lo, hi = np.log(grid[max(i - 1, 0)]), np.log(grid[min(i + 1, grid.size - 1)])
    opt = minimize_scalar(lambda z: float(_onset(np.exp(z), p, m)[0]), bounds=(lo, hi),
                          method="bounded", options={"xatol": 1e-12})
    k = math.exp(float(opt.x))
    qc_a, stationary = _onset(np.asarray(k), p, m)
    qc, kind = float(qc_a), "stationary" if bool(stationary) else "oscillatory"
    freq = 0.0
    if kind == "oscillatory":
        G, A, B, E = (float(t) for t in _terms(np.asarray(k), p, m))
        freq = math.sqrt(max(A * B - p.w * qc * G * E, 0.0))
    return Threshold(qc, k, 2.0 * math.pi / k, kind, freq)


def fastest_mode(p: Dimensionless, m: MotorParameters) -> tuple[float, float]:
    """Wavenumber and rate ``(k_max, s_max)`` of the fastest growing (or slowest decaying)
    mode at the contractility ``p.Qc``.

    Examples
    --------
    >>> k, s = fastest_mode(Dimensionless(eps=1.0, Qc=5.0), MotorParameters(D=0.1))
    >>> bool(s > 0)
    True
    """
    grid = np.logspace(-3, 3, 1201)
    rates = growth_rate(grid, p, m)
    i = int(np.argmax(rates))
    lo, hi = math.log(grid[max(i - 1, 0)]), math.log(grid[min(i + 1, grid.size - 1)])
    opt = minimize_scalar(lambda z: -float(growth_rate(math.exp(z), p, m)), bounds=(lo, hi),
                          method="bounded", options={"xatol": 1e-12})
    k = math.exp(float(opt.x))
    return k, float(growth_rate(k, p, m))


def unstable(p: Dimensionless, m: MotorParameters) -> bool:
    """True when the homogeneous cortex is linearly unstable at ``p.Qc``."""
    return p.Qc > threshold(p, m).Qc


@dataclass(frozen=True)
class Instability:
    """The contractile instability of the homogeneous cortex at the contractility ``p.Qc``.

    ``threshold`` is :func:`threshold`; when ``p.Qc`` exceeds it, ``k_fastest`` and
    ``growth_rate`` are those of :func:`fastest_mode` and ``fastest_wavelength`` is
    ``2 pi / k_fastest``; below it those three are NaN (no mode grows).
    """

    threshold: Threshold
    Qc: float
    unstable: bool
    k_fastest: float
    growth_rate: float
    fastest_wavelength: float


def instability(p: Dimensionless, m: MotorParameters) -> Instability:
    """Threshold, and the fastest growing mode where the cortex is unstable at ``p.Qc``.

    Examples
    --------
    >>> out = instability(Dimensionless(eps=1.0, Qc=5.0), MotorParameters(D=0.1))
    >>> out.unstable, bool(out.fastest_wavelength > 0)
    (True, True)
    """
    th = threshold(p, m)
    if p.Qc > th.Qc:
        k, s = fastest_mode(p, m)
        return Instability(th, p.Qc, True, k, s, 2.0 * math.pi / k)
    return Instability(th, p.Qc, False, math.nan, math.nan, math.nan)
