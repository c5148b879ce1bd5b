"""Observations to calibrate against, read from a CSV file and validated.

The file has a header and one row per measurement::

    observable,force_pN,value,sigma
    velocity,40,12.0,1.5
    length,15,0.21,0.02
    neurite_velocity,,10,2

Columns
-------
observable (required)
    ``velocity`` (um/h) or ``length`` (um) of the axoplasm towed by the tip force
    ``force_pN`` (the growth cone lifted, :mod:`neurogel.neurite.towing`); ``neurite_velocity``
    (um/h) or ``neurite_length`` (um) of the whole neurite with its growth cone (Sec. IV.A),
    which need no force.
value (required)
    The measured value, in the unit of its observable.
force_pN
    Tip force in pN; required for ``velocity`` and ``length`` rows, ignored otherwise.
sigma
    Standard deviation of the measurement (> 0).  When the column is absent, all rows share
    an unknown standard deviation, estimated from the residuals of the fit.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..parameters import ParameterError

__all__ = ["OBSERVABLES", "Observations", "read_observations"]

#: Observable -> (unit, needs a tip force).
OBSERVABLES: dict[str, tuple[str, bool]] = {
    "velocity": ("um/h", True),
    "length": ("um", True),
    "neurite_velocity": ("um/h", False),
    "neurite_length": ("um", False),
}
_REQUIRED = ("observable", "value")
_KNOWN = ("observable", "force_pN", "value", "sigma")


@dataclass(frozen=True)
class Observations:
    """Validated measurements: one entry per row.

    ``sigma`` is all ones and ``has_sigma`` False when no standard deviations were given.

    Examples
    --------
    >>> obs = Observations.from_rows([("velocity", 40.0, 12.0, 1.5)])
    >>> obs.size, obs.has_sigma
    (1, True)
    """

    observable: tuple[str, ...]
    force_pN: np.ndarray
    value: np.ndarray
    sigma: np.ndarray
    has_sigma: bool

    def __post_init__(self) -> None:
        n = len(self.observable)
        if n == 0:
            raise ParameterError("observations: at least one row is needed")
        for name in ("force_pN", "value", "sigma"):
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.shape != (n,):
                raise ParameterError(f"observations: {name} must have {n} entries")
            object.__setattr__(self, name, arr)
        for k, obs in enumerate(self.observable):
            if obs not in OBSERVABLES:
                raise ParameterError(f"observation {k + 1}: unknown observable {obs!r}; "
                                     f"valid observables are {list(OBSERVABLES)}")
            if OBSERVABLES[obs][1] and not math.isfinite(self.force_pN[k]):
                raise ParameterError(
                    f"observation {k + 1}: observable {obs!r} needs a finite force_pN")
            if not math.isfinite(self.value[k]):
                raise ParameterError(f"observation {k + 1}: value must be finite")
            if not (math.isfinite(self.sigma[k]) and self.sigma[k] > 0):
                raise ParameterError(f"observation {k + 1}: sigma must be finite and > 0, "
                                     f"got {self.sigma[k]!r}")

    @classmethod
    def from_rows(cls, rows: list[tuple[str, float, float, float | None]]) -> Observations:
        """From ``(observable, force_pN, value, sigma)`` tuples (``sigma`` None for unknown)."""
        sig = [r[3] for r in rows]
        has_sigma = all(s is not None for s in sig)
        if not has_sigma and any(s is not None for s in sig):
            raise ParameterError("observations: give sigma for every row or for none")
        return cls(tuple(str(r[0]) for r in rows),
                   np.array([math.nan if r[1] is None else r[1] for r in rows], dtype=float),
                   np.array([r[2] for r in rows], dtype=float),
                   np.array(sig if has_sigma else [1.0] * len(rows), dtype=float), has_sigma)

    @property
    def size(self) -> int:
        """Number of measurements."""
        return len(self.observable)

    @property
    def units(self) -> tuple[str, ...]:
        """Unit of each row."""
        return tuple(OBSERVABLES[o][0] for o in self.observable)


def _number(text: str | None, column: str, row: int, path: Path) -> float:
    if text is None or not text.strip():
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise ParameterError(
            f"{str(path)!r} data row {row}: column {column!r} must be a number, got {text!r}"
        ) from None


def read_observations(path: str | Path) -> Observations:
    """Read and validate a CSV file of observations (see the module docstring).

    Raises
    ------
    ParameterError
        Missing file, missing or unknown columns, empty table, non-numeric entries, unknown
        observables, a towed observable without force, or a non-positive sigma; the message
        names the file, the row and the column.
    """
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"observations file {str(path)!r} does not exist")
    with path.open(newline="") as fh:
        reader = csv.DictReader(row for row in fh if not row.lstrip().startswith("#"))
        header: list[str] = []
        rows: list[dict[str, str]] = []
        try:
            header = [h.strip() for h in (reader.fieldnames or [])]
            repeated = sorted({h for h in header if header.count(h) > 1})
            if repeated:
                raise ParameterError(f"observations file {str(path)!r}: the header names "
                                     f"{', '.join(repeated)} more than once; give each column once")
            missing = [c for c in _REQUIRED if c not in header]
            if missing:
                raise ParameterError(f"observations file {str(path)!r} lacks column(s) {missing}; "
                                     f"its header is {header}")
            unknown = [c for c in header if c not in _KNOWN]
            if unknown:
                raise ParameterError(f"observations file {str(path)!r} has unknown column(s) "
                                     f"{unknown}; valid columns are {list(_KNOWN)}")
            for i, r in enumerate(reader, start=1):
                if None in r:
                    raise ParameterError(f"{str(path)!r} data row {i} has more fields than the "
                                         f"header {header}")
                rows.append({k.strip(): v for k, v in r.items()})
        except csv.Error as exc:  # e.g. a field beyond the csv module's limit
            where = "the header" if not header else f"data row {len(rows) + 1}"
            raise ParameterError(f"observations file {str(path)!r}, {where}: not a CSV table "
                                 f"({exc})") from None
        except UnicodeDecodeError as exc:
            raise ParameterError(f"observations file {str(path)!r} is not UTF-8 text "
                                 f"({exc})") from None
    if not rows:
        raise ParameterError(f"observations file {str(path)!r} has no rows")
    has_sigma = "sigma" in header
    parsed = []
    for i, r in enumerate(rows, start=1):
        value = _number(r.get("value"), "value", i, path)
        if math.isnan(value):
            raise ParameterError(f"{str(path)!r} data row {i}: column 'value' is empty")
        sigma = _number(r.get("sigma"), "sigma", i, path) if has_sigma else None
        if has_sigma and math.isnan(sigma):
            raise ParameterError(f"{str(path)!r} data row {i}: column 'sigma' is empty")
        parsed.append(((r.get("observable") or "").strip(),
                       _number(r.get("force_pN"), "force_pN", i, path), value, sigma))
    return Observations.from_rows(parsed)
