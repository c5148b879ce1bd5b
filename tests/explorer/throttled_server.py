"""Serve the explorer with a throttled free-boundary backend, for the cancellation test.

``python tests/explorer/throttled_server.py PORT``: the real solver, with a pause after each
progress report so that a run lasts long enough to be cancelled from the browser.
"""

from __future__ import annotations

import sys
import time

from neurogel.explorer.server import serve
from neurogel.explorer.simulation import BACKENDS, pde_backend


def throttled(request, report, stopped):  # type: ignore[no-untyped-def]
    """:func:`pde_backend` pausing 0.2 s after each progress report."""

    def slow_report(fraction, outcome):  # type: ignore[no-untyped-def]
        report(fraction, outcome)
        time.sleep(0.2)

    return pde_backend(request, slow_report, stopped)


if __name__ == "__main__":
    serve(port=int(sys.argv[1]), backends={"throttled free boundary": throttled, **BACKENDS})
