"""Names of the axoplasm solver's choices, in a module light enough for the command line to list
them without loading numpy or the compiled stepper."""

from __future__ import annotations

from ..engine.options import METHODS

__all__ = ["METHODS"]
