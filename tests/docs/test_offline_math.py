"""The documentation loads no script from the network: MathJax is served from the site."""

from __future__ import annotations

from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]


def test_every_script_of_the_site_is_local():
    text = (ROOT / "mkdocs.yml").read_text()
    config = yaml.load(text, Loader=yaml.BaseLoader)  # BaseLoader: the !relative tag as text
    scripts = config["extra_javascript"]
    assert scripts and not [s for s in scripts if "://" in s]
    assert "javascripts/mathjax/tex-mml-chtml.js" in scripts
    assert "docs/hooks/mathjax_offline.py" in config["hooks"]
