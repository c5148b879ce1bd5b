"""The manifest of a reproduction run: what was drawn, from which inputs, and when.

``neurogel reproduce`` writes ``manifest.json`` beside the figures.  Each figure entry carries
a *key*, a digest of everything the drawing depends on: the package version, the ``quick``
flag, the figure's name and caption, and the source of the computing modules of the package
(:func:`source_digest`).  A later run reuses a figure whose files exist and whose key is
unchanged (:func:`is_fresh`), so an interrupted run resumes where it stopped and a run after a
code change redraws everything; ``--force`` redraws regardless.
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from .._version import __version__

__all__ = ["MANIFEST_NAME", "source_digest", "figure_key", "is_fresh", "load", "dump"]

MANIFEST_NAME = "manifest.json"

#: Parts of the package that present results but compute none: changing them keeps figures.
_PRESENTATION = ("cli", "explorer", "reproduce/report.py", "reproduce/manifest.py",
                 "reproduce/paper_comparison", "reproduce/run.py")


def source_digest(package_dir: Path | None = None) -> str:
    """SHA-256 of the source of the package's computing modules.

    Every ``*.py`` file under the package directory counts, except the presentation layers
    listed in ``_PRESENTATION`` (command line, explorer, report, this module).

    Examples
    --------
    >>> len(source_digest())
    64
    """
    root = Path(__file__).parents[1] if package_dir is None else Path(package_dir)
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        rel = path.relative_to(root)
        if any(rel.as_posix() == part or rel.as_posix().startswith(part + "/")
               for part in _PRESENTATION):
            continue
        h.update(rel.as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def figure_key(name: str, caption: str, quick: bool, digest: str | None = None) -> str:
    """Digest identifying the inputs of one figure.

    Parameters
    ----------
    name, caption
        The figure's registry entry (:class:`neurogel.reproduce.figures.registry.FigureSpec`).
    quick
        Whether it is drawn at reduced resolution.
    digest
        :func:`source_digest`, computed when not given.

    Examples
    --------
    >>> figure_key("fig3", "c", True, "0") == figure_key("fig3", "c", False, "0")
    False
    """
    payload = {"version": __version__, "name": name, "caption": caption, "quick": bool(quick),
               "source": source_digest() if digest is None else digest}
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()


def is_fresh(entry: dict[str, Any] | None, key: str, outdir: Path) -> bool:
    """True when a manifest ``entry`` has the same ``key`` and all its files exist in ``outdir``.

    Examples
    --------
    >>> is_fresh(None, "k", Path("."))
    False
    """
    if not entry or entry.get("key") != key:
        return False
    files = entry.get("files") or []
    return bool(files) and all((Path(outdir) / f).is_file() for f in files)


def load(outdir: Path) -> dict[str, Any]:
    """The manifest in ``outdir``, or an empty one when it is missing or unreadable."""
    path = Path(outdir) / MANIFEST_NAME
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return {"figures": {}}
    if not isinstance(data, dict) or not isinstance(data.get("figures"), dict):
        return {"figures": {}}
    return data


def dump(manifest: dict[str, Any], outdir: Path) -> Path:
    """Write ``manifest`` as ``outdir/manifest.json``; return the path."""
    path = Path(outdir) / MANIFEST_NAME
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(manifest, indent=2, default=str) + "\n")
    return path
