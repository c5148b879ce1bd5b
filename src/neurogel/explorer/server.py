"""The local web server of the explorer (Bokeh server through :func:`panel.serve`).

It binds ``127.0.0.1`` unless another host is asked for, and accepts websocket connections
only from the address it prints (plus ``localhost`` on the same port and any origins given).

The page is served without Panel's ``Location`` component (the explorer keeps no state in the
URL).  When the browser reports its path, that component drops the document's cache of shared
stylesheet models; every pane updated afterwards is then sent a new, equal stylesheet list,
which makes BokehJS recompute the layout of the whole page.  Each pane would pay that once,
on its first update after the page loaded: the first control change answered in 330-480 ms
instead of about 130 ms (see the explorer section of ``benchmarks/RESULTS.md``).
"""

from __future__ import annotations

import socket
import sys
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .simulation import Backend

__all__ = ["serve", "free_port", "address"]


def free_port(host: str = "127.0.0.1") -> int:
    """A TCP port that is free on ``host`` now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


def address(host: str, port: int) -> str:
    """The URL of the page."""
    return f"http://{host}:{port}/"


def serve(host: str = "127.0.0.1", port: int = 5006, show: bool = False,
          allow_origins: Sequence[str] = (),
          backends: Mapping[str, Backend] | None = None) -> None:
    """Serve the explorer until interrupted, printing its address first.

    Parameters
    ----------
    host : str
        Interface to bind; ``127.0.0.1`` keeps the page local.
    port : int
        TCP port; 0 picks a free one.
    show : bool
        Open the page in the default browser.
    allow_origins : sequence of str
        Extra ``host:port`` origins allowed to open the websocket.
    backends : mapping of str to callable, optional
        Simulation backends offered by the page (default
        :data:`~neurogel.explorer.simulation.BACKENDS`), for embedding the explorer.
    """
    import panel as pn

    from .app import create_app

    if port == 0:
        port = free_port(host)
    origins = [f"{host}:{port}", f"127.0.0.1:{port}", f"localhost:{port}", *allow_origins]
    offered = None if backends is None else dict(backends)

    def page() -> object:  # a plain function: Panel calls it once per session
        return create_app(offered)

    server = pn.serve({"/": page}, address=host, port=port, show=False, start=False,
                      websocket_origin=origins, title="neurogel explorer", location=False)
    print(f"neurogel explorer serving at {address(host, port)}", flush=True)
    sys.stdout.flush()
    if show:
        import webbrowser

        webbrowser.open(address(host, port))
    try:
        server.io_loop.start()
    except KeyboardInterrupt:  # Ctrl-C ends the server quietly
        server.stop()
