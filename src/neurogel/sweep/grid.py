"""What a sweep covers: a product grid of parameter axes, or an explicit list of points.

A grid is a base :class:`~neurogel.parameters.Dimensionless` point and one :class:`Axis` per
swept group; every point is the base with the axis values substituted.  A :class:`Points`
list holds one value per swept group and per point instead (a single ``point`` dimension).
Both are frozen and validated on construction: every point they describe is a valid
``Dimensionless``, so a sweep never discovers invalid input half way through.

Both expose the small interface :class:`SweepGrid` that the engine and the store use:
``dims``, ``shape``, ``size``, ``coords()``, ``block(region)``, ``blocks(chunks)``,
``default_chunks(target)`` and ``to_dict()`` (the canonical description that the store
fingerprints), and ``params(index)``, the point that the per-point methods evaluate.

:func:`phase_grid` evaluates a function on the plane of two parameters into a labelled
xarray Dataset; every 2-D phase grid of the package comes from it.
"""

from __future__ import annotations

import csv
import itertools
import math
from abc import ABC, abstractmethod
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, ClassVar, Protocol

import numpy as np

from ..limits import check_memory, sweep_bytes
from ..parameters import Dimensionless, ParameterError

__all__ = ["Axis", "Grid", "PointList", "Points", "Region", "SweepGrid", "block_regions",
           "parse_axis", "phase_grid", "read_points"]

#: A block of a sweep: one ``(start, stop)`` pair per dimension.
Region = tuple[tuple[int, int], ...]

_SWEEPABLE = Dimensionless.names()


class SweepGrid(Protocol):
    """The interface of what a sweep covers, used by the engine and the store."""

    @property
    def dims(self) -> tuple[str, ...]:
        """Dimension names."""

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of points along each dimension."""

    @property
    def size(self) -> int:
        """Number of points."""

    def coords(self) -> dict[str, Any]:
        """xarray coordinates: ``name -> (dim, values[, attributes])``."""

    def block(self, region: Region) -> Any:
        """The sub-grid covering ``region``."""

    def blocks(self, chunks: tuple[int, ...]) -> Iterator[Region]:
        """Regions of the blocks of shape ``chunks``."""

    def default_chunks(self, target: int) -> tuple[int, ...]:
        """Block shape of about ``target`` points."""

    def to_dict(self) -> dict[str, Any]:
        """Canonical description, fingerprinted by the store."""


def _check_name(name: str) -> str:
    if name not in _SWEEPABLE:
        raise ParameterError(
            f"cannot sweep unknown parameter {name!r}; valid names are {list(_SWEEPABLE)}"
        )
    return name


@dataclass(frozen=True)
class Axis:
    """One swept parameter and its values.

    Parameters
    ----------
    name : str
        A field of :class:`~neurogel.parameters.Dimensionless` (``Q``, ``eps``, ...).
    values : tuple of float
        Distinct finite values, at least one.
    scale : {"linear", "log", "list"}
        How the values were made (kept for plotting and for the store's description).
    unit : str
        ``""`` for a dimensionless group; for a physical parameter of Table I
        (:data:`neurogel.table_i.TABLE_I`) its unit there, in which ``values`` are given (SI).

    Examples
    --------
    >>> parse_axis("eps=1e-3:10:5:log").values[-1]
    10.0
    >>> ax = parse_axis("sigma_mu=-10Pa:20Pa:4")
    >>> ax.physical, ax.unit, ax.values
    (True, 'Pa', (-10.0, 0.0, 10.0, 20.0))
    """

    name: str
    values: tuple[float, ...]
    scale: str = "list"
    unit: str = ""

    @property
    def physical(self) -> bool:
        """True for a physical parameter of Table I (values in its SI unit)."""
        return bool(self.unit)

    def __post_init__(self) -> None:
        if self.physical:
            _check_physical(self.name, self.unit)
        else:
            _check_name(self.name)
        if self.scale not in ("linear", "log", "list"):
            raise ParameterError(
                f"axis {self.name!r}: scale must be 'linear', 'log' or 'list', got {self.scale!r}"
            )
        vals = tuple(float(v) for v in self.values)
        if not vals:
            raise ParameterError(f"axis {self.name!r} needs at least one value")
        if not all(math.isfinite(v) for v in vals):
            raise ParameterError(f"axis {self.name!r} has non-finite values: {vals!r}")
        if len(set(vals)) != len(vals):
            raise ParameterError(f"axis {self.name!r} has repeated values")
        object.__setattr__(self, "values", vals)

    def __len__(self) -> int:
        return len(self.values)


def _check_physical(name: str, unit: str) -> None:
    from ..table_i import TABLE_I

    if name not in TABLE_I:
        raise ParameterError(f"cannot sweep unknown physical parameter {name!r}; valid names "
                             f"are {list(TABLE_I)}")
    if unit != TABLE_I[name].unit:
        raise ParameterError(f"axis {name!r}: values must be in {TABLE_I[name].unit}, "
                             f"got {unit!r}")


def _has_unit(text: str) -> bool:
    """True when a value of an axis is written with a unit (``10Pa``, ``1 kPa``)."""
    return any(c.isalpha() and c not in "eE" for c in text)


def _values(name: str, parts: list[str], physical: bool) -> list[float]:
    """The numbers of ``parts``; with ``physical``, each a quantity read by
    :func:`neurogel.units.parse_quantity` in the unit of Table I (a bare number refused)."""
    if not physical:
        return [float(v) for v in parts]
    from ..physical import to_si

    return [to_si(name, v.strip()) for v in parts]


def parse_axis(text: str) -> Axis:
    """Parse ``NAME=START:STOP:N``, ``NAME=START:STOP:N:log`` or ``NAME=V1,V2,...``.

    ``START:STOP:N`` gives ``N`` evenly spaced values including both ends; the ``log`` suffix
    spaces them evenly in ``log10`` (``START`` and ``STOP`` must then be positive).  Values
    written with a unit (``sigma_mu=-10Pa:20Pa:5``, ``E=1kPa:10kPa:5:log``) make an axis of a
    physical parameter of Table I, its values kept in the unit of Table I; bare numbers make
    an axis of a dimensionless group.  (``Q`` and ``w`` are both: ``Q=3Pa:15Pa:5`` is the tip
    stress, ``Q=0.01:0.05:5`` the group.)

    Raises
    ------
    ParameterError
        If the text does not follow one of the three forms, naming the offending part.

    Examples
    --------
    >>> parse_axis("Q=-0.02:0.06:5").values
    (-0.02, 0.0, 0.02, 0.04, 0.06)
    >>> parse_axis("w=0.1,0.2").values
    (0.1, 0.2)
    """
    if "=" not in text:
        raise ParameterError(
            f"grid {text!r} must read NAME=START:STOP:N[:log] or NAME=V1,V2,..."
        )
    name, spec = (s.strip() for s in text.split("=", 1))
    items = spec.split(",") if ":" not in spec else spec.split(":")[:2]
    physical = any(_has_unit(v) for v in items)
    unit = ""
    if physical:
        from ..table_i import TABLE_I

        _check_physical(name, TABLE_I[name].unit if name in TABLE_I else "")
        unit = TABLE_I[name].unit
    else:
        from ..table_i import TABLE_I

        if name in TABLE_I and name not in _SWEEPABLE:
            raise ParameterError(f"--grid {text!r}: {name} is a physical parameter; give its "
                                 f"values with their unit (Table I: {TABLE_I[name].unit}), "
                                 f"e.g. {name}=1{TABLE_I[name].unit}:2{TABLE_I[name].unit}:5")
        _check_name(name)
    if ":" not in spec:
        if any(not v.strip() for v in items):
            raise ParameterError(f"--grid {text!r}: an empty value in the list (two commas, or "
                                 "a comma at an end); give V1,V2,... with a number each")
        try:
            values = _values(name, items, physical)
        except ParameterError:
            raise
        except ValueError:
            raise ParameterError(f"grid {text!r}: values must be numbers") from None
        return Axis(name, tuple(values), "list", unit)
    parts = spec.split(":")
    if len(parts) not in (3, 4) or (len(parts) == 4 and parts[3] not in ("log", "lin")):
        raise ParameterError(f"grid {text!r} must read NAME=START:STOP:N or NAME=START:STOP:N:log")
    try:
        start, stop = _values(name, parts[:2], physical)
        n = int(parts[2])
    except ParameterError:
        raise
    except ValueError:
        raise ParameterError(f"grid {text!r}: START, STOP must be numbers and N an integer") \
            from None
    if n < 1:
        raise ParameterError(f"grid {text!r}: the number of values N must be >= 1, got {n}")
    check_memory(sweep_bytes(n), f"--grid {text}")
    if n > 1 and start == stop:
        raise ParameterError(f"grid {text!r}: START and STOP must differ when N > 1")
    if len(parts) == 4 and parts[3] == "log":
        if start <= 0 or stop <= 0:
            raise ParameterError(f"grid {text!r}: a log axis needs START > 0 and STOP > 0")
        vals = np.logspace(math.log10(start), math.log10(stop), n)
        vals[0], vals[-1] = start, stop
        return Axis(name, tuple(vals.tolist()), "log", unit)
    vals = np.linspace(start, stop, n)
    if not physical:
        vals = vals.round(15)
    return Axis(name, tuple(vals.tolist()), "linear", unit)


def _groups_set_by(physical_axes: Sequence[Axis]) -> dict[str, str]:
    """Each group moved by one of ``physical_axes`` (:func:`neurogel.table_i.depends_on`),
    with the first axis that moves it."""
    from ..table_i import depends_on

    out: dict[str, str] = {}
    for ax in physical_axes:
        for group in depends_on(ax.name):
            out.setdefault(group, ax.name)
    return out


def block_regions(shape: tuple[int, ...], chunks: tuple[int, ...]) -> Iterator[Region]:
    """Regions of the blocks of shape ``chunks`` covering ``shape``, in C order."""
    ranges = [[(s, min(s + c, n)) for s in range(0, n, c)] for n, c in zip(shape, chunks,
                                                                            strict=True)]
    yield from itertools.product(*ranges)


def _default_chunks(shape: tuple[int, ...], dims: tuple[str, ...], target: int) -> tuple[int, ...]:
    """Blocks of about ``target`` points holding whole runs of the load axis ``Q``.

    The stalling threshold depends on every group but ``Q``, so keeping a ``Q`` row in one
    block lets the evaluator compute it once per row.
    """
    target = max(int(target), 1)
    chunks = [1] * len(shape)
    order = list(range(len(shape)))[::-1]
    if "Q" in dims:
        q = dims.index("Q")
        order.remove(q)
        order.insert(0, q)
    size = 1
    for i in order:
        take = max(1, min(shape[i], target // size))
        chunks[i] = take
        size *= take
        if size >= target:
            break
    return tuple(chunks)


@dataclass(frozen=True)
class Grid:
    """The product grid ``base`` x ``axes[0]`` x ``axes[1]`` x ...

    Parameters
    ----------
    base : Dimensionless
        Values of the groups that are not swept.
    axes : tuple of Axis
        Swept groups or physical parameters, each at most once; the grid's dimensions in
        this order.  A point of physical axes is the physical set ``physical`` with those
        parameters changed, mapped to its groups by Eq. (15)
        (:func:`neurogel.table_i.dimensionless_groups`); group axes are then set on it.
    physical : dict of str to float, optional
        The physical set (SI magnitudes of Table I) the physical axes change; by default the
        one ``base`` stands for (:func:`neurogel.table_i.si_from_groups`).  Unused without
        physical axes.

    Examples
    --------
    >>> g = Grid(Dimensionless(), (parse_axis("Q=0:0.1:3"), parse_axis("eps=0.1,1")))
    >>> g.shape, g.size, g.params((2, 1)).Q, g.params((2, 1)).eps
    ((3, 2), 6, 0.1, 1.0)
    >>> g = Grid(Dimensionless(), (parse_axis("sigma_mu=-3Pa:9Pa:3"),))
    >>> [round(g.params((i,)).Qmu, 12) for i in range(3)]  # sigma_mu / E, E = 300 Pa
    [-0.01, 0.01, 0.03]
    """

    base: Dimensionless
    axes: tuple[Axis, ...]
    physical: dict[str, float] | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "axes", tuple(self.axes))
        if not self.axes:
            raise ParameterError("a grid needs at least one axis (--grid NAME=...)")
        names = [ax.name for ax in self.axes]
        if len(set(names)) != len(names):
            raise ParameterError(f"each parameter may be swept once; got axes {names}")
        physical_axes = [ax for ax in self.axes if ax.physical]
        if not physical_axes:
            object.__setattr__(self, "physical", None)
            for ax in self.axes:  # independent ranges: checking each value suffices
                for v in ax.values:
                    self.base.replace(**{ax.name: v})
            return
        from ..physical import PhysicalParameters
        from ..table_i import depends_on, si_from_groups

        if self.physical is None:
            object.__setattr__(self, "physical", si_from_groups(self.base.to_dict()))
        moved = _groups_set_by(physical_axes)
        for group in (a.name for a in self.axes if not a.physical and a.name in moved):
            mover = moved[group]
            raise ParameterError(
                f"--grid {group}=... and --grid {mover}=... both set the group {group!r} "
                f"({mover} moves {', '.join(depends_on(mover))}); sweep one of the two")
        for ax in physical_axes:
            for v in ax.values:  # the physical ranges and signs, each value alone
                PhysicalParameters.from_si({**self.physical, ax.name: v})
        for index in itertools.product(*(range(len(ax)) for ax in self.axes)):
            self.params(index)  # groups of physical points may leave their ranges together

    @property
    def dims(self) -> tuple[str, ...]:
        """Dimension names, one per axis."""
        return tuple(ax.name for ax in self.axes)

    def set_groups(self) -> dict[str, str]:
        """The groups the sweep sets, each with the axis that sets it (a group axis itself,
        or the physical axis that moves the group through Eq. (15))."""
        return {**_groups_set_by([ax for ax in self.axes if ax.physical]),
                **{ax.name: ax.name for ax in self.axes if not ax.physical}}

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of values along each axis."""
        return tuple(len(ax) for ax in self.axes)

    @property
    def size(self) -> int:
        """Number of points."""
        return math.prod(self.shape)

    def coords(self) -> dict[str, Any]:
        """xarray coordinates: one index coordinate per axis (a physical one in its unit),
        and each group a physical axis moves as ``<group>_dimensionless`` over the physical
        axes that move it: the sweep in both systems."""
        from ..cf import unit_spelling

        out: dict[str, Any] = {
            ax.name: (ax.name, np.array(ax.values),
                      {"scale": ax.scale, "units": unit_spelling(ax.unit) if ax.physical
                       else "1", "long_name": f"{'physical parameter' if ax.physical else 'group'}"
                       f" {ax.name}"})
            for ax in self.axes}
        physical_axes = [ax for ax in self.axes if ax.physical]
        if physical_axes:
            from ..table_i import depends_on, dimensionless_groups

            for group in dict.fromkeys(g for ax in physical_axes for g in depends_on(ax.name)):
                movers = [ax for ax in physical_axes if group in depends_on(ax.name)]
                values = np.empty(tuple(len(ax) for ax in movers))
                for index in itertools.product(*(range(len(ax)) for ax in movers)):
                    si = {**(self.physical or {}),
                          **{ax.name: ax.values[i] for ax, i in zip(movers, index, strict=True)}}
                    values[index] = dimensionless_groups(si)[group]
                out[f"{group}_dimensionless"] = (
                    tuple(ax.name for ax in movers), values,
                    {"units": "1", "long_name": f"group {group} (Eq. (15))"})
        return out

    def params(self, index: Sequence[int]) -> Dimensionless:
        """The point at the integer ``index`` (one entry per axis)."""
        chosen = [(ax, ax.values[i]) for ax, i in zip(self.axes, index, strict=True)]
        groups = {ax.name: v for ax, v in chosen if not ax.physical}
        if self.physical is None:
            return self.base.replace(**groups)
        from ..table_i import dimensionless_groups

        si = {**self.physical, **{ax.name: v for ax, v in chosen if ax.physical}}
        return Dimensionless(**dimensionless_groups(si)).replace(**groups)

    def block(self, region: Region) -> Grid:
        """The sub-grid covering ``region``."""
        axes = tuple(Axis(ax.name, ax.values[a:b], ax.scale, ax.unit)
                     for ax, (a, b) in zip(self.axes, region, strict=True))
        return Grid(self.base, axes, self.physical)

    def default_chunks(self, target: int) -> tuple[int, ...]:
        """Block shape of about ``target`` points, whole ``Q`` runs first."""
        return _default_chunks(self.shape, self.dims, target)

    def blocks(self, chunks: tuple[int, ...]) -> Iterator[Region]:
        """Regions of the blocks of shape ``chunks``, in C order."""
        return block_regions(self.shape, chunks)

    def to_dict(self) -> dict[str, Any]:
        """Canonical description (base groups and axis values) for fingerprints and attrs."""
        base = {k: v for k, v in self.base.to_dict().items() if k not in self.dims}
        out: dict[str, Any] = {"kind": "grid", "base": _finite(base),
                               "axes": [{"name": ax.name, "scale": ax.scale,
                                         "values": list(ax.values),
                                         **({"unit": ax.unit} if ax.physical else {})}
                                        for ax in self.axes]}
        if self.physical is not None:
            out["physical"] = _finite(dict(sorted(self.physical.items())))
        return out


class PointList(ABC):
    """A grid that lists its points along one dimension, in blocks of consecutive points.

    Subclasses (:class:`Points`, the uncertainty sample :class:`neurogel.uq.sample.Sample`)
    give ``shape`` and the rest of the grid interface; the dimension is named by
    :attr:`dimension`.
    """

    #: Name of the single dimension.
    dimension: ClassVar[str] = "point"

    @property
    @abstractmethod
    def shape(self) -> tuple[int, ...]:
        """``(number of points,)``."""

    @property
    def dims(self) -> tuple[str, ...]:
        """The single dimension."""
        return (self.dimension,)

    @property
    def size(self) -> int:
        """Number of points."""
        return self.shape[0]

    def default_chunks(self, target: int) -> tuple[int, ...]:
        """Blocks of ``target`` consecutive points."""
        return (max(1, min(int(target), self.size)),)

    def blocks(self, chunks: tuple[int, ...]) -> Iterator[Region]:
        """Regions of consecutive points."""
        return block_regions(self.shape, chunks)


@dataclass(frozen=True)
class Points(PointList):
    """An explicit list of points: ``columns[name][k]`` is group ``name`` at point ``k``.

    Parameters
    ----------
    base : Dimensionless
        Values of the groups not listed in ``columns``.
    columns : dict of str to tuple of float
        Equal-length columns of values, one per listed group.

    Examples
    --------
    >>> pts = Points(Dimensionless(), {"Q": (0.0, 0.05), "eps": (1e-3, 1.0)})
    >>> pts.shape, pts.params((1,)).eps
    ((2,), 1.0)
    """

    base: Dimensionless
    columns: dict[str, tuple[float, ...]]

    def __post_init__(self) -> None:
        cols = {_check_name(k): tuple(float(x) for x in v) for k, v in self.columns.items()}
        if not cols:
            raise ParameterError("a list of points needs at least one parameter column")
        lengths = {len(v) for v in cols.values()}
        if len(lengths) != 1 or 0 in lengths:
            raise ParameterError(f"point columns must be non-empty and of equal length, got "
                                 f"{ {k: len(v) for k, v in cols.items()} }")
        object.__setattr__(self, "columns", cols)
        for k in range(self.size):
            self.params((k,))

    @property
    def shape(self) -> tuple[int, ...]:
        """``(number of points,)``."""
        return (len(next(iter(self.columns.values()))),)

    def coords(self) -> dict[str, Any]:
        """Index coordinate ``point`` plus one coordinate per listed group along it."""
        out: dict[str, Any] = {"point": ("point", np.arange(self.size),
                                         {"units": "1", "long_name": "index of the point"})}
        out.update({k: ("point", np.array(v), {"units": "1", "long_name": f"group {k}"})
                    for k, v in self.columns.items()})
        return out

    def set_groups(self) -> dict[str, str]:
        """The groups the list sets, each with its column."""
        return {name: name for name in self.columns}

    def params(self, index: Sequence[int]) -> Dimensionless:
        """The point number ``index[0]``."""
        (k,) = index
        return self.base.replace(**{name: col[k] for name, col in self.columns.items()})

    def block(self, region: Region) -> Points:
        """The points in ``region``."""
        ((a, b),) = region
        return Points(self.base, {k: v[a:b] for k, v in self.columns.items()})

    def to_dict(self) -> dict[str, Any]:
        """Canonical description for fingerprints and attrs."""
        base = {k: v for k, v in self.base.to_dict().items() if k not in self.columns}
        return {"kind": "points", "base": _finite(base),
                "columns": {k: list(v) for k, v in sorted(self.columns.items())}}


def read_points(path: str | Path, base: Dimensionless) -> Points:
    """Read a CSV file whose header names parameters and whose rows are points.

    Raises
    ------
    ParameterError
        If the file is missing, is not CSV, has no rows, a row whose fields do not match the
        header, or a non-numeric value; the message names the file and the line.
    """
    path = Path(path)
    if not path.exists():
        raise ParameterError(f"points file {str(path)!r} does not exist")
    if not path.is_file():
        raise ParameterError(f"--points {str(path)!r} is not a file")
    where = f"--points {str(path)!r}"
    with path.open(newline="") as fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader, [])]
            repeated = sorted({h for h in header if header.count(h) > 1})
            if repeated:
                raise ParameterError(f"{where}: the header names {', '.join(repeated)} more "
                                     "than once; give each column once")
            rows = []
            for row in reader:
                if not row:  # a blank line
                    continue
                if len(row) != len(header):
                    raise ParameterError(f"{where}, line {reader.line_num}: {len(row)} fields "
                                         f"for the {len(header)} of the header {header}")
                try:
                    rows.append(tuple(float(v) for v in row))
                except ValueError:
                    raise ParameterError(f"{where}, line {reader.line_num}: a non-numeric "
                                         f"value in {row!r}"[:300]) from None
        except csv.Error as exc:  # e.g. a field beyond the csv module's limit
            raise ParameterError(f"{where}, line {reader.line_num}: not a CSV file of "
                                 f"numbers ({exc})") from None
        except UnicodeDecodeError as exc:
            raise ParameterError(f"{where} is not UTF-8 text ({exc})") from None
    if not rows:
        raise ParameterError(f"points file {str(path)!r} has no rows")
    return Points(base, {k: tuple(r[i] for r in rows) for i, k in enumerate(header)})


def _finite(d: dict[str, float]) -> dict[str, float | str]:
    return {k: (v if math.isfinite(v) else str(v)) for k, v in d.items()}


def phase_grid(
    evaluate: Callable[[float, float], Mapping[str, Any] | None],
    x: tuple[str, Sequence[float] | np.ndarray], y: tuple[str, Sequence[float] | np.ndarray],
    variables: Mapping[str, tuple[Any, Any]], attrs: Mapping[str, Any] | None = None,
) -> Any:
    """Values of ``evaluate`` on the plane of two parameters: the one routine of every 2-D
    phase grid (whole neurite, explorer, motor model, route comparison).

    Parameters
    ----------
    evaluate : callable
        ``evaluate(x_value, y_value)`` at one point of the plane: a mapping from variable
        names to values, or None where the point is not valid (its variables keep their
        fill values).  Called once per point, ``y`` rows outer and ``x`` inner.
    x, y : (name, values)
        The two axes: a name (recorded as the ``name`` attribute of the coordinate) and
        1-D values.
    variables : mapping
        ``name -> (dtype, fill value)`` of every variable ``evaluate`` returns.
    attrs : mapping, optional
        Attributes of the dataset.

    Returns
    -------
    xarray.Dataset
        The variables over dims ``(y, x)``, with coordinates ``x`` and ``y``.

    Raises
    ------
    ParameterError
        If the values of an axis are not a non-empty 1-D sequence.

    Examples
    --------
    >>> ds = phase_grid(lambda a, b: {"sum": a + b} if a != b else None,
    ...                 ("a", [1.0, 2.0]), ("b", [1.0, 10.0]), {"sum": ("f8", np.nan)})
    >>> ds["sum"].values.tolist(), ds.x.attrs["name"]
    ([[nan, 3.0], [11.0, 12.0]], 'a')
    """
    import xarray as xr

    (x_name, x_values), (y_name, y_values) = x, y
    xv, yv = np.asarray(x_values, dtype=float), np.asarray(y_values, dtype=float)
    if xv.ndim != 1 or yv.ndim != 1 or xv.size == 0 or yv.size == 0:
        raise ParameterError(f"the values of the grid axes {x_name!r} and {y_name!r} must be "
                             f"non-empty 1-D sequences, got shapes {xv.shape} and {yv.shape}")
    shape = (yv.size, xv.size)
    data = {name: np.full(shape, fill, dtype=dtype) for name, (dtype, fill) in variables.items()}
    for i, y_value in enumerate(yv.tolist()):
        for j, x_value in enumerate(xv.tolist()):
            values = evaluate(x_value, y_value)
            if values is None:
                continue
            for name, value in values.items():
                data[name][i, j] = value
    dims = ("y", "x")
    return xr.Dataset({name: (dims, values) for name, values in data.items()},
                      coords={"x": ("x", xv, {"name": x_name}), "y": ("y", yv, {"name": y_name})},
                      attrs=dict(attrs or {}))
