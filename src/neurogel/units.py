"""The package's single pint unit registry, and the display units of every output.

Importing pint costs about half a second (it probes dask, babel and uncertainties), so the
registry is built on first use: ``from neurogel.units import ureg`` or ``Quantity`` builds it,
while the closed-form commands, which only scale numbers, never pay for it.  Those scalings
use :data:`DISPLAY_UNITS` and :func:`from_si`, which are checked against pint in the tests.
"""

from __future__ import annotations

import functools
from typing import Any

__all__ = [  # noqa: F822  (ureg and Quantity are built on first use by __getattr__)
    "ureg", "Quantity", "DISPLAY_UNITS", "SI_UNITS", "from_si", "registry",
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
