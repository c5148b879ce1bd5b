"""Names of the axoplasm solver's choices, in a module light enough for the command line to list
them without loading numpy or the compiled stepper."""

from __future__ import annotations

__all__ = ["METHODS"]

#: Time integrators: the ESDIRK tableaus of :mod:`neurogel.engine.tableaus`.
METHODS = ("esdirk3", "trbdf2")
