"""The main job: draw every registered figure, compare with the paper, write the report.

A figure whose files exist and whose inputs (version, ``quick``, source) are unchanged since
the run recorded in ``manifest.json`` is reused unless ``force`` is set, and so are the
comparison table and the report's drug section while the source is unchanged; a figure that fails
is recorded with its error and does not stop the others.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .._version import __version__
from ..parameters import ParameterError

__all__ = ["ReproduceSummary", "reproduce"]


@dataclass(frozen=True)
class ReproduceSummary:
    """What one run of :func:`reproduce` did.

    Attributes
    ----------
    out : Path
        Output folder.
    report : Path
        The written ``report.html``.
    drawn, reused : int
        Figures drawn in this run and figures kept from an earlier run.
    failed : list of str
        Names of the figures that raised; their errors are in the manifest and the report.
    """

    out: Path
    report: Path
    drawn: int
    reused: int
    failed: list[str] = field(default_factory=list)


def reproduce(out: Path, only: Sequence[str] | None = None, quick: bool = False,
              force: bool = False,
              progress: Callable[[str, int], Any] | None = None) -> ReproduceSummary:
    """Draw the figures ``only`` (default: all) into ``out`` and write the report there.

    Parameters
    ----------
    out : Path
        Output folder; created if missing.
    only : sequence of str, optional
        Figure names; an unknown name raises :class:`ParameterError` listing the valid ones.
    quick : bool
        Reduced resolution.
    force : bool
        Redraw figures whose inputs are unchanged.
    progress : callable, optional
        Called as ``progress(stage, total)`` when a stage starts (``total`` steps) and
        ``progress(stage, 0)`` after each step of it; stages are ``"figures"``,
        ``"comparisons"`` and ``"drugs"``.
    """
    import matplotlib

    matplotlib.use("Agg")
    from . import manifest as mf
    from .figures import FIGURES
    from .figures.registry import save
    from .paper_comparison import Comparison, compare, row_keys
    from .report import find_errata, write_report

    names = list(only) if only else list(FIGURES)
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        raise ParameterError(f"unknown figure(s) {unknown}; valid names are {list(FIGURES)}")
    tick = progress or (lambda _stage, _n: None)
    start = time.perf_counter()
    old = mf.load(out)
    digest = mf.source_digest()
    kept = {n: {**e, "reused": True,
                "stale": e.get("key") != mf.figure_key(n, FIGURES[n].caption, quick, digest)}
            for n, e in old["figures"].items() if n in FIGURES and n not in names}
    manifest: dict[str, Any] = {"neurogel_version": __version__, "quick": quick,
                                "source_digest": digest, "figures": kept}
    drawn, failed = 0, []
    tick("figures", len(names))
    for name in names:
        spec = FIGURES[name]
        key = mf.figure_key(name, spec.caption, quick, digest)
        if not force and mf.is_fresh(old["figures"].get(name), key, out):
            manifest["figures"][name] = {**old["figures"][name], "reused": True, "stale": False}
        else:
            t0 = time.perf_counter()
            entry: dict[str, object] = {"caption": spec.caption, "quick": quick}
            try:
                paths = save(spec.make(quick), out, name)
                entry.update(key=key, files=[p.name for p in paths])
                drawn += 1
            except Exception as exc:  # one failed figure must not lose the others
                entry.update(files=[], error=f"{type(exc).__name__}: {exc}")
                failed.append(name)
            entry["seconds"] = round(time.perf_counter() - t0, 3)
            manifest["figures"][name] = entry
        mf.dump(manifest, out)
        tick("figures", 0)
    cached = old.get("comparisons", {})
    if not force and cached.get("source_digest") == digest and cached.get("rows"):
        rows = [Comparison(**r) for r in cached["rows"]]
    else:
        tick("comparisons", len(row_keys()))
        rows = compare(progress=lambda _key: tick("comparisons", 0))
    manifest["comparisons"] = {"source_digest": digest, "rows": [r.to_dict() for r in rows]}
    mf.dump(manifest, out)
    kept_drugs = old.get("drugs", {})
    if (not force and kept_drugs.get("source_digest") == digest
            and kept_drugs.get("quick") == quick and kept_drugs.get("html")):
        drugs = kept_drugs["html"]
    else:
        from .paper_comparison.trends import drug_report
        from .report import drug_section

        tick("drugs", 1)
        drugs = drug_section(drug_report(21 if quick else 41))
        tick("drugs", 0)
    manifest["drugs"] = {"source_digest": digest, "quick": quick, "html": drugs}
    mf.dump(manifest, out)
    report = write_report(out, manifest, rows, find_errata(), time.perf_counter() - start,
                          drugs)
    return ReproduceSummary(out=out, report=report, drawn=drawn,
                            reused=len(names) - drawn - len(failed), failed=failed)
