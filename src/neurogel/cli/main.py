"""Entry point: importing the command modules registers their commands on :data:`app`."""

from __future__ import annotations

from . import basic, neurite, reproduce, sweep  # noqa: F401  (registration by import)
from . import explore  # noqa: F401  (explore)
from . import uq  # noqa: F401  (uq, sensitivity, fit)
from . import simulate  # noqa: F401  (simulate)
from . import steady  # noqa: F401  (velocity, stability)
from . import motors  # noqa: F401  (motors simulate|static|wave|stability|phase)
from .app import app

__all__ = ["app"]

if __name__ == "__main__":  # pragma: no cover
    app()
