"""The whole neurite of Sec. IV.A: growth cone and axoplasm coupled by stress continuity.

The tip load ``Q`` is common to the axoplasm and the growth cone.  With the axoplasm's
stall loads ``Q_mu`` and ``Q_s`` and the growth cone's ``Q_gc``
(:func:`neurogel.results.classify` at the load ``Q_gc``):

* ``Q_gc`` below both ``Q_mu`` and ``Q_s``: collapse;
* ``Q_mu < Q_gc < Q_s``: static, the cone is stalled so ``Q = Q_gc`` and the length is the
  axoplasm's static length at that load (Eq. finite_length_axon);
* ``Q_gc >= Q_s`` (and ``Q_gc > Q_mu``), or ``Q_s < Q_gc < Q_mu`` where the static state is
  unstable (:func:`neurogel.results.bistable`): motile, ``V_gc(Q) = V_n(Q)``.  With
  ``V_gc = (Q_gc - Q)/(2 sqrt(a) T)``, ``T = tanh(L/(2 l_c))``, and the linear law
  ``V_n = K (Q - Q_s)`` this gives

      V = (Q_gc - Q_s) / (2 sqrt(a) T + 1/K),   K = (1 - w)(1 + f_eff)/sqrt(eta_eff),

  whereas the printed Eq. velocity_total_neurite has ``K`` in place of ``1/K``
  (docs/errata.md).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from ..parameters import Dimensionless
from ..results import State, StateLoads, bistable, bistable_note, classify, physical_kinds
from . import growth_cone, metamodel

__all__ = ["NeuriteState", "coupled_velocity", "neurite_state_metamodel"]


@dataclass(frozen=True)
class NeuriteState(StateLoads):
    """State of the whole neurite.

    ``length`` is the static length (``inf`` when motile, 0 when collapsed), ``velocity`` the
    steady tip velocity (0 unless motile), ``Q_tip`` the load at the axoplasm/cone junction.
    The state follows from the three stall loads by :func:`neurogel.results.classify` at
    ``Q = Q_gc``; :meth:`physical_values` gives lengths in um, velocities in um/h and the
    loads in Pa and pN.  ``message`` says why a ``failed`` state failed (empty otherwise).
    """

    PHYSICAL = {**StateLoads.PHYSICAL, **physical_kinds(loads=("Q_tip",))}

    Q_tip: float
    method: str
    message: str = ""

    def to_dict(self) -> dict[str, object]:
        """Plain mapping with ``state`` as a string (infinities kept as floats; the JSON
        encoder :mod:`neurogel.jsonable` writes them as ``null``)."""
        out = asdict(self)
        out["state"] = self.state.value
        return out


def coupled_velocity(p: Dimensionless, Q_s: float, slope: float) -> tuple[float, float]:
    """Velocity and tip load of the motile neurite for an axoplasm law ``V_n = slope (Q - Q_s)``.

    Returns ``(V, Q_tip)`` solving ``V_gc(Q) = V_n(Q)`` with the growth-cone law of
    :mod:`neurogel.analytic.growth_cone`, ``V_gc = (Q_gc - Q) / C``.
    """
    V = (growth_cone.stall_load(p) - Q_s) / (growth_cone.compliance(p) + 1.0 / slope)
    return V, Q_s + V / slope


def neurite_state_metamodel(
    p: Dimensionless, n: float = metamodel.PAPER_N, m: float = metamodel.PAPER_M
) -> NeuriteState:
    """Whole-neurite state, length and velocity from the meta-model (the paper's route).

    ``p.Q`` is ignored: the load at the tip is set by the growth cone.

    Examples
    --------
    >>> s = neurite_state_metamodel(Dimensionless())  # Table I
    >>> s.state.value, round(s.length, 4)
    ('static', 0.7388)
    >>> from neurogel.parameters import PAPER_TEXT  # the paper's rounded point
    >>> round(neurite_state_metamodel(PAPER_TEXT).length, 4)
    0.5655
    """
    Q_mu, Q_gc = p.Qmu, growth_cone.stall_load(p)
    Q_s = metamodel.threshold(p, n, m)
    state = classify(Q_mu, Q_s, Q_gc)
    if state is State.COLLAPSE:
        return NeuriteState(state, 0.0, 0.0, Q_mu, Q_s, Q_gc, Q_gc, "metamodel")
    if state is State.STATIC:
        length = metamodel.static_length(p.replace(Q=Q_gc), n, m)
        return NeuriteState(state, length, 0.0, Q_mu, Q_s, Q_gc, Q_gc, "metamodel")
    V, Q_tip = coupled_velocity(p, Q_s, metamodel.axoplasm_slope(p, n, m))
    note = bistable_note(metamodel.static_state_length(p.replace(Q=Q_gc), n, m)) \
        if bistable(Q_mu, Q_s, Q_gc) else ""
    return NeuriteState(state, math.inf, V, Q_mu, Q_s, Q_gc, Q_tip, "metamodel", note)
