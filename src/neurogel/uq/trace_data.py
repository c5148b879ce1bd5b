"""Measured length traces and the CSV files labs keep them in: long or wide, units in the header.

Two layouts are read; lines starting with ``#`` are comments, the first other line is the
header; cells are separated by commas (by tabs or semicolons when the header has no comma).

Long (a ``trace`` column; one row per measurement)::

    trace,condition,time_h,length_um,sigma_um
    control_1,control,0.0,2.71,0.05
    blebbistatin_1,blebbistatin,0.0,2.70,0.05

``condition`` (optional) names the protocol the trace runs under (default: from the trace's
name, by the rule of wide columns below); ``sigma`` (optional) is the standard deviation of
each length.  Without it every length shares one unknown standard deviation, estimated from
the residuals.

Wide (no ``trace`` column; one time column, one column per neurite)::

    time_min,control_1,control_2,blebbistatin_1
    0,2.71,3.02,2.70
    30,2.74,,2.77
    60,2.80,NaN,2.91

A neurite column is named ``<condition>_<n>`` (a trailing ``_`` and integer number the
neurite), ``<condition>/<neurite>``, or just ``<condition>`` (one neurite); a ``conditions``
mapping (column -> condition) names the condition of any other column.  Each neurite is its
own trace, and the traces of one condition share its protocol.

Units: a column states its unit after an underscore (``time_min``, ``time_h``, ``time_s``,
``length_um``) or in brackets (``t [min]``, ``time (h)``, ``control_1 [um]``); a time column
(``time`` or ``t``) without one takes ``time_unit``, and is refused when there is none; lengths
without one take ``length_unit`` (default um).  Times are converted to h and lengths to um.

Empty cells, ``NaN`` and ``NA`` are gaps: they are skipped and counted (:attr:`Trace.skipped`).
A bad file (no time column, a duplicate column, a cell that is not a number, a trace with
fewer than two points...) is refused with a :class:`~neurogel.parameters.ParameterError`
naming the file, the line and the column.
"""

from __future__ import annotations

import csv
import math
import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..neurite.protocols import magnitude
from ..parameters import ParameterError

__all__ = ["Trace", "read_traces", "split_header", "condition_of"]

#: Cell texts read as a gap (case-insensitive), besides an empty cell.
GAPS = ("nan", "na", "n/a")
_UNIT = re.compile(r"^(?P<base>.*?)\s*[\[(](?P<unit>[^\])]+)[\])]\s*$")
_NEURITE = re.compile(r"^(?P<condition>.+)_(?P<n>\d+)$")
_TIME = ("time", "t")
_LONG = ("trace", "condition", "length", "sigma")


@dataclass(frozen=True)
class Trace:
    """One measured length trace: times (h), lengths (um) and optional sigmas (um).

    ``condition`` names the protocol the trace runs under (default: its name); ``skipped``
    counts the gaps (empty or NaN cells) left out of it when it was read.
    """

    name: str
    time_h: np.ndarray
    length_um: np.ndarray
    sigma_um: np.ndarray | None = None
    condition: str = ""
    skipped: int = 0

    def __post_init__(self) -> None:
        t = np.asarray(self.time_h, dtype=float)
        y = np.asarray(self.length_um, dtype=float)
        if t.ndim != 1 or t.shape != y.shape:
            raise ParameterError(f"trace {self.name!r}: times and lengths must be 1-d arrays "
                                 "of one size")
        if t.size < 2:
            raise ParameterError(f"trace {self.name!r} has {t.size} point(s); a trace needs "
                                 "at least 2")
        if not (np.all(np.isfinite(t)) and np.all(t >= 0.0) and np.all(np.isfinite(y))
                and np.all(y >= 0.0)):
            raise ParameterError(f"trace {self.name!r}: times must be >= 0 h and lengths "
                                 ">= 0 um, all finite")
        if np.unique(t).size != t.size:
            raise ParameterError(f"trace {self.name!r}: a time appears twice")
        order = np.argsort(t)
        object.__setattr__(self, "time_h", t[order])
        object.__setattr__(self, "length_um", y[order])
        object.__setattr__(self, "condition", self.condition or self.name)
        if self.sigma_um is not None:
            s = np.asarray(self.sigma_um, dtype=float)
            if s.shape != t.shape or not (np.all(np.isfinite(s)) and np.all(s > 0.0)):
                raise ParameterError(f"trace {self.name!r}: sigma_um must be > 0 um for "
                                     "every row")
            object.__setattr__(self, "sigma_um", s[order])


def split_header(name: str) -> tuple[str, str | None]:
    """A header cell's name and unit: ``'t [min]'`` or ``'time (min)'`` -> ``('t', 'min')``,
    ``'time_min'`` -> ``('time', 'min')`` (an underscore unit only after ``time``, ``t``,
    ``length`` or ``sigma``), anything else -> ``(name, None)``.

    Examples
    --------
    >>> split_header("t [min]"), split_header("length_um"), split_header("control_1")
    (('t', 'min'), ('length', 'um'), ('control_1', None))
    """
    name = name.strip()
    bracket = _UNIT.match(name)
    if bracket:
        return bracket["base"].strip(), bracket["unit"].strip()
    base, sep, unit = name.partition("_")
    if sep and unit and base.lower() in _TIME + _LONG[2:]:
        return base, unit
    return name, None


def condition_of(column: str, conditions: Mapping[str, str] | None = None) -> str:
    """The condition of a wide file's neurite column (module docstring).

    Examples
    --------
    >>> condition_of("control_2"), condition_of("bleb/cell A"), condition_of("control")
    ('control', 'bleb', 'control')
    """
    if conditions and column in conditions:
        return conditions[column]
    if "/" in column:
        return column.split("/", 1)[0].strip()
    match = _NEURITE.match(column)
    return match["condition"] if match else column


@dataclass(frozen=True)
class _Column:
    """One header cell: its index (0-based), name without unit, unit (or None)."""

    index: int
    name: str
    unit: str | None


class _Source:
    """The lines of one file, their numbers, and errors that name the file."""

    def __init__(self, path: Path) -> None:
        self.path = path
        try:
            text = path.read_text(encoding="utf-8-sig")  # spreadsheets often write a BOM
        except UnicodeDecodeError as exc:
            raise self.error(None, f"not UTF-8 text ({exc})") from None
        self.lines = [(k, line) for k, line in enumerate(text.splitlines(), 1)
                      if line.strip() and not line.lstrip().startswith("#")]
        if not self.lines:
            raise self.error(None, "has no header line")
        header = self.lines[0][1]
        self.delimiter = next((d for d in (",", "\t", ";") if d in header), ",")

    def error(self, line: int | None, message: str, column: _Column | None = None
              ) -> ParameterError:
        where = "" if line is None else f", line {line}"
        if column is not None:
            where += f", column {column.index + 1} ({column.name!r})"
        return ParameterError(f"trace file {str(self.path)!r}{where}: {message}")

    def rows(self) -> Iterator[tuple[int, list[str]]]:
        """``(line number, cells)`` of the header and every data line."""
        for k, line in self.lines:
            try:
                cells = next(csv.reader([line], delimiter=self.delimiter))
            except csv.Error as exc:  # e.g. a field beyond the csv module's limit
                raise self.error(k, f"not a CSV line ({exc})") from None
            yield k, [c.strip() for c in cells]


def _header(src: _Source, cells: list[str], line: int) -> list[_Column]:
    columns = [_Column(i, *split_header(c)) for i, c in enumerate(cells)]
    seen: dict[str, _Column] = {}
    for col in columns:
        if not col.name:
            raise src.error(line, "the header has an empty column name", col)
        if col.name in seen:
            raise src.error(line, f"duplicate column: {col.name!r} is also column "
                            f"{seen[col.name].index + 1}", col)
        seen[col.name] = col
    return columns


def _factor(src: _Source, col: _Column, unit: str | None, dimension: str, flag: str) -> float:
    """Factor from the column's unit (header, else ``unit``) to ``dimension`` (h or um)."""
    kind = "time" if dimension == "h" else "length"

    def factor(text: str) -> float:
        try:
            return magnitude("unit", f"1 {text}", dimension)
        except ParameterError:
            raise src.error(None, f"{text!r} is not a unit of {kind}", col) from None

    if col.unit is None and unit is None:
        raise src.error(None, f"the {kind} column states no unit: name it e.g. "
                        f"'{col.name}_min' or '{col.name} [h]', or give {flag} (s, min, h)",
                        col)
    if col.unit is not None and unit is not None and factor(col.unit) != factor(unit):
        raise src.error(None, f"the header states {col.unit!r} but {flag} {unit!r}", col)
    return factor(col.unit or unit)  # type: ignore[arg-type]


def _number(src: _Source, text: str, line: int, col: _Column) -> float:
    """The cell's value; NaN for a gap."""
    if not text or text.lower() in GAPS:
        return math.nan
    try:
        value = float(text)
    except ValueError:
        raise src.error(line, f"{text!r} is not a number", col) from None
    if not math.isfinite(value):
        raise src.error(line, f"{text!r} is not a finite number", col)
    return value


def _trace(src: _Source, name: str, points: list[tuple[int, float, float, float]],
           skipped: int, condition: str, has_sigma: bool, where: str) -> Trace:
    if len(points) < 2:
        raise src.error(None, f"trace {name!r} ({where}) has {len(points)} point(s) after "
                        f"{skipped} gap(s); a trace needs at least 2")
    first: dict[float, int] = {}
    for line, t, *_ in points:
        if first.setdefault(t, line) != line:
            raise src.error(line, f"trace {name!r} ({where}): the time of line "
                            f"{first[t]} appears again")
    lines = [p[0] for p in points]
    arr = np.array([p[1:] for p in points])
    try:
        return Trace(name, arr[:, 0], arr[:, 1], arr[:, 2] if has_sigma else None,
                     condition=condition, skipped=skipped)
    except ParameterError as exc:
        raise src.error(None, f"{exc} ({where}, lines {lines[0]} to {lines[-1]})") from None


def _wide(src: _Source, columns: list[_Column], rows: list[tuple[int, list[str]]],
          tfac: float, lfac: float, time: _Column,
          conditions: Mapping[str, str] | None) -> dict[str, Trace]:
    neurites = [c for c in columns if c is not time]
    if not neurites:
        raise src.error(None, "has a time column but no neurite column")
    for c in neurites:
        if c.name.lower() in _LONG:
            raise src.error(None, f"a {c.name!r} column belongs to a long file, which also "
                            "has a 'trace' column; in a wide file every other column is a "
                            "neurite", c)
    points: dict[int, list[tuple[int, float, float, float]]] = {c.index: [] for c in neurites}
    skipped = dict.fromkeys(points, 0)
    for line, cells in rows:
        if len(cells) > len(columns):
            raise src.error(line, f"has {len(cells)} cells for {len(columns)} columns")
        cells = cells + [""] * (len(columns) - len(cells))
        t = _number(src, cells[time.index], line, time)
        values = [_number(src, cells[c.index], line, c) for c in neurites]
        if math.isnan(t):
            if all(math.isnan(v) for v in values):
                continue      # a line of empty cells
            raise src.error(line, "the time is empty", time)
        for c, v in zip(neurites, values, strict=True):
            if math.isnan(v):
                skipped[c.index] += 1
            else:
                points[c.index].append((line, t * tfac, v * lfac, 1.0))
    out = {}
    for c in neurites:
        out[c.name] = _trace(src, c.name, points[c.index], skipped[c.index],
                             condition_of(c.name, conditions), False, f"column {c.index + 1}")
    return out


def _long(src: _Source, columns: list[_Column], rows: list[tuple[int, list[str]]],
          tfac: float, lfac: float, time: _Column,
          conditions: Mapping[str, str] | None) -> dict[str, Trace]:
    by = {c.name.lower(): c for c in columns if c is not time}
    unknown = [c.name for c in by.values() if c.name.lower() not in _LONG]
    if unknown or "length" not in by:
        raise src.error(None, f"a long file (it has a 'trace' column) needs the columns "
                        f"trace, a time column and length (and optionally condition and "
                        f"sigma); its header is {[c.name for c in columns]}")
    trace, length, sigma = by["trace"], by["length"], by.get("sigma")
    condition = by.get("condition")
    if condition is not None and conditions:
        raise src.error(None, "the file names its conditions in a 'condition' column: a "
                        "mapping of conditions is not used with it", condition)
    points: dict[str, list[tuple[int, float, float, float]]] = {}
    skipped: dict[str, int] = {}
    conds: dict[str, tuple[int, str]] = {}
    for line, cells in rows:
        if len(cells) > len(columns):
            raise src.error(line, f"has {len(cells)} cells for {len(columns)} columns")
        cells = cells + [""] * (len(columns) - len(cells))
        name = cells[trace.index]
        if not name:
            raise src.error(line, "the trace name is empty", trace)
        cond = (cells[condition.index] if condition is not None
                else condition_of(name, conditions))
        if not cond:
            raise src.error(line, "the condition is empty", condition)
        first = conds.setdefault(name, (line, cond))
        if first[1] != cond:
            raise src.error(line, f"trace {name!r} has condition {cond!r} here and "
                            f"{first[1]!r} on line {first[0]}", condition)
        points.setdefault(name, [])
        skipped.setdefault(name, 0)
        y = _number(src, cells[length.index], line, length)
        s = 1.0 if sigma is None else _number(src, cells[sigma.index], line, sigma)
        if math.isnan(y):
            skipped[name] += 1
            continue
        t = _number(src, cells[time.index], line, time)
        if math.isnan(t):
            raise src.error(line, "the time is empty", time)
        if math.isnan(s):
            raise src.error(line, "the sigma is empty (give every length a sigma, or drop the "
                            "column)", sigma)
        points[name].append((line, t * tfac, y * lfac, s * lfac))
    return {name: _trace(src, name, points[name], skipped[name], conds[name][1],
                         sigma is not None, f"first on line {conds[name][0]}")
            for name in points}


def read_traces(path: str | Path, *, time_unit: str | None = None,
                length_unit: str | None = None,
                conditions: Mapping[str, str] | None = None) -> dict[str, Trace]:
    """Read a CSV of traces in long or wide layout (module docstring).

    Parameters
    ----------
    path : path
        The CSV file (``.xlsx`` is refused: save the sheet as CSV).
    time_unit, length_unit : str, optional
        Units of a time column (s, min, h, ...) and of length columns whose header states
        none (lengths default to um); a header that states another unit is refused.
    conditions : mapping of str to str, optional
        Condition of wide columns whose names do not follow ``<condition>_<n>``.

    Returns
    -------
    dict of str to Trace
        By trace name, in the order of the file; times in h, lengths in um, each with its
        condition and its count of skipped gaps.
    """
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"trace file {str(path)!r} does not exist")
    if path.suffix.lower() in (".xlsx", ".xls", ".ods"):
        raise ParameterError(f"trace file {str(path)!r}: spreadsheets are not read; save the "
                             "sheet as CSV (one time column, one column per neurite)")
    src = _Source(path)
    (hline, cells), *rows = src.rows()
    columns = _header(src, cells, hline)
    times = [c for c in columns if c.name.lower() in _TIME]
    if not times:
        raise src.error(hline, f"no time column: name one 'time_<unit>' or 't [<unit>]' "
                        f"(e.g. time_min); the header is {[c.name for c in columns]}")
    if len(times) > 1:
        raise src.error(hline, f"two time columns: {[c.name for c in times]}")
    (time,) = times
    if not rows:
        raise src.error(None, "has no rows")
    tfac = _factor(src, time, time_unit, "h", "--time-unit")
    is_long = any(c.name.lower() == "trace" for c in columns)
    lengths = ([c for c in columns if c.name.lower() in ("length", "sigma")] if is_long
               else [c for c in columns if c is not time])
    factors = {_factor(src, c, length_unit or ("um" if c.unit is None else None), "um",
                       "--length-unit") for c in lengths}
    if len(factors) > 1:
        raise src.error(hline, f"length columns in different units: "
                        f"{[(c.name, c.unit) for c in lengths]}")
    lfac = factors.pop() if factors else 1.0
    traces = (_long if is_long else _wide)(src, columns, rows, tfac, lfac, time, conditions)
    unused = sorted(set(conditions or ()) - set(traces))
    if unused:
        raise src.error(None, f"the conditions mapping names trace(s) {unused} that the file "
                        f"does not have; its traces are {list(traces)}")
    return traces
