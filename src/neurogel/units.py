"""The package's single pint unit registry, and the display units of every output.

Importing pint costs about half a second (it probes dask, babel and uncertainties), so the
registry is built on first use: ``from neurogel.units import ureg`` or ``Quantity`` builds it,
while the closed-form commands, which only scale numbers, never pay for it.  Those scalings
use :data:`DISPLAY_UNITS` and :func:`from_si`, which are checked against pint in the tests.
"""

from __future__ import annotations

import functools
import math
import re
from typing import Any

__all__ = [  # noqa: F822  (ureg and Quantity are built on first use by __getattr__)
    "ureg", "Quantity", "DISPLAY_UNITS", "SI_UNITS", "from_si", "registry", "parse_quantity",
    "MAX_QUANTITY_CHARS",
]

#: Units in which results are shown and written, per kind of quantity (UDUNITS spelling).
DISPLAY_UNITS: dict[str, str] = {
    "length": "um",
    "time": "h",
    "velocity": "um/h",
    "stress": "Pa",
    "force": "pN",
    "area": "um^2",
}

#: SI unit of each kind (the units of Table I).
SI_UNITS: dict[str, str] = {
    "length": "m", "time": "s", "velocity": "m/s", "stress": "Pa", "force": "N", "area": "m^2",
}

#: Factor from the SI unit to the display unit of each kind.
_FROM_SI: dict[str, float] = {
    "length": 1e6,
    "time": 1.0 / 3600.0,
    "velocity": 1e6 * 3600.0,
    "stress": 1.0,
    "force": 1e12,
    "area": 1e12,
}


def from_si(kind: str, value: Any) -> Any:
    """Convert ``value`` of ``kind`` from its SI unit to :data:`DISPLAY_UNITS` (no pint).

    Examples
    --------
    >>> from_si("velocity", 1.5e-7)
    540.0
    >>> from_si("time", 7200.0)
    2.0
    """
    try:
        return value * _FROM_SI[kind]
    except KeyError:
        raise KeyError(f"unknown kind {kind!r}; valid kinds are {sorted(_FROM_SI)}") from None


#: Longest quantity text read (a number, its exponent and a unit fit in far less).
MAX_QUANTITY_CHARS = 100

_NUMBER = re.compile(r"\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d{1,4})?)\s*(.*?)\s*")
#: One unit name of the registry with an optional small integer power (``m**2``, ``um^-1``).
_FACTOR = re.compile(r"([^\W\d_]\w*)(?:(?:\*\*|\^)(-?[1-4]))?")
_SEPARATOR = re.compile(r"\s*([*/])\s*|\s+")


def parse_quantity(text: str, what: str) -> Any:
    """Read ``text``, a number and a unit of the registry, into a quantity; nothing evaluated.

    The grammar is a decimal number with an optional exponent (``10``, ``-2.5``, ``1e-3``),
    then a unit: names of the registry (prefixed or plural: ``um``, ``pN``, ``hours``)
    joined by ``*``, ``/`` or a space, each with an optional power from -4 to 4 (``m**2``,
    ``um^2``).  No arithmetic on numbers, no parentheses, no powers of numbers: ``1/0 pN``,
    ``10**400 pN`` and ``(1 pN`` are refused, never computed.  A number alone is a
    dimensionless quantity; a unit without a number is refused.

    Parameters
    ----------
    text : str
        The text as the user gave it (at most :data:`MAX_QUANTITY_CHARS` characters).
    what : str
        The option, key or parameter it was given to, named in the error.

    Raises
    ------
    ParameterError
        Naming ``what``, the text and the expected form.

    Examples
    --------
    >>> parse_quantity("15 um", "L")
    <Quantity(15, 'micrometer')>
    >>> parse_quantity("5e14 Pa*s/m**2", "zeta_c").to("Pa*s/m**2").magnitude
    500000000000000.0
    >>> parse_quantity("10**400 pN", "--force")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    neurogel.parameters.ParameterError: --force: cannot read '10**400 pN' as a quantity: ...
    """
    from .parameters import ParameterError

    def refuse(reason: str) -> ParameterError:
        shown = text if len(text) <= 40 else text[:37] + "..."
        return ParameterError(f"{what}: cannot read {shown!r} as a quantity: {reason}; write "
                              "a number and a unit, e.g. '10 pN', '1.5e-5 m' or '20 um/min'")

    if not isinstance(text, str):
        raise ParameterError(f"{what}: expected a text with a unit, got {text!r}")
    if len(text) > MAX_QUANTITY_CHARS:
        raise refuse(f"longer than {MAX_QUANTITY_CHARS} characters")
    number = _NUMBER.fullmatch(text)
    if number is None:
        raise refuse("a unit alone is not read as 1: give its number"
                     if text.strip()[:1].isalpha() else "it does not start with a number")
    digits = number.group(1)
    magnitude = int(digits) if re.fullmatch(r"[+-]?\d+", digits) else float(digits)
    if not math.isfinite(magnitude):
        raise refuse("the number is not finite")
    rest = number.group(2)
    reg = registry()
    unit = reg.Unit("dimensionless")
    position, power_sign = 0, 1
    while position < len(rest):
        factor = _FACTOR.match(rest, position)
        if factor is None:
            raise refuse(f"unexpected {rest[position:position + 10]!r}")
        name, power = factor.group(1), int(factor.group(2) or 1)
        try:
            unit = unit * reg.Unit(name) ** (power_sign * power)
        except (AttributeError, KeyError, ValueError, TypeError, LookupError):
            raise refuse(f"{name!r} is not a unit") from None
        position = factor.end()
        if position == len(rest):
            break
        sep = _SEPARATOR.match(rest, position)
        if sep is None or sep.end() == len(rest):
            raise refuse(f"unexpected {rest[position:position + 10]!r}")
        power_sign = -1 if sep.group(1) == "/" else 1
        position = sep.end()
    return reg.Quantity(magnitude, unit)


@functools.cache
def registry() -> Any:
    """The unit registry (built once, on first use)."""
    import pint

    reg = pint.UnitRegistry()
    reg.formatter.default_format = "~P"
    return reg


def __getattr__(name: str) -> Any:
    if name == "ureg":
        return registry()
    if name == "Quantity":
        return registry().Quantity
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
