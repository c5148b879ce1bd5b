"""The growth cone of Sec. III: a visco-contractile segment of fixed length ``L`` pushed by
polymerisation ``v_p`` at its front and pulled by the tip load ``Q`` at its rear.

Solving Eq. stress_gc with Eqs. bc_gc and fixed_length gives (dimensionless, velocities in
``E/sqrt(eta zeta_mu)``, loads in ``E``)

    V_gc = (v_p - Q / (sqrt(a) tanh(L/(2 l_c)))) / 2 = (Q_gc - Q) / (2 sqrt(a) T),

which is Eq. velocity_cone when ``L >> 2 l_c`` (``T = tanh(L/(2 l_c)) -> 1``).  The stall
load is ``Q_gc = sqrt(a) v_p T``.

This module is the one owner of the law: the velocity, the stall load, its inverse (the load
at a given velocity) and the affine coefficients with which the axoplasm solvers couple the
tip to the cone all derive from :func:`compliance` and :func:`stall_load`.
"""

from __future__ import annotations

import math

from ..parameters import Dimensionless

__all__ = ["affine_coefficients", "compliance", "load_at_velocity", "stall_load",
           "stalling_polymerisation", "velocity"]


def compliance(p: Dimensionless) -> float:
    """``2 sqrt(a) tanh(L/(2 l_c))``: the load drop per unit velocity, ``V_gc = (Q_gc - Q)/C``.

    Examples
    --------
    >>> round(compliance(Dimensionless(a=0.25, gc_length_ratio=math.inf)), 12)
    1.0
    """
    return 2.0 * math.sqrt(p.a) * math.tanh(p.gc_length_ratio)


def stall_load(p: Dimensionless) -> float:
    """``Q_gc = sqrt(a) v_p tanh(L/(2 l_c))``, the load at which the cone stops (Sec. III).

    Examples
    --------
    >>> round(stall_load(Dimensionless(a=0.1, vp=0.14, gc_length_ratio=math.inf)), 6)
    0.044272
    """
    return 0.5 * compliance(p) * p.vp


def stalling_polymerisation(p: Dimensionless, Q: float) -> float:
    """The polymerisation velocity ``v_p`` at which the cone stalls at the load ``Q``.

    Examples
    --------
    >>> p = Dimensionless(a=0.1, vp=0.14, gc_length_ratio=5.0)
    >>> round(stalling_polymerisation(p, stall_load(p)), 12)
    0.14
    """
    return 2.0 * Q / compliance(p)


def velocity(p: Dimensionless, Q: float | None = None) -> float:
    """Growth-cone velocity ``V_gc`` at tip load ``Q`` (``p.Q`` when omitted).

    Examples
    --------
    >>> velocity(Dimensionless(a=0.1, vp=0.14, gc_length_ratio=math.inf), Q=0.0)
    0.07
    """
    load = p.Q if Q is None else Q
    return 0.5 * (p.vp - 2.0 * load / compliance(p))


def load_at_velocity(p: Dimensionless, V: float) -> float:
    """Inverse of :func:`velocity`: the tip load ``Q_gc - C V`` at which the cone moves at ``V``.

    Examples
    --------
    >>> p = Dimensionless(a=0.1, vp=0.14, gc_length_ratio=math.inf)
    >>> round(velocity(p, load_at_velocity(p, 0.02)), 12)
    0.02
    """
    return stall_load(p) - compliance(p) * V


def affine_coefficients(p: Dimensionless) -> tuple[float, float, float]:
    """``(c0, cQ, cV)`` of the tip coupling ``V_gc(Q) - V = c0 + cQ Q + cV V = 0``.

    These are ``(v_p / 2, -1 / C, -1)``, with ``C`` the :func:`compliance`, the affine law that
    :meth:`neurogel.axoplasm.TipCoupling.growth_cone` imposes at the free tip.

    Examples
    --------
    >>> c0, cQ, cV = affine_coefficients(Dimensionless(a=0.25, vp=0.2, gc_length_ratio=math.inf))
    >>> round(c0, 12), round(cQ, 12), cV
    (0.1, -1.0, -1.0)
    """
    return 0.5 * p.vp, -1.0 / compliance(p), -1.0
