"""neurogel: active-gel mechanics of neurite growth, collapse and stalling.

The model is that of Recho, Jerusalem and Goriely, *Growth, collapse, and stalling in a
mechanical model for neurite motility*: an elastic, growing microtubule core in frictional
contact with a viscous, contractile acto-myosin cortex, with a free tip moved by a Stefan
condition and pulled by a growth cone.
"""

import importlib
from typing import Any

from ._version import __version__
from .parameters import PAPER_DEFAULTS, Dimensionless, ParameterError
from .results import MESSAGES, State, Status

# the physical layer (pint and its unit registry, ~0.7 s to import) loads on first use, so
# that processes that only compute with dimensionless groups (sweep workers) start faster
_LAZY = {"PAPER_PHYSICAL": "physical", "PhysicalParameters": "physical", "Scales": "physical"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "__version__",
    "Dimensionless",
    "PAPER_DEFAULTS",
    "ParameterError",
    "PhysicalParameters",
    "PAPER_PHYSICAL",
    "Scales",
    "State",
    "Status",
    "MESSAGES",
]
