"""The package's single pint unit registry."""

from __future__ import annotations

import pint

__all__ = ["ureg", "Quantity"]

ureg = pint.UnitRegistry()
ureg.formatter.default_format = "~P"
Quantity = ureg.Quantity
