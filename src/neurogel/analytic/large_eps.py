"""The limit of large eps (Sec. II.F, second paragraph), derived anew.

For ``eps >> 1`` the density relaxes to 1 except in a tip layer whose width is set by the
balance of microtubule diffusion ``(1 - w) rho''`` with the source ``eps (1 - rho)``:
``delta ~ sqrt((1 - w)(1 + p)/eps)``, not ``1/eps`` as in the paper's ansatz.  Across this thin
layer the cortex velocity is continuous (the operator ``w v'' - a v`` regularises), so with
``p = exp(Q - Qmu) - 1`` the Stefan condition gives, to the two leading orders,

    V = p sqrt((1 - w) eps / (1 + p)) + [w (Q - Qc) + (1 - w)(Q - Qmu)] / sqrt(w a),

the second term being the cortex velocity at the tip of a long neurite, ``v(l)``, obtained by
integrating Eq. Model_final_sim_nd_1 across the layer (the jump of ``w v'`` equals
``(1 - w)(Qmu - Q)``).  The leading term grows like ``sqrt(eps)``, not like ``eps`` as printed,
and the stall load approaches ``Qmu`` like ``eps^(-1/2)``:
``Q_s - Qmu ~ sqrt(w/a) (Qc - Qmu) / sqrt((1 - w) eps)``.  The paper's printed law is kept as
:func:`paper_velocity` for comparison (docs/errata.md).
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

from ..parameters import Dimensionless

__all__ = ["tip_cortex_velocity", "velocity", "threshold", "paper_velocity"]


def tip_cortex_velocity(p: Dimensionless) -> float:
    """Cortex velocity at the tip of a long neurite, ``[w(Q-Qc) + (1-w)(Q-Qmu)]/sqrt(w a)``."""
    return (p.w * (p.Q - p.Qc) + (1.0 - p.w) * (p.Q - p.Qmu)) / math.sqrt(p.w * p.a)


def velocity(p: Dimensionless) -> float:
    """Two-term large-eps tip velocity of a long neurite (module docstring)."""
    q = math.expm1(p.Q - p.Qmu)
    return q * math.sqrt((1.0 - p.w) * p.eps / (1.0 + q)) + tip_cortex_velocity(p)


def threshold(p: Dimensionless) -> float:
    """Load at which :func:`velocity` vanishes: the large-eps stall load.

    Examples
    --------
    >>> p = Dimensionless(w=0.1, a=0.1, eps=1e4, Qc=0.3, Qmu=0.0)
    >>> round(threshold(p) / (math.sqrt(p.w / p.a) * 0.3 / math.sqrt(0.9e4)), 2)
    0.9
    """
    f = lambda q: velocity(p.replace(Q=q))  # noqa: E731
    hi = p.Qmu + 1.0
    while f(hi) < 0:
        hi = p.Qmu + 2 * (hi - p.Qmu)
    return brentq(f, p.Qmu - 1.0 if f(p.Qmu - 1.0) < 0 else p.Qmu - 10.0, hi, xtol=1e-14)


def paper_velocity(p: Dimensionless) -> float:
    """The printed law ``(1 - w) sqrt(a) eps (1 - e^{Qmu-Q}) / e^{Qmu-Q}`` (not confirmed)."""
    r = math.exp(p.Qmu - p.Q)
    return (1.0 - p.w) * math.sqrt(p.a) * p.eps * (1.0 - r) / r
