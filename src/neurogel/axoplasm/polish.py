"""Deciding a static state by polishing the run's state to the steady state it approaches.

A static state of the semi-discretisation is a zero of ``f`` in ``M z' = f(z)`` (Eqs.
eq:evol:matter - eq:BC:evol:1:sigma with ``dl/dt = V = 0``).  Waiting for the transient to
decay below ``static_tol`` takes many relaxation times of the slowest mode (a rate down to
~ 0.005 eps for short neurites), while near the end of that wait the run is already in the
linear neighbourhood of the steady state.  :func:`polish_static` then

1. solves ``f(z*) = 0`` from the run's state ``z`` by pseudo-transient Newton steps
   ``(M - H_k J(z_k)) dz = H_k f(z_k)``, ``H_k`` growing a hundredfold per step (backward Euler
   steps that become Newton steps), until the step is below ``1e-6`` of the error weights
   (``1e-12`` relative for the default ``rtol``);
2. checks that the run is heading there: the deviation ``d = z - z*`` (differential rows)
   and the run's derivative ``f(z)`` must be parallel, ``f(z) = lambda_1 M d`` to within
   ``ALIGNMENT`` in the error-weighted norm, with ``lambda_1 < 0``.  This holds only in the
   linear neighbourhood of ``z*`` and when the deviation lies along a decaying mode;
3. checks that ``z*`` is stable in its slowest mode: inverse iteration with
   ``(M - H J(z*))^{-1} M`` (the eigenvalue ``lambda`` of ``J v = lambda M v`` nearest 0,
   ``mu = 1 / (1 - H lambda)``) from ``d`` plus a generic perturbation must converge to a
   real ``lambda_min < 0``.  A saddle (an unstable static state near the stalling
   threshold, approached along its stable manifold) has a small positive eigenvalue and is
   refused.

A refused polish changes nothing: the run goes on and the extrapolation of
:mod:`neurogel.axoplasm.events` (or a later polish) decides.  An accepted one decides the
static state with the length ``l*`` of ``z*``: the run's own limit, without its remaining
transient, so the reported length carries the error of the spatial discretisation only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from ..engine.protocol import BorderedBandModel

__all__ = ["Polish", "polish_static", "steady_newton", "ALIGNMENT", "STEP_TOL"]

Array = NDArray[np.float64]

#: largest relative misfit ``|f(z) - lambda_1 M d| / |f(z)|`` of the linear neighbourhood
ALIGNMENT = 0.2
#: the Newton steps end when a step is below this fraction of the error weights
STEP_TOL = 1e-6
MAX_NEWTON = 12
H_GROWTH = 100.0
INVERSE_ITERATIONS = 40
EIGEN_AGREEMENT = 1e-7


class SteadyNewton(Protocol):
    """What a stepper offers for the polish (both steppers of the engine do)."""

    def steady_step(self, z: Array, H: float) -> tuple[Array, bool]: ...

    def shift_invert(self, x: Array) -> Array: ...


@dataclass(frozen=True)
class Polish:
    """Outcome of :func:`polish_static`: ``accepted`` with the steady state ``z``, the
    decay rate ``-lambda_1`` of the run's deviation, the eigenvalue ``smallest`` of ``z*``
    nearest zero, the size of the last Newton step in ``l`` (``remaining``), and why not
    (``reason``) when refused."""

    accepted: bool
    z: Array | None
    rate: float
    smallest: float
    remaining: float
    reason: str


def _refused(reason: str, rate: float = math.nan, smallest: float = math.nan) -> Polish:
    return Polish(False, None, rate, smallest, math.nan, reason)


def steady_newton(stepper: SteadyNewton, disc: BorderedBandModel, z: Array, H: float,
                  weights: Array) -> tuple[Array, float, float] | None:
    """Pseudo-transient Newton steps from ``z`` (``H`` growing by ``H_GROWTH`` per step) to
    a steady state: ``(z*, |last step in l|, last H)``, or None when a step fails or
    ``MAX_NEWTON`` steps do not bring the step below ``STEP_TOL`` of ``weights``."""
    finite = np.isfinite(weights)
    zk = np.array(z, dtype=float)
    for _ in range(MAX_NEWTON):
        znew, ok = stepper.steady_step(zk, H)
        if not ok or disc.admissible(znew):
            return None
        step = float(np.max(np.abs(znew - zk)[finite] / weights[finite]))
        step_l = abs(float(znew[disc.il] - zk[disc.il]))
        zk = znew
        if step <= STEP_TOL:
            return zk, step_l, H
        H *= H_GROWTH
    return None


def polish_static(stepper: SteadyNewton, disc: BorderedBandModel, z: Array, F: Array,
                  h: float, rtol: float, atol: float) -> Polish:
    """Polish the run's state ``z`` (derivative ``F`` on the differential rows, current step
    ``h``) to the static state it approaches; see the module docstring for the checks."""
    weights = disc.error_weights(z, rtol, atol)
    rows = np.flatnonzero(disc.differential & np.isfinite(weights))
    H = H_GROWTH * max(h, 1e-300)
    found = steady_newton(stepper, disc, z, H, weights)
    if found is None:
        return _refused("the steady Newton did not converge")
    zk, step_l, H = found
    # 2. the run's deviation decays along one mode: f(z) = lambda_1 M d
    w = weights[rows]
    d = (np.asarray(z) - zk)[rows] / w
    f = np.asarray(F)[rows] / w
    dd = float(d @ d)
    if not dd > 0.0:
        return _refused("the run is at the steady state already")
    lam1 = float(d @ f) / dd
    misfit = float(np.linalg.norm(f - lam1 * d) / max(np.linalg.norm(f), 1e-300))
    if not (lam1 < 0.0 and misfit <= ALIGNMENT):
        return _refused(f"the run is not in its linear neighbourhood (misfit {misfit:.2g})",
                        -lam1)
    # 3. the eigenvalue of z* nearest zero is real and negative
    generic = np.cos(np.arange(rows.size) * 2.399963)
    x = np.zeros(zk.size)
    x[rows] = (d + 1e-3 * np.linalg.norm(d) * generic / np.linalg.norm(generic)) * w
    lam_prev = math.nan
    for _ in range(INVERSE_ITERATIONS):
        y = stepper.shift_invert(x)
        xr, yr = x[rows] / w, y[rows] / w
        mu = float(xr @ yr) / float(xr @ xr)
        lam = (1.0 - 1.0 / mu) / H if mu != 0.0 else math.inf
        norm = float(np.linalg.norm(yr))
        if not (math.isfinite(lam) and norm > 0.0):
            return _refused("the stability of the steady state could not be measured", -lam1)
        x = y / norm
        if abs(lam - lam_prev) <= EIGEN_AGREEMENT * abs(lam):
            break
        lam_prev = lam
    else:
        return _refused("the eigenvalue nearest zero did not converge (complex?)", -lam1)
    if not lam < 0.0:
        return _refused(f"the steady state is unstable (eigenvalue {lam:.3g})", -lam1, lam)
    return Polish(True, zk, -lam1, lam, step_l, "")
