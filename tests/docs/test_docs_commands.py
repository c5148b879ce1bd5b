"""Every ``neurogel`` command line quoted in the README, the docs and the examples names a
command and options that exist, so the pages cannot drift from the CLI."""

from __future__ import annotations

import json
import re
import shlex
from pathlib import Path
from typing import Any

import pytest
import typer

from neurogel.cli.main import app

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]

#: A quoted command: ``neurogel`` then the rest of the line (or of the inline code span).
_LINE = re.compile(r"(?:^|[`$\s(])neurogel ((?:[a-z][a-z-]*)(?: [^`\n#|]*)?)")


def _tree() -> Any:
    """The click group of the app (typer's own click types: duck-typed below)."""
    return typer.main.get_command(app)


def _commands(text: str) -> list[str]:
    out = []
    joined = re.sub(r"\\\n\s*", " ", text)  # shell line continuations
    joined = re.sub(r"\s(?:&&|;|>|2>)\s", "\n", joined)  # one command per shell statement
    for m in _LINE.finditer(joined):
        out.append(m.group(1).strip())
    return out


def _resolve(tree: Any, words: list[str]) -> tuple[Any, list[str]]:
    command = tree
    rest = list(words)
    while hasattr(command, "commands") and rest and not rest[0].startswith("-"):
        sub = command.commands.get(rest[0])
        if sub is None:
            return None, rest
        command, rest = sub, rest[1:]
    return command, rest


def _options(command: Any) -> set[str]:
    names = {"--help"}
    for param in command.params:
        names.update(o for o in getattr(param, "opts", []) + getattr(param, "secondary_opts", [])
                     if o.startswith("-"))
    return names


def _quoted() -> list[tuple[str, str]]:
    found = []
    for page in PAGES:
        for line in _commands(page.read_text(encoding="utf-8")):
            found.append((str(page.relative_to(ROOT)), line))
    return found


QUOTED = _quoted()


def test_the_pages_quote_commands():
    assert len(QUOTED) >= 40
    assert any(page == "README.md" for page, _ in QUOTED)


def test_every_quoted_command_and_option_exists():
    tree = _tree()
    wrong = []
    for page, line in QUOTED:
        try:
            words = shlex.split(line, comments=True)
        except ValueError:  # an unbalanced quote in prose: the words up to it
            words = line.split()
        command, rest = _resolve(tree, words)
        if command is None:
            # prose such as "neurogel is ..." or a command in a sentence: only flag words
            # that look like a subcommand call (followed by an option)
            if len(rest) > 1 and rest[1].startswith("--"):
                wrong.append((page, line, f"no command {rest[0]!r}"))
            continue
        known = _options(command)
        for word in rest:
            if word.startswith("--"):
                option = word.split("=", 1)[0]
                if option not in known:
                    wrong.append((page, line, f"no option {option}"))
    assert wrong == []


@pytest.mark.parametrize("name", sorted(_tree().commands))
def test_the_top_level_help_lists_every_command_on_one_line(name):
    from typer.testing import CliRunner

    result = CliRunner().invoke(app, ["--help"], terminal_width=200)
    assert result.exit_code == 0
    line = re.search(rf"^\W*{re.escape(name)}\s+(.*)$", result.output, re.M)
    assert line, result.output
    # the short help is the first sentence: no abbreviation ("Fig.", "Eq.") may cut it
    short = line.group(1).strip()
    assert not re.search(r"\b(Fig|Eq|Eqs|Sec|cf|e\.g|i\.e)\.$", short), short


def test_the_simulate_howto_quotes_its_own_run():
    """docs/howto/simulate.md's first command, run: the velocity and decision time the page
    quotes are this run's (they had drifted: t = 1600 quoted, 860 run)."""
    from typer.testing import CliRunner

    page = (ROOT / "docs/howto/simulate.md").read_text()
    command = next(line for page_name, line in QUOTED
                   if page_name == "docs/howto/simulate.md" and line.startswith("simulate "))
    words = [w for w in shlex.split(command)
             if not w.startswith("run.") and w not in ("--out", "--plot")]
    result = CliRunner().invoke(app, [*words, "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert f"velocity {out['velocity']:.3g}" in page
    assert f"decided at \\(t = {out['decision_time']:.4g}\\)" in page
