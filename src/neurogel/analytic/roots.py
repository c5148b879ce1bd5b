"""A bracketing scalar root finder (Brent's method) in plain Python.

The closed forms need one root of a smooth scalar function per call; scipy's ``brentq``
would cost the half second of importing :mod:`scipy.optimize` to a command that runs for a
millisecond.  This is Brent's method (R. P. Brent, *Algorithms for Minimization without
Derivatives*, 1973, ch. 4): inverse quadratic interpolation or secant steps, kept inside the
bracket and at least as fast as bisection; tested against ``scipy.optimize.brentq``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

__all__ = ["RootResult", "brent"]

_EPS = 2.220446049250313e-16


@dataclass(frozen=True)
class RootResult:
    """The root, the number of iterations and whether the tolerance was met."""

    root: float
    iterations: int
    converged: bool


def brent(f: Callable[[float], float], a: float, b: float, xtol: float = 1e-15,
          rtol: float = 4 * _EPS, maxiter: int = 200, fa: float | None = None,
          fb: float | None = None) -> RootResult:
    """Root of ``f`` in ``[a, b]``, where ``f(a)`` and ``f(b)`` differ in sign.

    Stops when the bracket is narrower than ``xtol + rtol |x|`` (the criterion of
    ``scipy.optimize.brentq``).  ``fa``, ``fb``: the values ``f(a)``, ``f(b)`` when the
    caller has them already (a bracket search does), saving their evaluation.

    Examples
    --------
    >>> r = brent(lambda x: x * x - 2.0, 0.0, 2.0)
    >>> r.converged, abs(r.root - 2.0 ** 0.5) < 1e-15
    (True, True)
    """
    fa = f(a) if fa is None else fa
    fb = f(b) if fb is None else fb
    if fa == 0.0:
        return RootResult(a, 0, True)
    if fb == 0.0:
        return RootResult(b, 0, True)
    if (fa > 0.0) == (fb > 0.0):
        raise ValueError(f"f(a) and f(b) must differ in sign, got f({a!r}) = {fa!r} and "
                         f"f({b!r}) = {fb!r}")
    c, fc = a, fa
    d = e = b - a
    for iteration in range(1, maxiter + 1):
        if (fb > 0.0) == (fc > 0.0):  # keep the root between b and c
            c, fc = a, fa
            d = e = b - a
        if abs(fc) < abs(fb):  # b is the best estimate
            a, b, c = b, c, b
            fa, fb, fc = fb, fc, fb
        tol = 0.5 * (xtol + rtol * abs(b))
        m = 0.5 * (c - b)
        if abs(m) <= tol or fb == 0.0:
            return RootResult(b, iteration, True)
        if abs(e) >= tol and abs(fa) > abs(fb):
            s = fb / fa
            if a == c:  # secant
                p, q = 2.0 * m * s, 1.0 - s
            else:  # inverse quadratic interpolation
                q, r = fa / fc, fb / fc
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0))
                q = (q - 1.0) * (r - 1.0) * (s - 1.0)
            if p > 0.0:
                q = -q
            else:
                p = -p
            if 2.0 * p < min(3.0 * m * q - abs(tol * q), abs(e * q)):
                e, d = d, p / q
            else:  # interpolation would leave the bracket or converge slowly: bisect
                d = e = m
        else:
            d = e = m
        a, fa = b, fb
        b += d if abs(d) > tol else (tol if m > 0.0 else -tol)
        fb = f(b)
    return RootResult(b, maxiter, False)
