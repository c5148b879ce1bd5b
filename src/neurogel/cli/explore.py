"""Command ``explore``: serve the interactive explorer locally."""

from __future__ import annotations

import socket
from typing import Annotated

import typer

from .app import app
from .exits import fail
from .options import warn_public


@app.command()
def explore(
    port: Annotated[int, typer.Option("--port", help="TCP port (0: a free one).", min=0,
                                      max=65535)] = 5006,
    host: Annotated[str, typer.Option(
        "--host", help="Interface to bind; other than 127.0.0.1 exposes the page to the "
        "network.")] = "127.0.0.1",
    show: Annotated[bool, typer.Option("--show", help="Open the page in a browser.")] = False,
    allow_origin: Annotated[list[str] | None, typer.Option(
        "--allow-origin", help="Extra host:port allowed to connect (repeatable).")] = None,
) -> None:
    """Serve the interactive explorer (Panel) on 127.0.0.1 and print its address."""
    from ..explorer.server import serve

    _check_address(host, port)
    warn_public("--host", host, "the explorer")
    try:
        serve(host=host, port=port, show=show, allow_origins=allow_origin or ())
    except OSError as exc:
        fail(f"--host {host} --port {port}: cannot listen there ({exc})")


def _check_address(host: str, port: int) -> None:
    """Refuse, naming the option, a host that does not resolve or a port already in use."""
    try:
        infos = socket.getaddrinfo(host, port, type=socket.SOCK_STREAM)
    except OSError as exc:
        fail(f"--host {host!r} is not an address of this machine ({exc})")
    family, kind, proto, _, where = infos[0]
    with socket.socket(family, kind, proto) as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind(where)
        except OSError as exc:
            fail(f"--host {host} --port {port}: cannot listen there ({exc.strerror or exc}); "
                 "choose another --port (0 picks a free one)")
