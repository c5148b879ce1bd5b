"""Parameters of the neurite model: the dimensionless groups and their physical origin.

The model (Eqs. Model_final_sim_nd, Model_final_BC_sim_nd and Stefan_condition_nd of the
paper) depends on six dimensionless groups plus the growth-cone polymerisation velocity:

``w``     relative width of the cortex, in the open interval (0, 1);
``a``     friction ratio zeta_c / zeta_mu, positive;
``eps``   viscosity ratio eta / (tau E), positive;
``Q``     load applied at the tip, scaled by E;
``Qc``    contractile load chi c_bar / E, non-negative;
``Qmu``   microtubule stall load -log(rho_bar / rho_0);
``vp``    actin polymerisation velocity at the growth-cone front, non-negative;

and, for the growth cone only, ``gc_length_ratio`` = L / (2 l_c) (``inf`` is the limit
L >> 2 l_c used in the paper's Eq. velocity_cone).

The defaults are Table I of the paper mapped by Eq. non_dim
(:func:`neurogel.table_i.dimensionless_groups`), so that ``Dimensionless()`` and
``PhysicalParameters().to_dimensionless()`` are the same point: :data:`PAPER_DEFAULTS`, with
``vp = 0.149`` and ``gc_length_ratio = 5.30``.  The paper's text rounds these to ``vp = 0.14``
and ``L >> 2 l_c``; that point is :data:`PAPER_TEXT`, kept only to compare with the numbers
the text prints at it (the figures, too, are drawn at the defaults).  Physical parameters
with units live in :mod:`neurogel.physical`; this module holds the dimensionless description
that every solver works with.
"""

from __future__ import annotations

import functools
import json
import math
import tomllib
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Any

from .table_i import dimensionless_groups, table_i_typical

__all__ = ["Dimensionless", "PAPER_DEFAULTS", "PAPER_TEXT", "ParameterError",
           "PlausibilityWarning", "check_finite", "check_names", "positive_by_range"]


class ParameterError(ValueError):
    """Invalid parameter value, name or unit; the message names the parameter and its range."""


class PlausibilityWarning(UserWarning):
    """A physical value that makes sense but lies outside the plausible range of Table I's
    sources (:data:`neurogel.table_i.PLAUSIBLE`); the command line prints it in one line."""


def check_finite(name: str, value: Any) -> float:
    """Return ``value`` as a float, or raise :class:`ParameterError` if it is not a finite real.

    Examples
    --------
    >>> check_finite("a", 0.1)
    0.1
    """
    if isinstance(value, bool):
        raise ParameterError(f"parameter {name!r} must be a real number, got {value!r}")
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"parameter {name!r} must be a real number, got {value!r}") from None
    if not math.isfinite(out):
        raise ParameterError(f"parameter {name!r} must be finite, got {value!r}")
    return out


#: Allowed ranges of the dimensionless groups: (lower, upper, lower_open, upper_open).
_RANGES: dict[str, tuple[float, float, bool, bool]] = {
    "w": (0.0, 1.0, True, True),
    "a": (0.0, math.inf, True, True),
    "eps": (0.0, math.inf, True, True),
    "Q": (-math.inf, math.inf, True, True),
    "Qc": (0.0, math.inf, False, True),
    "Qmu": (-math.inf, math.inf, True, True),
    "vp": (0.0, math.inf, False, True),
    "gc_length_ratio": (0.0, math.inf, True, False),
}


def check_names(given: Any, valid: tuple[str, ...], kind: str) -> None:
    """Raise :class:`ParameterError` listing the valid names if ``given`` has unknown keys.

    Examples
    --------
    >>> check_names({"a": 1}, ("a", "w"), "parameter name")
    """
    unknown = sorted(set(given) - set(valid))
    if unknown:
        raise ParameterError(f"unknown {kind}(s) {unknown}; valid names are {list(valid)}")


def _is_positive_infinity(raw: Any) -> bool:
    try:
        return not isinstance(raw, bool) and float(raw) == math.inf
    except (TypeError, ValueError):
        return False


def _describe_range(name: str) -> str:
    lo, hi, lo_open, hi_open = _RANGES[name]
    left = "(" if lo_open else "["
    right = ")" if hi_open else "]"
    return f"{left}{lo:g}, {hi:g}{right}"


#: The groups of Table I (Eq. non_dim): the one source of the defaults below.
_TABLE_I_GROUPS: dict[str, float] = dimensionless_groups(table_i_typical())


def positive_by_range(name: str) -> bool:
    """Whether the range of the group ``name`` admits positive values only (its logarithm is
    then a coordinate along it).

    Examples
    --------
    >>> positive_by_range("eps"), positive_by_range("Qc")
    (True, False)
    """
    lo, _, lo_open, _ = _RANGES[name]
    return lo > 0 or (lo == 0 and lo_open)


@functools.cache
def _names(cls: type) -> tuple[str, ...]:
    return tuple(f.name for f in fields(cls))


def _checked(name: str, raw: Any) -> float:
    """The value ``raw`` of the group ``name`` as a float in its range, or
    :class:`ParameterError` naming the group and its range."""
    value = math.inf if name == "gc_length_ratio" and _is_positive_infinity(raw) \
        else check_finite(name, raw)
    if not _in_range(name, value):
        raise ParameterError(f"parameter {name!r} given an invalid value: {raw!r}; allowed "
                             f"range is {_describe_range(name)}")
    return value


def _in_range(name: str, value: float) -> bool:
    lo, hi, lo_open, hi_open = _RANGES[name]
    above = value > lo if lo_open else value >= lo
    below = value < hi if hi_open else value <= hi
    return above and below


@dataclass(frozen=True)
class Dimensionless:
    """The dimensionless groups of the axoplasm and growth-cone model (Eq. non_dim).

    Parameters
    ----------
    w : float
        Cortex width ratio h_c / (h_mu + h_c), in (0, 1).
    a : float
        Friction ratio zeta_c / zeta_mu, > 0.
    eps : float
        Viscosity ratio eta / (tau E), > 0.
    Q : float
        Tip load sigma(l_n) / E.
    Qc : float
        Contractile load chi c_bar / E, >= 0.
    Qmu : float
        Microtubule stall load -log(rho_bar / rho_0).
    vp : float
        Growth-cone polymerisation velocity v_p sqrt(eta zeta_mu) / E, >= 0.
    gc_length_ratio : float
        L / (2 l_c) of the growth cone, > 0; ``inf`` is the limit of Eq. velocity_cone.

    Notes
    -----
    Only ``Q - Qmu`` and ``Qc - Qmu`` enter the axoplasm problem (Sec. II.D of the paper).
    Every default is the Table I value of the group (see the module docstring).

    Examples
    --------
    >>> p = Dimensionless(w=0.1, a=0.1, eps=1e-3, Q=0.05, Qc=0.3, Qmu=0.03)
    >>> p.replace(Q=0.1).Q
    0.1
    >>> try:
    ...     Dimensionless(w=1.5)
    ... except ParameterError as exc:
    ...     print(exc)
    parameter 'w' given an invalid value: 1.5; allowed range is (0, 1)
    """

    w: float = _TABLE_I_GROUPS["w"]
    a: float = _TABLE_I_GROUPS["a"]
    eps: float = _TABLE_I_GROUPS["eps"]
    Q: float = _TABLE_I_GROUPS["Q"]
    Qc: float = _TABLE_I_GROUPS["Qc"]
    Qmu: float = _TABLE_I_GROUPS["Qmu"]
    vp: float = _TABLE_I_GROUPS["vp"]
    gc_length_ratio: float = _TABLE_I_GROUPS["gc_length_ratio"]

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, _checked(f.name, getattr(self, f.name)))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def names(cls) -> tuple[str, ...]:
        """Names of the groups, in declaration order."""
        return _names(cls)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Dimensionless:
        """Build from a mapping; unknown keys raise :class:`ParameterError` listing valid names.

        Examples
        --------
        >>> Dimensionless.from_dict({"a": 0.2}).a
        0.2
        """
        check_names(data, cls.names(), "parameter name")
        return cls(**data)

    @classmethod
    def from_file(cls, path: str | Path) -> Dimensionless:
        """Read a TOML or JSON file (a flat table, or a ``[dimensionless]`` table)."""
        data = _read_mapping(Path(path))
        if "dimensionless" in data:
            data = data["dimensionless"]
        return cls.from_dict(data)

    # ------------------------------------------------------------------ conversions
    def to_dict(self) -> dict[str, float]:
        """Plain mapping of the groups (``gc_length_ratio`` kept even when infinite)."""
        return asdict(self)

    def to_file(self, path: str | Path) -> None:
        """Write to TOML or JSON, chosen by the file suffix."""
        _write_mapping(Path(path), {"dimensionless": self.to_dict()})

    def replace(self, **changes: float) -> Dimensionless:
        """Return a copy with some groups changed (the changed ones validated; the others
        were when this one was made)."""
        check_names(changes, self.names(), "parameter name")
        new = object.__new__(type(self))
        new.__dict__.update(self.__dict__)
        for name, raw in changes.items():
            object.__setattr__(new, name, _checked(name, raw))
        return new

    # ------------------------------------------------------------------ derived groups
    @property
    def dQ(self) -> float:
        """Shifted load Q - Qmu (Q-hat of Appendix A)."""
        return self.Q - self.Qmu

    @property
    def dQc(self) -> float:
        """Shifted contractility Qc - Qmu (Delta Q_mu^c of the paper)."""
        return self.Qc - self.Qmu

    @property
    def tip_density(self) -> float:
        """Density imposed at the tip, exp(Qmu - Q) (Eq. Model_final_BC_sim_nd)."""
        return math.exp(self.Qmu - self.Q)

    @property
    def density_layer_width(self) -> float:
        """Width sqrt((1 - w)(1 + 1/a) / eps) of the density boundary layer at the tip."""
        return math.sqrt((1.0 - self.w) * (1.0 + 1.0 / self.a) / self.eps)

    @property
    def velocity_layer_width(self) -> float:
        """Width sqrt(w / a) of the cortical velocity boundary layer."""
        return math.sqrt(self.w / self.a)

    @property
    def Q_gc(self) -> float:
        """Growth-cone stall load (:func:`neurogel.analytic.growth_cone.stall_load`)."""
        from .analytic.growth_cone import stall_load

        return stall_load(self)


#: The one default point, Table I through Eq. non_dim: a=0.1, eps=1e-3, w=0.1, Qc=0.3,
#: Qmu=0.03, vp=0.149, L/(2 l_c)=5.30.  Every entry point (CLI, Python API, physical layer,
#: explorer, report) starts from it.
PAPER_DEFAULTS = Dimensionless()

#: The rounded point of the paper's text (Sec. IV.B): the defaults with vp=0.14 and
#: L >> 2 l_c (tanh -> 1).  Only comparisons with numbers the text prints at it use it.
PAPER_TEXT = PAPER_DEFAULTS.replace(vp=0.14, gc_length_ratio=math.inf)


def _read_mapping(path: Path) -> dict[str, Any]:
    if not path.exists():
        raise ParameterError(f"parameter file {str(path)!r} does not exist")
    if not path.is_file():
        raise ParameterError(f"parameter file {str(path)!r} is not a file")
    if path.suffix.lower() not in (".json", ".toml"):
        raise ParameterError(
            f"parameter file {str(path)!r} must end in .toml or .json, got {path.suffix!r}"
        )
    try:
        text = path.read_text()
        data = json.loads(text, object_pairs_hook=_unique_keys) \
            if path.suffix.lower() == ".json" else tomllib.loads(text)
    except (OSError, UnicodeDecodeError, ValueError) as exc:  # decode errors are ValueErrors
        raise ParameterError(f"parameter file {str(path)!r} cannot be read: {exc}") from None
    if not isinstance(data, dict):
        raise ParameterError(f"parameter file {str(path)!r} must hold a table of parameters")
    if not data:
        raise ParameterError(f"parameter file {str(path)!r} is empty; give a [physical] or a "
                             "[dimensionless] table (an empty [physical] table is Table I)")
    if "physical" in data and "dimensionless" in data:
        raise ParameterError(f"parameter file {str(path)!r} has both a [physical] and a "
                             "[dimensionless] table; give one of the two")
    for key in ("physical", "dimensionless"):
        if key in data and not isinstance(data[key], dict):
            raise ParameterError(f"parameter file {str(path)!r}: {key!r} must be a [{key}] "
                                 f"table of name = value lines, got {data[key]!r}")
    return data


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    """A JSON object whose keys are distinct (``json.loads`` keeps the last of a repeated key
    silently); a repeated one is refused by name."""
    keys = [k for k, _ in pairs]
    repeated = sorted({k for k in keys if keys.count(k) > 1})
    if repeated:
        raise ValueError(f"the key(s) {', '.join(map(repr, repeated))} appear more than once")
    return dict(pairs)


def _write_mapping(path: Path, data: dict[str, Any]) -> None:
    if path.suffix.lower() == ".json":
        path.write_text(json.dumps(_json_safe(data), indent=2) + "\n")
    elif path.suffix.lower() == ".toml":
        import tomli_w

        path.write_text(tomli_w.dumps(data))
    else:
        raise ParameterError(f"output file {str(path)!r} must end in .toml or .json")


def _json_safe(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _json_safe(v) for k, v in obj.items()}
    if isinstance(obj, float) and math.isinf(obj):
        return "inf" if obj > 0 else "-inf"
    return obj
