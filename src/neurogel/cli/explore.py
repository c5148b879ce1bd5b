"""Command ``explore``: serve the interactive explorer locally."""

from __future__ import annotations

from typing import Annotated

import typer

from .app import app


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

    serve(host=host, port=port, show=show, allow_origins=allow_origin or ())
