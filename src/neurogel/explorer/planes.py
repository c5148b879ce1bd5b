"""The whole-neurite phase diagram in a chosen plane (Figs. 6-8 of the paper).

An axis is a physical parameter of Table I, a dimensionless group of Eq. non_dim, the towing
force or a drug dose.  Each grid point is the current inputs with the two axis values
changed, and its colour is the state (Sec. IV.A: collapse, static, motile) by the inputs'
route, computed as :func:`neurogel.explorer.model.evaluate` does: axis values are
*untreated* values, the drug treatments act on top of them.

The full model's diagram is continued along its rows (:class:`RowStates`): the whole neurite
by a :class:`~neurogel.neurite.plane_rows.PlaneRow` path in the x coordinate, the towed
axoplasm by the full route's threshold (started from the row's last one) and the row's
static and wave branches followed in x (:attr:`neurogel.routes.Route.continuation`); the
states are those of each point solved alone, at a fraction of the cost.  :func:`phase_rows`
fills a diagram row by row, so that a page can draw the rows as they come.

A physical (or force) axis changes the groups through Eq. non_dim, whose groups are monomials
of the physical parameters and of the force.  To stay within the response time, the map of
the one or two such axes is measured with :func:`~neurogel.explorer.model.base_parameters` on
probes at the axis ends and each group fitted by ``c x**alpha y**beta``; the law is checked
at a further probe and replaced by the exact map, point by point, when it does not hold.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..analytic.neurite import NeuriteState
from ..parameters import Dimensionless, ParameterError
from ..physical import TABLE_I
from ..results import STATE_CODES, State
from ..routes import Threshold, get_route
from ..sweep.methods import threshold_key
from ..treatments import DRUGS, apply_treatments
from .controls import FORCE_CONTROL, GROWTH_CONE, PHYSICAL_CONTROLS, TIP_FORCE
from .model import ROUTES, Inputs, base_parameters, state_of, towed_state

__all__ = ["Axis", "PhaseDiagram", "RowStates", "INVALID", "PENDING", "THRESHOLDS_KEPT",
           "available_axes", "axis_by_key", "phase_diagram", "phase_rows",
           "input_plane_groups", "physical_axis_groups"]

#: Code of a point whose inputs are invalid in :attr:`PhaseDiagram.codes`; the states have
#: their codes of :data:`neurogel.results.STATE_CODES`.
INVALID = -1

#: Code of a point not computed yet (a diagram that :func:`phase_rows` is filling).
PENDING = -2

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
    :data:`neurogel.results.STATE_CODES`, :data:`INVALID` where the inputs are invalid,
    :data:`PENDING` where not computed yet) by the route ``route``.

    ``x0, y0`` is the current point (untreated values); it is a grid point.
    """

    x_axis: Axis
    y_axis: Axis
    x: np.ndarray
    y: np.ndarray
    codes: np.ndarray
    x0: float
    y0: float
    route: str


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


#: Thresholds of distinct axoplasms that a :class:`RowStates` of the towed axoplasm keeps
#: (a few planes' worth: a change of the tip force alone then solves no threshold again).
THRESHOLDS_KEPT = 4096


@dataclass
class RowStates:
    """The states of the points of a plane by ``route``, given row by row in x order.

    By a route with a continuation (the full model) each point starts from the solutions of
    the points before it in its row, whose coordinate is the point's x coordinate: the whole
    neurite (``load`` the growth cone) along a
    :class:`~neurogel.neurite.plane_rows.PlaneRow` path, the towed axoplasm (``load`` the
    tip force) by one threshold per distinct axoplasm (started from the last threshold of
    the row) and the row's static and wave branches
    (:attr:`neurogel.routes.Route.continuation`).  The thresholds are kept from diagram to
    diagram when the same object serves them (:data:`THRESHOLDS_KEPT`).  Other routes solve
    each point alone (:func:`~neurogel.explorer.model.state_of`).  Either way a point has
    the state it has solved alone.
    """

    route: str
    load: str
    _path: Any = field(default=None, init=False, repr=False)
    _shared: dict[tuple[float, ...], Any] = field(default_factory=dict, init=False,
                                                  repr=False)
    _thresholds: dict[tuple[float, ...], Threshold] = field(default_factory=dict, init=False,
                                                            repr=False)
    _row: Any = field(default=None, init=False, repr=False)
    _last_Q_s: float | None = field(default=None, init=False, repr=False)

    def __post_init__(self) -> None:
        if self.route not in ROUTES:
            raise ParameterError(f"route given an invalid value: {self.route!r}; valid routes "
                                 f"are {list(ROUTES)}")
        self._continued = get_route(self.route).continuation is not None
        if self._continued and self.load == GROWTH_CONE:
            from ..neurite.plane_rows import PlaneRow

            self._path = PlaneRow(None)

    def new_row(self) -> None:
        """The next point starts a row: nothing is continued into it from the row before."""
        if self._path is not None:
            self._path.restart()
        self._row = None
        self._last_Q_s = None

    def state(self, p: Dimensionless, at: float) -> NeuriteState:
        """The state at ``p``, the point of its row at the coordinate ``at``; a solver that
        raises gives a ``failed`` state (and the row restarts)."""
        try:
            if not self._continued:
                return state_of(p, self.load, self.route)
            if self._path is not None:
                return self._path.solve(p, self._shared, at=at).state  # type: ignore[no-any-return]
            return self._towed_state(p, at)
        except Exception as exc:  # a solver bug must not take the diagram down: record it
            self._thresholds.clear()
            self.new_row()
            nan = math.nan
            return NeuriteState(State.FAILED, nan, nan, p.Qmu, nan, p.Q_gc, p.Q, self.route,
                                f"solver raised {type(exc).__name__}: {exc}")

    def _towed_state(self, p: Dimensionless, at: float) -> NeuriteState:
        route = get_route(self.route, "point")
        key = threshold_key(p)
        if key in self._thresholds:  # the most recently used are kept
            self._thresholds[key] = self._thresholds.pop(key)
        else:
            self._thresholds[key] = route.threshold(p, guess=self._last_Q_s)  # type: ignore[misc]
            while len(self._thresholds) > THRESHOLDS_KEPT:
                del self._thresholds[next(iter(self._thresholds))]
        th = self._thresholds[key]
        self._last_Q_s = th.Q_s if th.status.success else None
        if self._row is None:
            self._row = route.continuation()  # type: ignore[misc]
        return towed_state(p, self.route, th, _AlongRow(self._row, at))


@dataclass(frozen=True)
class _AlongRow:
    """A row's continuation state (:class:`~neurogel.sweep.continuation.RowContinuation`)
    seen by the route's point evaluator at one point: its branches followed in the row's
    coordinate ``at`` (the load's, on a row of forces) instead of in ``Q``."""

    branches: Any
    at: float

    def classify(self, p: Dimensionless, Q_s: float) -> Any:
        return self.branches.classify(p, Q_s, self.at)


def phase_rows(inputs: Inputs, x_key: str, y_key: str, view: str, n: int = 30,
               stop: Callable[[], bool] | None = None, states: RowStates | None = None
               ) -> tuple[PhaseDiagram, Iterator[int]]:
    """An ``n`` x ``n`` diagram of the plane (``x_key``, ``y_key``) by ``inputs.route``,
    every code :data:`PENDING`, and the iterator that fills its rows in order.

    Each step of the iterator computes one row of ``codes`` in place (continued along the
    row, :class:`RowStates`) and yields the number of rows filled; a consumer that stops
    iterating stops the work, and ``stop()``, asked before each point, ends it within a
    point (another thread's way: the page's newer change).  ``states`` is the
    :class:`RowStates` of an earlier diagram by the same route and load, to keep what it
    solved (a fresh one by default; one of another route or load is not used).

    Raises
    ------
    ParameterError
        At once, before any work: for invalid inputs, an unknown axis, or the same axis
        twice.

    Examples
    --------
    >>> d, rows = phase_rows(Inputs(route="metamodel"), "group:Qmu", "group:Qc",
    ...                      "dimensionless", n=4)
    >>> int((d.codes == PENDING).sum()), next(rows), int((d.codes == PENDING).sum())
    (16, 1, 12)
    """
    if n < 2:
        raise ParameterError(f"grid size n must be >= 2, got {n!r}")
    xa, ya = axis_by_key(x_key, view, inputs.load), axis_by_key(y_key, view, inputs.load)
    if xa.key == ya.key:
        raise ParameterError(f"the two axes of the plane must differ, both are {xa.key!r}")
    _, base = base_parameters(inputs)
    inputs.treatments()  # validate doses before any work
    if states is None or (states.route, states.load) != (inputs.route, inputs.load):
        states = RowStates(inputs.route, inputs.load)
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
    # the coordinate of a point along its row: x, or its logarithm on a log axis
    at = np.log(xs) if xa.log and xs[0] > 0 else xs

    def point(i: int, j: int) -> Dimensionless | None:
        doses = dict(inputs.doses)
        for a, v in ((xa, xs[i]), (ya, ys[j])):
            if a.kind == "dose":
                doses[a.name] = float(v)
        try:
            return apply_treatments(
                base.replace(**{k: float(g[i, j]) for k, g in grid.items()}),
                [(d, v) for d, v in doses.items() if v != 0.0])
        except ParameterError:
            return None

    d = PhaseDiagram(xa, ya, xs, ys, np.full((n, n), PENDING, dtype=np.int8), x0, y0,
                     inputs.route)

    def fill() -> Iterator[int]:
        for j in range(n):
            states.new_row()
            for i in range(n):
                if stop is not None and stop():
                    return
                p = point(i, j)
                d.codes[j, i] = INVALID if p is None else \
                    STATE_CODES[states.state(p, float(at[i])).state]
            yield j + 1

    return d, fill()


def phase_diagram(inputs: Inputs, x_key: str, y_key: str, view: str, n: int = 30
                  ) -> PhaseDiagram:
    """States on an ``n`` x ``n`` grid of the plane (``x_key``, ``y_key``) by
    ``inputs.route``: :func:`phase_rows` run to the end.

    Raises
    ------
    ParameterError
        For invalid inputs, an unknown axis, or the same axis twice.

    Examples
    --------
    >>> d = phase_diagram(Inputs(), "group:Qmu", "group:Qc", "dimensionless", n=5)
    >>> d.codes.shape, d.route, set(d.codes.ravel().tolist()) <= {-1, 0, 1, 2, 4}
    ((5, 5), 'full', True)
    """
    d, rows = phase_rows(inputs, x_key, y_key, view, n)
    for _ in rows:
        pass
    return d
