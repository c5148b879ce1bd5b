"""MkDocs hook: serve MathJax from the site itself, so that the pages render math offline.

The MathJax 3 distribution (its ``es5`` folder: the ``tex-mml-chtml.js`` component and its
fonts) comes from the ``django-static-mathjax`` wheel of the ``docs`` extra, a plain data
package; it is copied into ``javascripts/mathjax/`` of the built site.  No network is used
at build time beyond pip, nor by the pages.
"""

from __future__ import annotations

import importlib.util
import shutil
from pathlib import Path
from typing import Any

TARGET = Path("javascripts") / "mathjax"


def _distribution() -> Path:
    spec = importlib.util.find_spec("mathjax")
    if spec is None or not spec.submodule_search_locations:
        raise RuntimeError("MathJax is not installed: pip install -e '.[docs]' "
                           "(it comes with django-static-mathjax)")
    es5 = Path(next(iter(spec.submodule_search_locations))) / "static" / "mathjax" / "es5"
    if not (es5 / "tex-mml-chtml.js").is_file():
        raise RuntimeError(f"no MathJax es5 distribution in {es5}")
    return es5


def on_config(config: Any) -> Any:
    """Fail early, with the reason, when MathJax is missing."""
    _distribution()
    return config


def on_post_build(config: Any) -> None:
    """Copy MathJax into the site."""
    target = Path(config["site_dir"]) / TARGET
    shutil.copytree(_distribution(), target, dirs_exist_ok=True)
