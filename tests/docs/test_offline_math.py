"""The documentation loads no script from the network: MathJax is served from the site."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]


def test_every_script_of_the_site_is_local():
    text = (ROOT / "mkdocs.yml").read_text()
    config = yaml.load(text, Loader=yaml.BaseLoader)  # BaseLoader: the !relative tag as text
    scripts = config["extra_javascript"]
    assert scripts and not [s for s in scripts if "://" in s]
    assert "javascripts/mathjax/tex-mml-chtml.js" in scripts
    assert "docs/hooks/mathjax_offline.py" in config["hooks"]


def test_the_theme_loads_no_web_font():
    config = yaml.load((ROOT / "mkdocs.yml").read_text(), Loader=yaml.BaseLoader)
    assert config["theme"]["font"] == "false"


def test_the_hook_finds_mathjax():
    import importlib.util

    if importlib.util.find_spec("mathjax") is None:
        pytest.skip("MathJax comes with the docs extra (pip install -e '.[docs]'), not the "
                    "test extra")
    spec = importlib.util.spec_from_file_location("mathjax_offline",
                                                  ROOT / "docs/hooks/mathjax_offline.py")
    hook = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hook)
    assert (hook._distribution() / "tex-mml-chtml.js").is_file()
