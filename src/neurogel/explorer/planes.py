"""The whole-neurite phase diagram in a chosen plane (Figs. 6-8 of the paper).

An axis is a physical parameter of Table I, a dimensionless group of Eq. non_dim, the towing
force or a drug dose.  Each grid point is the current inputs with the two axis values
changed, and its colour is the state given by the order of the three loads (Sec. IV.A:
collapse, static, motile), computed exactly as :func:`neurogel.explorer.model.evaluate` does:
axis values are *untreated* values, the drug treatments act on top of them.

A physical axis changes the groups through Eq. non_dim, whose groups are monomials of the
physical parameters.  To stay within the response time, the map is measured on three probe
values with :func:`~neurogel.explorer.model.base_parameters` and each group fitted by
``c x**alpha``; the fit is checked at the third probe and replaced by the exact map, point by
point, when it does not hold.  When both axes act on one group, the group is
``g(x, y0) g(x0, y) / g(x0, y0)``, exact for monomials.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..analytic import metamodel
from ..analytic.neurite import classify
from ..parameters import Dimensionless, ParameterError
from ..results import State
from ..treatments import DRUGS, apply_treatments
from .controls import FORCE_CONTROL, GROWTH_CONE, PHYSICAL_CONTROLS, TIP_FORCE
from .model import Inputs, base_parameters

__all__ = ["Axis", "PhaseDiagram", "STATE_CODES", "available_axes", "axis_by_key",
           "phase_diagram", "physical_axis_groups"]

#: Colour index of each state in :attr:`PhaseDiagram.codes`; -1 marks an invalid point.
STATE_CODES: dict[State, int] = {State.COLLAPSE: 0, State.STATIC: 1, State.MOTILE: 2}

_GROUP_RANGES: dict[str, tuple[str, float, float, bool]] = {
    "Qc": ("Qc contractile load", 0.0, 0.6, False),
    "Qmu": ("Qμ microtubule stall load", -0.05, 0.15, False),
    "vp": ("vp polymerisation velocity", 0.0, 0.3, False),
    "a": ("a friction ratio", 0.01, 1.0, True),
    "eps": ("ε viscosity ratio", 1e-5, 1.0, True),
    "w": ("w cortex width ratio", 0.02, 0.5, False),
    "Q": ("Q applied tip load", -0.05, 0.15, False),
}


@dataclass(frozen=True)
class Axis:
    """One axis of a phase diagram.

    ``kind`` is ``"physical"``, ``"group"``, ``"force"`` or ``"dose"``; ``lo``/``hi`` are in
    the displayed unit (``factor`` SI units each, for physical axes).
    """

    key: str
    kind: str
    name: str
    label: str
    lo: float
    hi: float
    log: bool = False
    factor: float = 1.0


def available_axes(view: str, load: str) -> list[Axis]:
    """Axes offered in a view (``"physical"``/``"dimensionless"``) and load mode.

    Examples
    --------
    >>> [a.key for a in available_axes("dimensionless", "growth cone")][:3]
    ['group:Qc', 'group:Qmu', 'group:vp']
    """
    axes: list[Axis] = []
    if view == "physical":
        controls = PHYSICAL_CONTROLS + ((FORCE_CONTROL,) if load == TIP_FORCE else ())
        for c in controls:
            kind = "force" if c is FORCE_CONTROL else "physical"
            axes.append(Axis(f"{kind}:{c.name}", kind, c.name, c.label, c.start, c.end,
                             factor=c.factor))
    else:
        for name, (label, lo, hi, log) in _GROUP_RANGES.items():
            if name != "Q" or load == TIP_FORCE:
                axes.append(Axis(f"group:{name}", "group", name, label, lo, hi, log))
    axes += [Axis(f"dose:{d}", "dose", d, f"{d} dose", 0.0, 1.0) for d in DRUGS]
    return axes


def axis_by_key(key: str, view: str, load: str) -> Axis:
    """The axis ``key`` of :func:`available_axes`; ParameterError listing the valid keys."""
    axes = {a.key: a for a in available_axes(view, load)}
    if key not in axes:
        raise ParameterError(f"axis {key!r} is not offered in the {view} view with the {load}; "
                             f"valid axes are {sorted(axes)}")
    return axes[key]


@dataclass(frozen=True)
class PhaseDiagram:
    """States on a grid: ``codes[j, i]`` at ``(x[i], y[j])`` (see :data:`STATE_CODES`).

    ``x0, y0`` is the current point; ``message`` is empty unless the plane cannot be drawn,
    in which case ``codes`` is empty.
    """

    x_axis: Axis
    y_axis: Axis
    x: np.ndarray
    y: np.ndarray
    codes: np.ndarray
    x0: float
    y0: float
    message: str = ""


def _values(axis: Axis, current: float, n: int) -> np.ndarray:
    lo, hi = min(axis.lo, current), max(axis.hi, current)
    if axis.log and lo > 0:
        return np.geomspace(lo, hi, n)
    return np.linspace(lo, hi, n)


def _current(axis: Axis, inputs: Inputs, base: Dimensionless) -> float:
    if axis.kind == "group":
        return float(getattr(base, axis.name))
    if axis.kind == "physical":
        return float(inputs.physical[axis.name]) / axis.factor
    if axis.kind == "force":
        return float(inputs.force_pN)
    return float(inputs.doses.get(axis.name, 0.0))


def _monomial(xs: np.ndarray, probes: tuple[float, float, float],
              g: tuple[float, float, float]) -> np.ndarray | None:
    """``c x**alpha`` through the first two probes, or None if the third disagrees."""
    (p1, p2, p3), (g1, g2, g3) = probes, g
    if g1 == 0.0 or g2 == 0.0 or (g1 > 0) != (g2 > 0):
        return None
    alpha = math.log(g1 / g2) / math.log(p1 / p2)
    if abs(2 * alpha - round(2 * alpha)) < 1e-9:
        alpha = round(2 * alpha) / 2
    c = g1 / p1**alpha
    if not math.isclose(c * p3**alpha, g3, rel_tol=1e-10, abs_tol=0.0):
        return None
    if float(alpha).is_integer():
        return c * xs ** int(alpha)
    if np.any(xs <= 0):
        return None
    return c * xs**alpha


def physical_axis_groups(inputs: Inputs, name: str, si: np.ndarray) -> dict[str, np.ndarray]:
    """The groups that change along the physical axis ``name`` at SI values ``si``.

    Returns ``group -> values``; groups that do not depend on ``name`` are left out.  Exact:
    fitted monomials where they reproduce :func:`base_parameters` at a check value, the
    exact map point by point otherwise.  Maps are cached on everything they depend on
    (the physical parameters, the load mode and force, the axis values).
    """
    cols = _axis_map(name, tuple(sorted(inputs.physical.items())), inputs.load,
                     float(inputs.force_pN), tuple(float(x) for x in si))
    return {k: np.array(v) for k, v in cols}


@functools.lru_cache(maxsize=64)
def _axis_map(name: str, physical: tuple[tuple[str, float], ...], load: str, force: float,
              si: tuple[float, ...]) -> tuple[tuple[str, tuple[float, ...]], ...]:
    inputs = Inputs(dict(physical), load, force)

    def groups(x: float) -> dict[str, float]:
        return base_parameters(inputs.with_changes(physical={name: x}))[1].to_dict()

    xs = np.array(si)
    top = float(np.max(np.abs(xs))) or 1.0
    probes = (top, top / 2.0, top / 3.0)
    at = [groups(p) for p in probes]
    out: list[tuple[str, tuple[float, ...]]] = []
    exact: list[dict[str, float]] | None = None
    for key in at[0]:
        g = tuple(d[key] for d in at)
        if g[0] == g[1] == g[2]:
            continue
        fitted = _monomial(xs, probes, g)  # type: ignore[arg-type]
        if fitted is None:
            exact = exact or [groups(float(x)) for x in xs]
            fitted = np.array([d[key] for d in exact])
        out.append((key, tuple(float(v) for v in fitted)))
    return tuple(out)


def _axis_changes(axis: Axis, inputs: Inputs, values: np.ndarray
                  ) -> tuple[list[dict[str, float]], list[dict[str, float]]]:
    """Per axis value: (group changes, dose changes)."""
    n = len(values)
    if axis.kind == "group":
        return [{axis.name: float(v)} for v in values], [{}] * n
    if axis.kind == "dose":
        return [{}] * n, [{axis.name: float(v)} for v in values]
    if axis.kind == "force":
        phys, _ = base_parameters(inputs)
        return [{"Q": phys.scales.load_from_force(float(v))} for v in values], [{}] * n
    cols = physical_axis_groups(inputs, axis.name, values * axis.factor)
    return [{k: float(c[i]) for k, c in cols.items()} for i in range(n)], [{}] * n


def _state_code(p: Dimensionless, load: str) -> int:
    Q_s = metamodel.threshold(p)
    return STATE_CODES[classify(p.Qmu, Q_s, p.Q_gc if load == GROWTH_CONE else p.Q)]


def _combine(gx: dict[str, float], gy: dict[str, float], base: Dimensionless
             ) -> dict[str, float]:
    out = dict(gx)
    for k, v in gy.items():
        if k in out:
            b = getattr(base, k)
            if b == 0.0:
                raise ZeroDivisionError(k)
            out[k] = out[k] * v / b
        else:
            out[k] = v
    return out


def phase_diagram(inputs: Inputs, x_key: str, y_key: str, view: str, n: int = 30,
                  code: Callable[[Dimensionless, str], int] = _state_code) -> PhaseDiagram:
    """States on an ``n`` x ``n`` grid of the plane (``x_key``, ``y_key``).

    Raises
    ------
    ParameterError
        For invalid inputs, an unknown axis, or the same axis twice.

    Examples
    --------
    >>> d = phase_diagram(Inputs(), "group:Qmu", "group:Qc", "dimensionless", n=5)
    >>> d.codes.shape, sorted(set(d.codes.ravel().tolist())) <= [-1, 0, 1, 2]
    ((5, 5), True)
    """
    if n < 2:
        raise ParameterError(f"grid size n must be >= 2, got {n!r}")
    xa, ya = axis_by_key(x_key, view, inputs.load), axis_by_key(y_key, view, inputs.load)
    if xa.key == ya.key:
        raise ParameterError(f"the two axes of the plane must differ, both are {xa.key!r}")
    _, base = base_parameters(inputs)
    inputs.treatments()  # validate doses before any work
    x0, y0 = _current(xa, inputs, base), _current(ya, inputs, base)
    xs, ys = _values(xa, x0, n), _values(ya, y0, n)
    (gxs, dxs), (gys, dys) = _axis_changes(xa, inputs, xs), _axis_changes(ya, inputs, ys)
    codes = np.full((n, n), -1, dtype=np.int8)
    for j in range(n):
        for i in range(n):
            try:
                groups = _combine(gxs[i], gys[j], base)
            except ZeroDivisionError as exc:
                msg = (f"this plane cannot be drawn while {exc.args[0]} = 0 (both axes act on "
                       "it); move that parameter or choose another plane")
                return PhaseDiagram(xa, ya, xs, ys, np.empty((0, 0), np.int8), x0, y0, msg)
            doses = {**inputs.doses, **dxs[i], **dys[j]}
            try:
                p = apply_treatments(base.replace(**groups),
                                     [(d, v) for d, v in doses.items() if v != 0.0])
            except ParameterError:
                continue
            codes[j, i] = code(p, inputs.load)
    return PhaseDiagram(xa, ya, xs, ys, codes, x0, y0)
