"""MkDocs hooks: the generated CLI reference, and docstring cross-reference roles.

* the marker ``{{ cli_reference }}`` is replaced with the reference of every command,
  generated at build time from the typer application itself, so the page always lists the
  commands, options and defaults of the installed package;
* the roles of the docstrings (``:class:`X```, ``:func:`f```...) are shown as plain code in
  the rendered API pages.
"""

from __future__ import annotations

import html
import re
from typing import Any

MARKER = "{{ cli_reference }}"
_ROLE = re.compile(r":(?:class|func|meth|mod|data|attr|exc|obj):(?=<code>)")


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def _code(text: str) -> str:
    """Inline code safe inside a Markdown table (a ``|`` would split the cell)."""
    return "<code>" + html.escape(" ".join(text.split())).replace("|", "&#124;") + "</code>"


def _command_markdown(cmd: Any, ctx: Any, path: str, level: int) -> list[str]:
    """Markdown for one command (and, for a group, its subcommands)."""
    lines = [f"{'#' * level} `{path}`", ""]
    if cmd.help:
        lines += [cmd.help.strip(), ""]
    lines += ["```text", cmd.get_usage(ctx), "```", ""]
    rows = []
    for param in cmd.params:
        if param.param_type_name == "argument":
            rows.append((_code(param.name.upper()), "(argument)"))
            continue
        record = param.get_help_record(ctx)
        if record is not None:
            rows.append((_code(record[0]), record[1] or ""))
    if rows:
        lines += ["| option | meaning |", "|---|---|"]
        lines += [f"| {o} | {_cell(h)} |" for o, h in rows]
        lines.append("")
    for name in getattr(cmd, "commands", {}):
        sub = cmd.commands[name]
        if sub.hidden:
            continue
        sub_ctx = sub.context_class(sub, info_name=name, parent=ctx)
        lines += _command_markdown(sub, sub_ctx, f"{path} {name}", min(level + 1, 4))
    return lines


def cli_reference() -> str:
    """Markdown reference of ``neurogel`` and all its commands."""
    import typer

    from neurogel.cli.main import app

    group = typer.main.get_command(app)
    ctx = group.context_class(group, info_name="neurogel")
    lines: list[str] = []
    for name in group.commands:
        sub = group.commands[name]
        if sub.hidden:
            continue
        lines += _command_markdown(sub, sub.context_class(sub, info_name=name, parent=ctx),
                                   f"neurogel {name}", 2)
    return "\n".join(lines)


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    """MkDocs event: expand the marker on the page that carries it."""
    if MARKER in markdown:
        return markdown.replace(MARKER, cli_reference())
    return markdown


def on_page_content(html_text: str, page: Any, config: Any, files: Any) -> str:
    """MkDocs event: drop the docstring roles in front of inline code."""
    return _ROLE.sub("", html_text)
