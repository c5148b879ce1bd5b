"""The documentation site's sources: navigation, API targets, snippets and the CLI reference.

The site itself is built with ``mkdocs build --strict`` by ``.ci/run``; these checks catch the
usual breakages (a page dropped from the tree, a module renamed, an example moved, a command
missing from the reference) in the test suite, without building.
"""

from __future__ import annotations

import importlib
import importlib.util
import re
from pathlib import Path

import pytest
import typer

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"


def _nav_pages(node) -> list[str]:
    if isinstance(node, str):
        return [node]
    if isinstance(node, list):
        return [p for item in node for p in _nav_pages(item)]
    if isinstance(node, dict):
        return [p for value in node.values() for p in _nav_pages(value)]
    return []


@pytest.fixture(scope="module")
def config() -> dict:
    yaml = pytest.importorskip("yaml")

    class Loader(yaml.SafeLoader):
        """Reads MkDocs' own tags (``!relative``) as plain values."""

    Loader.add_multi_constructor("!", lambda loader, suffix, node: loader.construct_scalar(node))
    return yaml.load((ROOT / "mkdocs.yml").read_text(), Loader=Loader)


def _markdown_pages() -> list[Path]:
    return [p for p in DOCS.rglob("*.md") if "hooks" not in p.parts]


def test_every_nav_entry_exists_and_every_page_is_in_the_nav(config):
    pages = _nav_pages(config["nav"])
    assert len(pages) == len(set(pages))
    missing = [p for p in pages if not (DOCS / p).is_file()]
    assert missing == []
    orphans = sorted(str(p.relative_to(DOCS)) for p in _markdown_pages()
                     if str(p.relative_to(DOCS)) not in pages)
    assert orphans == []
    assert "errata.md" in pages and "benchmarks.md" in pages and "cli.md" in pages


def test_api_targets_import():
    targets = {m for p in _markdown_pages()
               for m in re.findall(r"^::: ([\w.]+)", p.read_text(), flags=re.M)}
    assert "neurogel.reproduce.report" in targets and "neurogel.parameters" in targets
    for target in sorted(targets):
        importlib.import_module(target)


def test_snippets_exist_and_every_example_is_shown():
    included = {s for p in _markdown_pages()
                for s in re.findall(r'--8<-- "([^"]+)"', p.read_text())}
    assert all((ROOT / s).is_file() for s in included), included
    assert "benchmarks/RESULTS.md" in included
    examples = {f"examples/{p.name}" for p in (ROOT / "examples").glob("*.py")}
    assert examples <= included


def _hook():
    spec = importlib.util.spec_from_file_location("cli_reference", DOCS / "hooks" /
                                                  "cli_reference.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_cli_reference_lists_every_command_and_option():
    from neurogel.cli.main import app

    hook = _hook()
    text = hook.cli_reference()
    group = typer.main.get_command(app)
    for name, cmd in group.commands.items():
        if cmd.hidden:
            continue
        assert f"## `neurogel {name}`" in text
        for param in cmd.params:
            if param.param_type_name == "option" and not param.hidden:
                assert param.opts[0] in text, (name, param.opts)
    assert "<code>--route &lt;eps0&#124;metamodel&#124;full&#124;simulation&gt;</code>" in text
    page = hook.on_page_markdown(f"# CLI\n\n{hook.MARKER}\n", None, None, None)
    assert hook.MARKER not in page and "neurogel reproduce" in page
    assert hook.on_page_markdown("no marker", None, None, None) == "no marker"


def test_docstring_roles_are_dropped_in_rendered_pages():
    hook = _hook()
    rendered = "see :class:<code>Grid</code> and :meth:<code>Grid.params</code>; a:b stays"
    assert hook.on_page_content(rendered, None, None, None) == (
        "see <code>Grid</code> and <code>Grid.params</code>; a:b stays")
