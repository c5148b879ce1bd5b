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

    Examples
    --------
    >>> parse_axis("eps=1e-3:10:5:log").values[-1]
    10.0
    """

    name: str
    values: tuple[float, ...]
    scale: str = "list"

    def __post_init__(self) -> None:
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


def parse_axis(text: str) -> Axis:
    """Parse ``NAME=START:STOP:N``, ``NAME=START:STOP:N:log`` or ``NAME=V1,V2,...``.

    ``START:STOP:N`` gives ``N`` evenly spaced values including both ends; the ``log`` suffix
    spaces them evenly in ``log10`` (``START`` and ``STOP`` must then be positive).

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
    _check_name(name)
    if ":" not in spec:
        items = spec.split(",")
        if any(not v.strip() for v in items):
            raise ParameterError(f"--grid {text!r}: an empty value in the list (two commas, or "
                                 "a comma at an end); give V1,V2,... with a number each")
        try:
            values = [float(v) for v in items]
        except ValueError:
            raise ParameterError(f"grid {text!r}: values must be numbers") from None
        return Axis(name, tuple(values), "list")
    parts = spec.split(":")
    if len(parts) not in (3, 4) or (len(parts) == 4 and parts[3] not in ("log", "lin")):
        raise ParameterError(f"grid {text!r} must read NAME=START:STOP:N or NAME=START:STOP:N:log")
    try:
        start, stop = float(parts[0]), float(parts[1])
        n = int(parts[2])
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
        return Axis(name, tuple(vals.tolist()), "log")
    return Axis(name, tuple(np.linspace(start, stop, n).round(15).tolist()), "linear")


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
        Swept groups, each at most once; the grid's dimensions in this order.

    Examples
    --------
    >>> g = Grid(Dimensionless(), (parse_axis("Q=0:0.1:3"), parse_axis("eps=0.1,1")))
    >>> g.shape, g.size, g.params((2, 1)).Q, g.params((2, 1)).eps
    ((3, 2), 6, 0.1, 1.0)
    """

    base: Dimensionless
    axes: tuple[Axis, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "axes", tuple(self.axes))
        if not self.axes:
            raise ParameterError("a grid needs at least one axis (--grid NAME=...)")
        names = [ax.name for ax in self.axes]
        if len(set(names)) != len(names):
            raise ParameterError(f"each parameter may be swept once; got axes {names}")
        for ax in self.axes:  # the groups have independent ranges: checking each value suffices
            for v in ax.values:
                self.base.replace(**{ax.name: v})

    @property
    def dims(self) -> tuple[str, ...]:
        """Dimension names, one per axis."""
        return tuple(ax.name for ax in self.axes)

    @property
    def shape(self) -> tuple[int, ...]:
        """Number of values along each axis."""
        return tuple(len(ax) for ax in self.axes)

    @property
    def size(self) -> int:
        """Number of points."""
        return math.prod(self.shape)

    def coords(self) -> dict[str, Any]:
        """xarray coordinates: one index coordinate per axis."""
        return {ax.name: (ax.name, np.array(ax.values),
                          {"scale": ax.scale, "units": "1", "long_name": f"group {ax.name}"})
                for ax in self.axes}

    def params(self, index: Sequence[int]) -> Dimensionless:
        """The point at the integer ``index`` (one entry per axis)."""
        return self.base.replace(**{ax.name: ax.values[i] for ax, i in zip(self.axes, index,
                                                                              strict=True)})

    def block(self, region: Region) -> Grid:
        """The sub-grid covering ``region``."""
        axes = tuple(Axis(ax.name, ax.values[a:b], ax.scale)
                     for ax, (a, b) in zip(self.axes, region, strict=True))
        return Grid(self.base, axes)

    def default_chunks(self, target: int) -> tuple[int, ...]:
        """Block shape of about ``target`` points, whole ``Q`` runs first."""
        return _default_chunks(self.shape, self.dims, target)

    def blocks(self, chunks: tuple[int, ...]) -> Iterator[Region]:
        """Regions of the blocks of shape ``chunks``, in C order."""
        return block_regions(self.shape, chunks)

    def to_dict(self) -> dict[str, Any]:
        """Canonical description (base groups and axis values) for fingerprints and attrs."""
        base = {k: v for k, v in self.base.to_dict().items() if k not in self.dims}
        return {"kind": "grid", "base": _finite(base),
                "axes": [{"name": ax.name, "scale": ax.scale, "values": list(ax.values)}
                         for ax in self.axes]}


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
        If the file is missing, has no rows, or holds a non-numeric value.
    """
    path = Path(path)
    if not path.exists():
        raise ParameterError(f"points file {str(path)!r} does not exist")
    if not path.is_file():
        raise ParameterError(f"--points {str(path)!r} is not a file")
    with path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        header = [h.strip() for h in reader.fieldnames or []]
        repeated = sorted({h for h in header if header.count(h) > 1})
        if repeated:
            raise ParameterError(f"--points {str(path)!r}: the header names "
                                 f"{', '.join(repeated)} more than once; give each column once")
        rows = list(reader)
    if not rows:
        raise ParameterError(f"points file {str(path)!r} has no rows")
    try:
        cols = {k.strip(): tuple(float(r[k]) for r in rows) for k in rows[0]}
    except (TypeError, ValueError):
        raise ParameterError(f"points file {str(path)!r} holds a non-numeric value") from None
    return Points(base, cols)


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
