"""Physical parameters of Table I with units, and their map to the dimensionless groups.

The scalings are those of Eq. (15) (label ``non_dim``): stresses by ``E``, lengths by
``sqrt(eta/zeta_mu)``, times by ``eta/E``, densities by ``rho_bar``; velocities therefore by
``E/sqrt(eta zeta_mu)``.  The groups follow as ``a = zeta_c/zeta_mu``, ``eps = eta/(E tau)``,
``Qc = chi c_bar / E``, ``Qmu = sigma_mu / E`` (the microtubule stall stress),
``vp = v_p sqrt(eta zeta_mu)/E`` and ``gc_length_ratio = L / (2 l_c)`` with
``l_c = sqrt(eta/zeta_c)``.

Every dimensional input carries its unit (``"15 um"``, ``Quantity(300, "Pa")``); a bare number
for a dimensional parameter is an error that names the parameter and its unit, never read
silently in SI.  :meth:`PhysicalParameters.from_si` is the one explicit door for magnitudes in
the SI units of Table I.  :class:`Scales` computes with plain numbers, so that the closed-form
commands convert results without importing pint.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .parameters import (
    Dimensionless,
    ParameterError,
    PlausibilityWarning,
    _read_mapping,
    _write_mapping,
    check_names,
)
from .table_i import (
    PLAUSIBLE,
    SENSIBLE,
    TABLE_I,
    TableEntry,
    dimensionless_groups,
    si_from_groups,
    table_i_typical,
)
from .units import from_si

if TYPE_CHECKING:
    import pint

__all__ = [  # noqa: F822  (PAPER_PHYSICAL is built on first use by __getattr__)
    "PhysicalParameters", "Scales", "TABLE_I", "TableEntry", "PAPER_PHYSICAL", "to_si",
    "si_from_dimensionless", "check_range",
]


_POSITIVE = {"eta", "E", "E_tau", "zeta_c", "zeta_mu", "L", "diameter"}
_NON_NEGATIVE = {"chi_cbar", "v_p"}

#: Unit suggested in the error for a bare number (what a user would write).
_SUGGESTED_UNIT = {"L": "um", "diameter": "um", "v_p": "um/min"}


class _TableValue:
    """Default of a :class:`PhysicalParameters` field: the typical value of Table I."""

    def __repr__(self) -> str:
        return "<Table I typical value>"


_TYPICAL = _TableValue()


def _quantity(magnitude: float, unit: str) -> pint.Quantity:
    from .units import Quantity

    return Quantity(magnitude, unit)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def check_range(name: str, value: float, what: str | None = None) -> float:
    """Refuse ``value`` of parameter ``name`` outside :data:`~neurogel.table_i.SENSIBLE`,
    warn (:class:`~neurogel.parameters.PlausibilityWarning`) outside
    :data:`~neurogel.table_i.PLAUSIBLE`; ``value`` in the units of :data:`TABLE_I` (a tip
    ``force`` in pN), ``what`` the option or key that gave it.

    Examples
    --------
    >>> check_range("L", 2e-5)
    2e-05
    >>> try:
    ...     check_range("E", 1e-300, "[physical] E")
    ... except ParameterError as exc:
    ...     print(exc)
    [physical] E given 1e-300 Pa, outside the range of physical sense [0.0002, 4e+08] Pa
    """
    unit = "pN" if name == "force" else TABLE_I[name].unit
    what = what or f"parameter {name!r}"
    low, high = SENSIBLE[name]
    if not low <= value <= high:
        raise ParameterError(f"{what} given {value:g} {unit}, outside the range of physical "
                             f"sense [{low:g}, {high:g}] {unit}")
    low, high = PLAUSIBLE[name]
    if not low <= value <= high:
        import warnings

        warnings.warn(f"{what} = {value:g} {unit} lies outside the plausible range "
                      f"[{low:g}, {high:g}] {unit}; "
                      "used as given", PlausibilityWarning, stacklevel=3)
    return value


def _from_pair(name: str, pair: dict[str, Any]) -> Any:
    """A ``{"value": number, "unit": text}`` pair as a quantity (its unit read by
    :func:`neurogel.units.parse_quantity`, its value a number)."""
    from .units import parse_quantity

    if set(pair) != {"value", "unit"}:
        raise ParameterError(f"parameter {name!r} as a table needs exactly the keys 'value' and "
                             f"'unit', got {sorted(pair)}")
    value, unit = pair["value"], pair["unit"]
    if isinstance(value, bool) or not isinstance(value, int | float) \
            or not isinstance(unit, str):
        raise ParameterError(f"parameter {name!r} needs a number 'value' and a text 'unit', got "
                             f"{pair!r}")
    if unit == "dimensionless":
        return float(value)
    return float(value) * parse_quantity(f"1 {unit}", f"parameter {name!r}")


def _as_quantity(name: str, value: Any) -> pint.Quantity:
    import pint

    from .units import Quantity, parse_quantity

    entry = TABLE_I[name]
    unit = entry.unit
    text = isinstance(value, str)
    if value is _TYPICAL:
        value = Quantity(entry.typical, unit)
    if isinstance(value, str) and _is_number(value):
        value = float(value)  # "15" is a bare number, whatever its quotes
    if isinstance(value, str):
        value = parse_quantity(value, f"parameter {name!r}")
    if isinstance(value, pint.Quantity):
        try:
            q = value.to(unit)
        except pint.errors.DimensionalityError:
            raise ParameterError(
                f"parameter {name!r} given {value} with wrong units; expected units of {unit}"
            ) from None
    else:
        if isinstance(value, bool):
            raise ParameterError(f"parameter {name!r} must be a number, got {value!r}")
        try:
            magnitude = float(value)
        except (TypeError, ValueError):
            raise ParameterError(f"parameter {name!r} must be a number, got {value!r}") from None
        if unit != "dimensionless":
            example = _SUGGESTED_UNIT.get(name, unit)
            raise ParameterError(
                f"parameter {name!r} needs a unit (Table I: {unit}): got the bare number "
                f"{magnitude:g}, write e.g. '{magnitude:g} {example}'"
            )
        q = Quantity(magnitude, unit)
    m = float(q.magnitude)
    if not math.isfinite(m):
        raise ParameterError(f"parameter {name!r} must be finite, got {value!r}")
    if name in _POSITIVE and m <= 0:
        raise ParameterError(f"parameter {name!r} must be > 0 {unit}, got {q}")
    if name in _NON_NEGATIVE and m < 0:
        raise ParameterError(f"parameter {name!r} must be >= 0 {unit}, got {q}")
    if name == "w" and not 0.0 < m < 1.0:
        raise ParameterError(
            f"parameter 'w' given an invalid value: {m!r}; allowed range is (0, 1)")
    if text:
        check_range(name, m)
    return q


def to_si(name: str, value: Any) -> float:
    """Magnitude of ``value`` for parameter ``name`` in the SI unit of :data:`TABLE_I`.

    ``value`` is a quantity or a string with units; a bare number only for a dimensionless
    parameter (``w``).  Sign and range rules are those of :class:`PhysicalParameters`.

    Examples
    --------
    >>> f'{to_si("L", "15 um"):.6g}'
    '1.5e-05'
    """
    check_names({name: value}, tuple(TABLE_I), "physical parameter")
    return float(_as_quantity(name, value).magnitude)


@dataclass(frozen=True)
class PhysicalParameters:
    """Dimensional parameters of the neurite (Table I), as pint quantities.

    Each field left out takes the typical value of Table I.  A given value is a quantity or
    a string with its unit, such as ``"300 Pa"`` or ``"15 um"``; it is converted to the unit
    of Table I.  A wrong dimensionality, or a bare number for a dimensional parameter, raises
    :class:`ParameterError`; only the ratio ``w`` is a bare number.

    Examples
    --------
    >>> p = PhysicalParameters(L="15 um", E="0.3 kPa")
    >>> round(p.to_dimensionless().a, 12), round(p.to_dimensionless().eps, 12)
    (0.1, 0.001)
    >>> try:
    ...     PhysicalParameters(E="3 m")
    ... except ParameterError as exc:
    ...     print(exc)
    parameter 'E' given 3 m with wrong units; expected units of Pa
    >>> try:
    ...     PhysicalParameters(L=15)
    ... except ParameterError as exc:
    ...     print(exc)
    parameter 'L' needs a unit (Table I: m): got the bare number 15, write e.g. '15 um'
    """

    eta: Any = _TYPICAL
    E: Any = _TYPICAL
    E_tau: Any = _TYPICAL
    zeta_c: Any = _TYPICAL
    zeta_mu: Any = _TYPICAL
    chi_cbar: Any = _TYPICAL
    v_p: Any = _TYPICAL
    L: Any = _TYPICAL
    w: Any = _TYPICAL
    Q: Any = _TYPICAL
    sigma_mu: Any = _TYPICAL
    diameter: Any = _TYPICAL

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, _as_quantity(f.name, getattr(self, f.name)))

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """Names of the parameters, in declaration order."""
        return tuple(f.name for f in fields(cls))

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PhysicalParameters:
        """Build from a mapping of names to strings with units (``"15 um"``), quantities, or
        ``{"value": number, "unit": text}`` pairs (the layout of ``neurogel params --json``).

        Examples
        --------
        >>> PhysicalParameters.from_dict({"L": {"value": 15, "unit": "um"}}).L
        <Quantity(1.5e-05, 'meter')>
        """
        check_names(data, cls.names(), "physical parameter")
        return cls(**{k: _from_pair(k, v) if isinstance(v, dict) else v
                      for k, v in data.items()})

    @classmethod
    def from_si(cls, magnitudes: dict[str, float],
                base: PhysicalParameters | None = None) -> PhysicalParameters:
        """Copy of ``base`` (Table I by default) with magnitudes given in the SI units of
        :data:`TABLE_I` (``{"L": 1.5e-5}`` is 15 um): the explicit route for arrays of samples.

        Examples
        --------
        >>> PhysicalParameters.from_si({"L": 1.5e-5}).L
        <Quantity(1.5e-05, 'meter')>
        """
        check_names(magnitudes, cls.names(), "physical parameter")
        changes = {k: _quantity(float(v), TABLE_I[k].unit) for k, v in magnitudes.items()}
        return (base or cls()).replace(**changes)

    def si(self) -> dict[str, float]:
        """Magnitudes in the SI units of :data:`TABLE_I` (the inverse of :meth:`from_si`)."""
        return {f.name: float(getattr(self, f.name).magnitude) for f in fields(self)}

    @classmethod
    def from_file(cls, path: str | Path) -> PhysicalParameters:
        """Read a TOML/JSON file with a ``[physical]`` table of strings with units."""
        data = _read_mapping(Path(path))
        return cls.from_dict(data.get("physical", data))

    def to_dict(self) -> dict[str, str]:
        """Mapping of names to strings with units, e.g. ``{"E": "300.0 Pa", ...}``."""
        return {f.name: f"{getattr(self, f.name).magnitude!r} {TABLE_I[f.name].unit}"
                for f in fields(self)}

    def to_file(self, path: str | Path) -> None:
        """Write a TOML or JSON file with a ``[physical]`` table."""
        _write_mapping(Path(path), {"physical": self.to_dict()})

    def replace(self, **changes: Any) -> PhysicalParameters:
        """Return a validated copy with some parameters changed."""
        check_names(changes, self.names(), "physical parameter")
        return replace(self, **changes)

    def outside_table_range(self) -> dict[str, str]:
        """Parameters outside the measured ranges of Table I, with a message each."""
        out = {}
        for name, entry in TABLE_I.items():
            m = getattr(self, name).magnitude
            if not entry.low <= m <= entry.high:
                out[name] = (f"{m:g} {entry.unit} outside Table I range "
                             f"[{entry.low:g}, {entry.high:g}]")
        return out

    @property
    def scales(self) -> Scales:
        """Characteristic scales of Eq. (15)."""
        v = self.si()
        return Scales(v["eta"], v["E"], v["zeta_mu"], v["zeta_c"], v["diameter"])

    def to_dimensionless(self) -> Dimensionless:
        """Map to the groups (w, a, eps, Q, Qc, Qmu, vp, L/(2 l_c)) of Eq. (15).

        The magnitudes in the units of :data:`TABLE_I` go through
        :func:`neurogel.table_i.dimensionless_groups`, the same map that gives the defaults of
        :class:`~neurogel.parameters.Dimensionless`: Table I values give exactly those.
        """
        return Dimensionless(**dimensionless_groups(self.si()))

    @classmethod
    def from_dimensionless(
        cls, groups: Dimensionless, base: PhysicalParameters | None = None
    ) -> PhysicalParameters:
        """Invert :meth:`to_dimensionless`, keeping eta, E, zeta_mu and diameter of ``base``."""
        return cls.from_si(si_from_dimensionless(groups, base.si() if base else None), base)


def si_from_dimensionless(groups: Dimensionless,
                          base: dict[str, float] | None = None) -> dict[str, float]:
    """SI magnitudes of :meth:`PhysicalParameters.from_dimensionless` (no pint).

    :func:`neurogel.table_i.si_from_groups` with ``base`` holding the SI magnitudes of eta,
    E, zeta_mu and diameter (Table I's by default).  A physical set has a finite growth-cone
    length: the limit ``gc_length_ratio = inf`` (``L >> 2 l_c``) keeps the base's ``L``.

    Examples
    --------
    >>> v = si_from_dimensionless(Dimensionless())
    >>> round(v["zeta_c"] / v["zeta_mu"], 12), v["E_tau"]
    (0.1, 1000000.0)
    """
    b = base or table_i_typical()
    si = si_from_groups(groups.to_dict(), b)
    if not math.isfinite(si["L"]):
        si["L"] = b["L"]
    return si


@dataclass(frozen=True)
class Scales:
    """Characteristic scales of Eq. (15), with conversions of results to physical units.

    The five inputs are magnitudes in SI units (Pa s, Pa, Pa s/m^2, Pa s/m^2, m).  The
    ``*_value`` methods give plain numbers in :data:`neurogel.units.DISPLAY_UNITS` (um, h,
    um/h, Pa, pN) without pint; the properties give pint quantities.

    Examples
    --------
    >>> s = PhysicalParameters().scales
    >>> round(s.velocity.to("um/h").magnitude, 1)
    483.0
    >>> round(s.force(0.03).to("pN").magnitude, 2)
    7.07
    >>> round(Scales.at(PhysicalParameters().to_dimensionless()).value("length", 1.0), 4)
    0.4472
    """

    eta: float
    E: float
    zeta_mu: float
    zeta_c: float
    diameter: float

    @classmethod
    def at(cls, groups: Dimensionless, base: PhysicalParameters | None = None) -> Scales:
        """Scales of the physical set that :meth:`PhysicalParameters.from_dimensionless`
        builds from ``groups`` (eta, E, zeta_mu and diameter of ``base``, Table I's by
        default; ``zeta_c = a zeta_mu``), computed without pint."""
        if base is not None:
            v = base.si()
            eta, E, zeta_mu, d = v["eta"], v["E"], v["zeta_mu"], v["diameter"]
        else:
            eta, E, zeta_mu, d = (TABLE_I[k].typical for k in ("eta", "E", "zeta_mu",
                                                                "diameter"))
        return cls(eta, E, zeta_mu, groups.a * zeta_mu, d)

    def si(self, kind: str) -> float:
        """The scale of ``kind`` (length, hydrodynamic_length, time, velocity, stress, area,
        force: the force of a unit load) in SI units."""
        area = math.pi * self.diameter**2 / 4
        values = {
            "length": math.sqrt(self.eta / self.zeta_mu),
            "hydrodynamic_length": math.sqrt(self.eta / self.zeta_c),
            "time": self.eta / self.E,
            "velocity": self.E / math.sqrt(self.eta * self.zeta_mu),
            "stress": self.E,
            "area": area,
            "force": self.E * area,
        }
        try:
            return values[kind]
        except KeyError:
            raise ParameterError(
                f"unknown kind {kind!r}; valid kinds are {', '.join(values)}") from None

    def value(self, kind: str, dimensionless: float) -> float:
        """A dimensionless ``value`` of ``kind`` in its display unit (um, h, um/h, Pa, pN)."""
        display = "length" if kind == "hydrodynamic_length" else kind
        return from_si(display, dimensionless * self.si(kind))

    @property
    def length(self) -> pint.Quantity:
        """sqrt(eta / zeta_mu), in um."""
        return _quantity(self.si("length"), "m").to("um")

    @property
    def hydrodynamic_length(self) -> pint.Quantity:
        """l_c = sqrt(eta / zeta_c), in um."""
        return _quantity(self.si("hydrodynamic_length"), "m").to("um")

    @property
    def time(self) -> pint.Quantity:
        """eta / E, in s."""
        return _quantity(self.si("time"), "s")

    @property
    def velocity(self) -> pint.Quantity:
        """E / sqrt(eta zeta_mu), in um/h."""
        return _quantity(self.si("velocity"), "m/s").to("um/h")

    @property
    def stress(self) -> pint.Quantity:
        """E, in Pa."""
        return _quantity(self.E, "Pa")

    @property
    def area(self) -> pint.Quantity:
        """Cross-section pi d^2 / 4 that turns a tip stress into a force."""
        return _quantity(self.si("area"), "m**2").to("um**2")

    def force(self, load: float) -> pint.Quantity:
        """Tip force in pN of a dimensionless load ``load`` (stress ``load E`` times area)."""
        return _quantity(load * self.si("force"), "N").to("pN")

    def dimensionless_from(self, kind: str, value: str, what: str,
                           bare_is_dimensionless: bool = False) -> float:
        """The dimensionless value of a physical ``value`` of ``kind`` (``length``, ``time``,
        ``velocity``, ``stress``) given as text with its unit (``"10 um"``, ``"24 h"``), read
        by :func:`neurogel.units.parse_quantity` and divided by this scale (Eq. (15)).

        A bare number is refused (naming ``what`` and the unit to write) unless
        ``bare_is_dimensionless``: then it is already in the scales of Eq. (15).

        Examples
        --------
        >>> s = Scales.at(Dimensionless())
        >>> round(s.dimensionless_from("length", "4.472135955 um", "--l0"), 9)
        10.0
        >>> s.dimensionless_from("time", "2", "--t-end", bare_is_dimensionless=True)
        2.0
        """
        import pint

        from .units import DISPLAY_UNITS, SI_UNITS, parse_quantity

        if _is_number(value):
            if bare_is_dimensionless:
                return float(value)
            raise ParameterError(
                f"{what} needs a unit; got the bare number {value!r}: write e.g. "
                f"'{value} {DISPLAY_UNITS[kind]}' (with --dimensionless a bare number is read "
                "in the scales of Eq. (15))")
        q = parse_quantity(value, what)
        try:
            si = float(q.to(SI_UNITS[kind]).magnitude)
        except pint.errors.DimensionalityError:
            raise ParameterError(f"{what} given {q} with wrong units; expected a {kind}") \
                from None
        return si / self.si(kind)

    def load_from_force_pN(self, force_pN: float) -> float:
        """Dimensionless load of a tip force given as a number of pN (``F / (E pi d^2/4)``)."""
        return float(force_pN) / from_si("force", self.si("force"))

    def load_from_force(self, force: Any, what: str = "force") -> float:
        """Dimensionless load of a tip force: a quantity or a string such as ``"10 pN"``
        (read by :func:`neurogel.units.parse_quantity`; a string is checked against the
        force's range, :func:`check_range`); ``what`` names it in an error."""
        import pint

        from .units import parse_quantity

        text = isinstance(force, str)
        if text and _is_number(force):
            force = float(force)
        if isinstance(force, str):
            force = parse_quantity(force, what)
        if not isinstance(force, pint.Quantity) or force.dimensionless:
            raise ParameterError(
                f"{what} needs a unit; got the bare number {force!r}: write e.g. '{force} pN'")
        try:
            newtons = float(force.to("N").magnitude)
        except pint.errors.DimensionalityError:
            raise ParameterError(
                f"{what} given {force} with wrong units; expected a force") from None
        if text:
            check_range("force", from_si("force", newtons), what)
        return newtons / self.si("force")

    def to_physical(self, kind: str, value: float) -> pint.Quantity:
        """Convert a dimensionless ``value`` of ``kind`` (length/time/velocity/stress/force)."""
        if kind == "force":
            return self.force(value)
        try:
            scale = {"length": self.length, "time": self.time, "velocity": self.velocity,
                     "stress": self.stress}[kind]
        except KeyError:
            raise ParameterError(
                f"unknown kind {kind!r}; valid kinds are length, time, velocity, stress, force"
            ) from None
        return value * scale


def __getattr__(name: str) -> Any:
    # PAPER_PHYSICAL is built on first use, so that importing this module needs no pint
    if name == "PAPER_PHYSICAL":
        return _paper_physical()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _paper_physical() -> PhysicalParameters:
    """Physical defaults of Table I (``PAPER_PHYSICAL``); ``PAPER_PHYSICAL.to_dimensionless()``
    is :data:`neurogel.parameters.PAPER_DEFAULTS` (a=0.1, eps=1e-3, Qc=0.3, Qmu=0.03,
    vp=0.149, w=0.1, L/(2 l_c)=5.30)."""
    global _PAPER_PHYSICAL
    if _PAPER_PHYSICAL is None:
        _PAPER_PHYSICAL = PhysicalParameters()
    return _PAPER_PHYSICAL


_PAPER_PHYSICAL: PhysicalParameters | None = None
