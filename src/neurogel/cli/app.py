"""The typer application that every command module registers on."""

from __future__ import annotations

import typer

app = typer.Typer(
    name="neurogel",
    help="Mechanics of neurite growth: collapse, static and motile states (Recho et al.).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
)
