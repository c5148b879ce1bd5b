"""The growth cone of Sec. III: a visco-contractile segment of fixed length ``L`` pushed by
polymerisation ``v_p`` at its front and pulled by the tip load ``Q`` at its rear.

Solving Eq. stress_gc with Eqs. bc_gc and fixed_length gives (dimensionless, velocities in
``E/sqrt(eta zeta_mu)``, loads in ``E``)

    V_gc = (v_p - Q / (sqrt(a) tanh(L/(2 l_c)))) / 2,

which is Eq. velocity_cone when ``L >> 2 l_c``.  The stall load is
``Q_gc = sqrt(a) v_p tanh(L/(2 l_c))``.
"""

from __future__ import annotations

import math

from ..parameters import Dimensionless

__all__ = ["velocity", "stall_load"]


def velocity(p: Dimensionless, Q: float | None = None) -> float:
    """Growth-cone velocity at tip load ``Q`` (``p.Q`` when omitted).

    Examples
    --------
    >>> velocity(Dimensionless(a=0.1, vp=0.14), Q=0.0)
    0.07
    """
    load = p.Q if Q is None else Q
    return 0.5 * (p.vp - load / (math.sqrt(p.a) * math.tanh(p.gc_length_ratio)))


def stall_load(p: Dimensionless) -> float:
    """``Q_gc = sqrt(a) v_p tanh(L/(2 l_c))`` (``sqrt(a) v_p`` in the paper's limit)."""
    return p.Q_gc
