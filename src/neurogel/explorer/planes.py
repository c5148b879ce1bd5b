"""The whole-neurite phase diagram in a chosen plane (Figs. 6-8 of the paper).

An axis is a physical parameter of Table I, a dimensionless group of Eq. non_dim, the towing
force or a drug dose.  Each grid point is the current inputs with the two axis values
changed, and its colour is the state given by the order of the three loads (Sec. IV.A:
collapse, static, motile), computed exactly as :func:`neurogel.explorer.model.evaluate` does:
axis values are *untreated* values, the drug treatments act on top of them.

A physical (or force) axis changes the groups through Eq. non_dim, whose groups are monomials
of the physical parameters and of the force.  To stay within the response time, the map of
the one or two such axes is measured with :func:`~neurogel.explorer.model.base_parameters` on
probes at the axis ends and each group fitted by ``c x**alpha y**beta``; the law is checked
at a further probe and replaced by the exact map, point by point, when it does not hold.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..analytic import metamodel
from ..parameters import Dimensionless, ParameterError
from ..physical import TABLE_I
from ..results import STATE_CODES, classify
from ..sweep.grid import phase_grid
from ..treatments import DRUGS, apply_treatments
from .controls import FORCE_CONTROL, GROWTH_CONE, PHYSICAL_CONTROLS, TIP_FORCE
from .model import Inputs, base_parameters

__all__ = ["Axis", "PhaseDiagram", "INVALID", "available_axes", "axis_by_key",
           "phase_diagram", "input_plane_groups", "physical_axis_groups"]

#: Code of a point whose inputs are invalid in :attr:`PhaseDiagram.codes`; the states have
#: their codes of :data:`neurogel.results.STATE_CODES`.
INVALID = -1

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
    """States on a grid: ``codes[j, i]`` at ``(x[i], y[j])`` (codes of
    :data:`neurogel.results.STATE_CODES`, :data:`INVALID` where the inputs are invalid).

    ``x0, y0`` is the current point (untreated values); it is a grid point.
    """

    x_axis: Axis
    y_axis: Axis
    x: np.ndarray
    y: np.ndarray
    codes: np.ndarray
    x0: float
    y0: float


def _values(axis: Axis, current: float, n: int) -> np.ndarray:
    """``n`` values over the axis range (extended to ``current``), the nearest one moved onto
    ``current`` so that the marked point is a grid point."""
    lo, hi = min(axis.lo, current), max(axis.hi, current)
    log = axis.log and lo > 0
    values = np.geomspace(lo, hi, n) if log else np.linspace(lo, hi, n)
    distance = np.abs(np.log(values / current)) if log else np.abs(values - current)
    values[int(np.argmin(distance))] = current
    return values


def _current(axis: Axis, inputs: Inputs, base: Dimensionless) -> float:
    if axis.kind == "group":
        return float(getattr(base, axis.name))
    if axis.kind == "physical":
        return float(inputs.physical.get(axis.name, TABLE_I[axis.name].typical)) / axis.factor
    if axis.kind == "force":
        return float(inputs.force_pN)
    return float(inputs.doses.get(axis.name, 0.0))


def _input_setter(axis: Axis) -> tuple[str, str, float]:
    """``(field, name, factor)`` by which an input axis (physical or force) sets the inputs."""
    return ("force_pN", "", 1.0) if axis.kind == "force" else ("physical", axis.name,
                                                               axis.factor)


def _with(inputs: Inputs, setters: tuple[tuple[str, str, float], ...],
          point: tuple[float, ...]) -> Inputs:
    changes: dict[str, object] = {}
    for (fld, name, factor), v in zip(setters, point, strict=True):
        if fld == "force_pN":
            changes["force_pN"] = v
        else:
            changes.setdefault("physical", {})[name] = v * factor  # type: ignore[index]
    return inputs.with_changes(**changes)


def _monomial(axes: tuple[np.ndarray, ...], tops: tuple[float, ...], g_top: float,
              g_half: tuple[float, ...], g_check: float) -> np.ndarray | None:
    """``g_top prod (x_i / top_i)**alpha_i`` on the grid of ``axes`` (``indexing="ij"``).

    ``alpha_i`` comes from halving ``x_i`` (``g_half[i]``); the law must reproduce
    ``g_check`` at ``x_i = top_i / 3``; None when it does not (or cannot) hold.
    """
    alphas = []
    for gh in g_half:
        if g_top == 0.0 or gh == 0.0 or (g_top > 0) != (gh > 0):
            return None
        alpha = math.log(g_top / gh) / math.log(2.0)
        alphas.append(round(2 * alpha) / 2 if abs(2 * alpha - round(2 * alpha)) < 1e-9
                      else alpha)
    if not math.isclose(g_top * 3.0 ** -sum(alphas), g_check, rel_tol=1e-10, abs_tol=0.0):
        return None
    grids = np.meshgrid(*axes, indexing="ij")
    out = np.full(grids[0].shape, g_top)
    for x, top, alpha in zip(grids, tops, alphas, strict=True):
        if float(alpha).is_integer():
            out = out * (x / top) ** int(alpha)
        elif np.any(x <= 0):
            return None
        else:
            out = out * (x / top) ** alpha
    return out


def input_plane_groups(inputs: Inputs, axes: tuple[Axis, ...],
                       values: tuple[np.ndarray, ...]) -> dict[str, np.ndarray]:
    """The groups that change over the grid of one or two input axes (physical or force).

    Returns ``group -> array`` of shape ``tuple(len(v) for v in values)`` (``indexing="ij"``);
    groups that depend on none of the axes are left out.  Exact: a monomial law fitted on
    probes at the axis ends where it reproduces :func:`base_parameters` at a check point, the
    exact map point by point otherwise.  Cached on everything it depends on.
    """
    setters = tuple(_input_setter(a) for a in axes)
    cols = _plane_map(setters, tuple(sorted(inputs.physical.items())), inputs.load,
                      float(inputs.force_pN), tuple(tuple(float(x) for x in v) for v in values))
    shape = tuple(len(v) for v in values)
    return {k: np.array(v).reshape(shape) for k, v in cols}


def physical_axis_groups(inputs: Inputs, name: str, si: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`input_plane_groups` for the single physical axis ``name`` at SI values ``si``."""
    axis = Axis(f"physical:{name}", "physical", name, name, float(np.min(si)),
                float(np.max(si)))
    return input_plane_groups(inputs, (axis,), (np.asarray(si, dtype=float),))


@functools.lru_cache(maxsize=64)
def _plane_map(setters: tuple[tuple[str, str, float], ...],
               physical: tuple[tuple[str, float], ...], load: str, force: float,
               values: tuple[tuple[float, ...], ...]
               ) -> tuple[tuple[str, tuple[float, ...]], ...]:
    inputs = Inputs(dict(physical), load, force)

    def groups(point: tuple[float, ...]) -> dict[str, float]:
        return base_parameters(_with(inputs, setters, point))[1].to_dict()

    axes = tuple(np.array(v) for v in values)
    tops = tuple(float(np.max(np.abs(a))) or 1.0 for a in axes)
    g_top = groups(tops)
    g_half = [groups(tuple(t / 2.0 if k == i else t for k, t in enumerate(tops)))
              for i in range(len(tops))]
    g_check = groups(tuple(t / 3.0 for t in tops))
    exact: list[dict[str, float]] | None = None
    out: list[tuple[str, tuple[float, ...]]] = []
    for key, top_value in g_top.items():
        probes = [top_value, *(g[key] for g in g_half), g_check[key]]
        if all(v == top_value for v in probes):
            continue
        fitted = _monomial(axes, tops, top_value, tuple(g[key] for g in g_half),
                           g_check[key])
        if fitted is None:
            grids = np.meshgrid(*axes, indexing="ij")
            points = list(zip(*(g.ravel() for g in grids), strict=True))
            exact = exact or [groups(tuple(float(x) for x in pt)) for pt in points]
            fitted = np.array([d[key] for d in exact])
        out.append((key, tuple(float(v) for v in np.ravel(fitted))))
    return tuple(out)


def _state_code(p: Dimensionless, load: str) -> int:
    Q_s = metamodel.threshold(p)
    return STATE_CODES[classify(p.Qmu, Q_s, p.Q_gc if load == GROWTH_CONE else p.Q)]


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
    >>> d.codes.shape, set(d.codes.ravel().tolist()) <= {-1, 0, 1, 2}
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
    # group values on the grid, indexed [i (x), j (y)]; doses per axis
    grid: dict[str, np.ndarray] = {}
    input_axes = [(a, v, k) for k, (a, v) in enumerate(((xa, xs), (ya, ys)))
                  if a.kind in ("physical", "force")]
    if input_axes:
        cols = input_plane_groups(inputs, tuple(a for a, _, _ in input_axes),
                                  tuple(v for _, v, _ in input_axes))
        for key, arr in cols.items():
            if len(input_axes) == 1:
                arr = arr[:, None] if input_axes[0][2] == 0 else arr[None, :]
            grid[key] = np.broadcast_to(arr, (n, n))
    for k, (a, v) in enumerate(((xa, xs), (ya, ys))):
        if a.kind == "group":
            grid[a.name] = np.broadcast_to(v[:, None] if k == 0 else v[None, :], (n, n))
    column = {v: i for i, v in enumerate(xs.tolist())}
    row = {v: j for j, v in enumerate(ys.tolist())}

    def point(xv: float, yv: float) -> dict[str, int] | None:
        i, j = column[xv], row[yv]
        doses = dict(inputs.doses)
        for a, v in ((xa, xv), (ya, yv)):
            if a.kind == "dose":
                doses[a.name] = v
        try:
            p = apply_treatments(base.replace(**{k: float(g[i, j]) for k, g in grid.items()}),
                                 [(d, v) for d, v in doses.items() if v != 0.0])
        except ParameterError:
            return None
        return {"state": code(p, inputs.load)}

    codes = phase_grid(point, (xa.key, xs), (ya.key, ys), {"state": (np.int8, INVALID)})
    return PhaseDiagram(xa, ya, xs, ys, codes["state"].values, x0, y0)
