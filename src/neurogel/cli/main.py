"""Entry point: importing the command modules registers their commands on :data:`app`."""

from __future__ import annotations

from . import (  # noqa: F401  (registration by import)
    basic,
    explore,
    motors,
    neurite,
    protocol,
    reproduce,
    simulate,
    steady,
    sweep,
    traces,
    uq,
)
from .app import app

__all__ = ["app"]

if __name__ == "__main__":  # pragma: no cover
    app()
