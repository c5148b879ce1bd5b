"""Parameter spaces over the measured ranges of Table I, and reproducible samples from them.

Table I gives ranges rather than values for ``E``, ``E tau``, ``zeta_c``, ``chi c_bar`` and
``L``.  A :class:`ParameterSpace` names the physical parameters that vary, each with its range
and a uniform or log-uniform distribution; every other parameter keeps the value of a base
:class:`~neurogel.physical.PhysicalParameters` (Table I's typical values by default).  The
friction ``zeta_mu`` is estimated in Table I as ``10 zeta_c``; unless it is sampled itself it
follows ``zeta_c`` at the base ratio, so that ``a = zeta_c / zeta_mu`` stays fixed.

Samples are drawn on the unit cube (independent uniform, scrambled Sobol' or Latin hypercube,
all seeded) and mapped to the ranges by :meth:`ParameterSpace.from_unit`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.stats import qmc

from ..cf import attribute_name
from ..parameters import ParameterError
from ..physical import TABLE_I, PhysicalParameters, to_si

__all__ = ["DISTRIBUTIONS", "SAMPLERS", "Range", "ParameterSpace", "parse_range"]

#: Distributions of one parameter over its range.
DISTRIBUTIONS = ("uniform", "log-uniform")
#: Ways of filling the unit cube.
SAMPLERS = ("random", "sobol", "lhs")


def _check_name(name: str) -> str:
    names = PhysicalParameters.names()
    if name not in names:
        raise ParameterError(f"unknown physical parameter {name!r}; valid names are {list(names)}")
    return name


@dataclass(frozen=True)
class Range:
    """One varying parameter ``name`` over ``[low, high]`` with its distribution.

    ``low`` and ``high`` are given with units (``"10 um"``, a pint quantity; a bare number only
    for the ratio ``w``) and kept as magnitudes in the SI unit of Table I (:attr:`unit`), the
    unit of every sample drawn from the range.

    Examples
    --------
    >>> r = Range("E", "200 Pa", "0.4 kPa")
    >>> float(r.from_unit(np.array([0.5]))[0])
    300.0
    >>> r = Range('zeta_c', '1e14 Pa*s/m**2', '1e16 Pa*s/m**2', 'log-uniform')
    >>> f"{r.from_unit(np.array([0.5]))[0]:.3g}"
    '1e+15'
    >>> Range("E", "400 Pa", "200 Pa")
    Traceback (most recent call last):
    ...
    neurogel.parameters.ParameterError: range of 'E' must have low < high, got [400, 200] Pa
    """

    name: str
    low: float
    high: float
    distribution: str = "uniform"

    def __post_init__(self) -> None:
        _check_name(self.name)
        for bound in ("low", "high"):
            object.__setattr__(self, bound, to_si(self.name, getattr(self, bound)))
        if not self.low < self.high:
            raise ParameterError(
                f"range of {self.name!r} must have low < high, got "
                f"[{self.low:g}, {self.high:g}] {self.unit}"
            )
        if self.distribution not in DISTRIBUTIONS:
            raise ParameterError(
                f"distribution of {self.name!r} given an invalid value: {self.distribution!r}; "
                f"valid distributions are {list(DISTRIBUTIONS)}"
            )
        if self.distribution == "log-uniform" and self.low <= 0:
            raise ParameterError(
                f"log-uniform range of {self.name!r} needs low > 0, got {self.low:g}"
            )

    @classmethod
    def from_si(cls, name: str, low: float, high: float,
                distribution: str = "uniform") -> Range:
        """Range with ``low`` and ``high`` given as magnitudes in the SI unit of Table I."""
        unit = TABLE_I[_check_name(name)].unit
        return cls(name, f"{float(low)!r} {unit}", f"{float(high)!r} {unit}", distribution)

    @property
    def unit(self) -> str:
        """Unit of Table I in which ``low`` and ``high`` are read."""
        return TABLE_I[self.name].unit

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        """Map ``u`` in [0, 1] to the range (linearly, or linearly in the logarithm)."""
        if self.distribution == "log-uniform":
            lo, hi = math.log(self.low), math.log(self.high)
            return np.exp(lo + (hi - lo) * u)
        return self.low + (self.high - self.low) * u

    def to_unit(self, x: np.ndarray) -> np.ndarray:
        """Inverse of :meth:`from_unit`."""
        if self.distribution == "log-uniform":
            lo, hi = math.log(self.low), math.log(self.high)
            return (np.log(x) - lo) / (hi - lo)
        return (x - self.low) / (self.high - self.low)

    def numbers(self) -> dict[str, Any]:
        """The range as numbers with the SI unit of Table I in the keys
        (:func:`neurogel.cf.attribute_name`).

        Examples
        --------
        >>> Range("E", "200 Pa", "400 Pa").numbers()
        {'low_Pa': 200.0, 'high_Pa': 400.0, 'dist': 'uniform'}
        """
        return {attribute_name("low", self.unit): self.low,
                attribute_name("high", self.unit): self.high, "dist": self.distribution}

    def spec(self) -> str:
        """The text form ``name=low unit:high unit:distribution`` read by :func:`parse_range`."""
        return (f"{self.name}={self.low!r} {self.unit}:{self.high!r} {self.unit}:"
                f"{self.distribution}")


def parse_range(text: str, distribution: str = "uniform") -> Range:
    """Read ``name``, ``name=low:high`` or ``name=low:high:distribution``.

    ``low`` and ``high`` carry their units (``L=10um:20um``, ``sigma_mu=-90Pa:90Pa``); a bare
    number is an error naming the parameter and its unit, except for the ratio ``w``.  A bare
    name takes its range from Table I.

    Examples
    --------
    >>> parse_range("E_tau=1e6 Pa*s:5e6 Pa*s:log-uniform").distribution
    'log-uniform'
    >>> f'{parse_range("L=10um:20um").high:.6g}'
    '2e-05'
    >>> parse_range("chi_cbar").high
    100.0
    >>> parse_range("L=10:20")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    neurogel.parameters.ParameterError: parameter 'L' needs a unit (Table I: m): got the bare...
    """
    name, sep, rest = text.partition("=")
    name = _check_name(name.strip())
    if not sep:
        return table_range(name, distribution)
    parts = rest.split(":")
    if len(parts) not in (2, 3):
        raise ParameterError(
            f"range {text!r} must read name=low:high or name=low:high:distribution"
        )
    low, high = (part.strip() for part in parts[:2])
    return Range(name, low, high, parts[2].strip() if len(parts) == 3 else distribution)


def table_range(name: str, distribution: str = "uniform") -> Range:
    """The measured range of Table I for ``name``; an error if Table I gives a single value."""
    entry = TABLE_I[_check_name(name)]
    if not (math.isfinite(entry.low) and math.isfinite(entry.high) and entry.low < entry.high):
        raise ParameterError(
            f"Table I gives no range for {name!r}; give one as {name}=low:high"
        )
    return Range.from_si(name, entry.low, entry.high, distribution)


def _default_names() -> list[str]:
    """Parameters with a measured range in Table I (zeta_mu excluded: it is 10 zeta_c)."""
    return [n for n, e in TABLE_I.items()
            if n != "zeta_mu" and math.isfinite(e.low) and math.isfinite(e.high) and e.low < e.high]


@dataclass(frozen=True)
class ParameterSpace:
    """Varying physical parameters with their ranges, over a fixed base.

    Parameters
    ----------
    ranges : sequence of Range
        The varying parameters, each named once.
    base : PhysicalParameters
        Values of every parameter that does not vary.
    tie_zeta_mu : bool
        When ``zeta_c`` varies and ``zeta_mu`` does not, keep ``zeta_mu / zeta_c`` at its base
        value (Table I: ``zeta_mu = 10 zeta_c``).

    Examples
    --------
    >>> space = ParameterSpace.table_i()
    >>> space.names
    ('E', 'E_tau', 'zeta_c', 'chi_cbar', 'L')
    >>> X = space.sample(4, seed=1)
    >>> X.shape
    (4, 5)
    >>> bool(np.all(X == space.sample(4, seed=1)))
    True
    """

    ranges: tuple[Range, ...]
    base: PhysicalParameters = field(default_factory=PhysicalParameters)
    tie_zeta_mu: bool = True

    def __post_init__(self) -> None:
        ranges = tuple(self.ranges)
        if not ranges:
            raise ParameterError("a parameter space needs at least one varying parameter")
        for r in ranges:
            if not isinstance(r, Range):
                raise ParameterError(f"ranges must be Range objects, got {r!r}")
        names = [r.name for r in ranges]
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise ParameterError(f"parameter(s) {repeated} given more than one range")
        if not isinstance(self.base, PhysicalParameters):
            raise ParameterError(f"base must be PhysicalParameters, got {type(self.base)!r}")
        object.__setattr__(self, "ranges", ranges)

    # ------------------------------------------------------------------ constructors
    @classmethod
    def table_i(
        cls, names: Iterable[str] | None = None, distribution: str = "uniform",
        base: PhysicalParameters | None = None,
    ) -> ParameterSpace:
        """Space over the measured ranges of Table I (all of them when ``names`` is None)."""
        chosen = list(names) if names is not None else _default_names()
        return cls(tuple(table_range(n, distribution) for n in chosen),
                   base or PhysicalParameters())

    @classmethod
    def from_specs(
        cls, specs: Sequence[str], distribution: str = "uniform",
        base: PhysicalParameters | None = None,
    ) -> ParameterSpace:
        """Space from texts read by :func:`parse_range`; Table I's ranges when empty."""
        if not specs:
            return cls.table_i(distribution=distribution, base=base)
        return cls(tuple(parse_range(s, distribution) for s in specs),
                   base or PhysicalParameters())

    # ------------------------------------------------------------------ views
    @property
    def names(self) -> tuple[str, ...]:
        """Names of the varying parameters, in order."""
        return tuple(r.name for r in self.ranges)

    @property
    def dimension(self) -> int:
        """Number of varying parameters."""
        return len(self.ranges)

    def to_dict(self) -> dict[str, Any]:
        """Plain description (specs, base with units, tie rule), read by :meth:`from_dict`."""
        return {
            "space": [r.spec() for r in self.ranges],
            "units": [r.unit for r in self.ranges],
            "base": self.base.to_dict(),
            "tie_zeta_mu": self.tie_zeta_mu,
        }

    def numbers(self) -> dict[str, Any]:
        """The space as numbers, units named in the keys: ``space`` (each varying parameter's
        :meth:`Range.numbers`), ``base`` (every parameter of the base in its SI unit of
        Table I, e.g. ``E_Pa``, ``L_m``, ``w_dimensionless``) and ``tie_zeta_mu``.

        Examples
        --------
        >>> out = ParameterSpace.table_i(["E"]).numbers()
        >>> out["space"]["E"], out["base"]["L_m"]
        ({'low_Pa': 200.0, 'high_Pa': 400.0, 'dist': 'uniform'}, 1.5e-05)
        """
        return {"space": {r.name: r.numbers() for r in self.ranges},
                "base": {attribute_name(k, TABLE_I[k].unit): v
                         for k, v in self.base.si().items()},
                "tie_zeta_mu": self.tie_zeta_mu}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> ParameterSpace:
        """Inverse of :meth:`to_dict` (the ``units`` entry is informative only).

        Examples
        --------
        >>> s = ParameterSpace.table_i(["E", "zeta_c"], "log-uniform")
        >>> ParameterSpace.from_dict(s.to_dict()) == s
        True
        """
        try:
            specs, base, tie = data["space"], data["base"], data["tie_zeta_mu"]
        except (KeyError, TypeError):
            raise ParameterError(
                "a parameter space description needs 'space', 'base' and 'tie_zeta_mu'"
            ) from None
        return cls(tuple(parse_range(t) for t in specs), PhysicalParameters.from_dict(base),
                   bool(tie))

    # ------------------------------------------------------------------ sampling
    def from_unit(self, U: np.ndarray) -> np.ndarray:
        """Map points of the unit cube, shape ``(n, d)``, to parameter values ``(n, d)``."""
        U = np.asarray(U, dtype=float)
        if U.ndim != 2 or U.shape[1] != self.dimension:
            raise ParameterError(
                f"unit samples must have shape (n, {self.dimension}), got {U.shape}"
            )
        return np.column_stack([r.from_unit(U[:, j]) for j, r in enumerate(self.ranges)])

    def sample(self, n: int, seed: int | None = 0, method: str = "random") -> np.ndarray:
        """``n`` points, shape ``(n, d)``; the same ``seed`` gives the same points.

        ``method`` is ``random`` (independent draws: the confidence intervals of
        :mod:`neurogel.uq.stats` hold), ``sobol`` (scrambled Sobol') or ``lhs``.
        """
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise ParameterError(f"number of samples must be an integer >= 1, got {n!r}")
        if method == "random":
            U = np.random.default_rng(seed).random((int(n), self.dimension))
        elif method == "sobol":
            U = qmc.Sobol(self.dimension, scramble=True, seed=seed).random(int(n))
        elif method == "lhs":
            U = qmc.LatinHypercube(self.dimension, seed=seed).random(int(n))
        else:
            raise ParameterError(
                f"sampling method given an invalid value: {method!r}; valid methods are "
                f"{list(SAMPLERS)}"
            )
        return self.from_unit(U)

    def point(self, x: Sequence[float]) -> PhysicalParameters:
        """Physical parameters at one point ``x`` (values of :attr:`names`, in the SI units of
        Table I, as drawn by :meth:`sample`)."""
        if len(x) != self.dimension:
            raise ParameterError(f"a point needs {self.dimension} values, got {len(x)}")
        changes: dict[str, float] = {n: float(v) for n, v in zip(self.names, x, strict=True)}
        if self.tie_zeta_mu and "zeta_c" in changes and "zeta_mu" not in changes:
            ratio = float((self.base.zeta_mu / self.base.zeta_c).to("dimensionless").magnitude)
            changes["zeta_mu"] = ratio * changes["zeta_c"]
        return PhysicalParameters.from_si(changes, base=self.base)
