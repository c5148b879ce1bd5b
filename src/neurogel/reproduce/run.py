"""The main job: draw every registered figure, compare with the paper, write the report.

A figure whose files exist and whose inputs (version, ``quick``, source) are unchanged since
the run recorded in ``manifest.json`` is reused unless ``force`` is set, and so are the
comparison table and the report's drug section while the source is unchanged; a figure that fails
is recorded with its error and does not stop the others.  The figures are drawn on a pool of
processes (:mod:`neurogel.reproduce.pool`), the costliest first, while this process computes
the table and the drug section (first compiling the time solver's kernels when a figure needs
them: that figure is drawn once they are compiled); each figure is recorded in the manifest as
soon as it is done, so an interrupted run resumes with the figures still missing.
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Future, wait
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
              progress: Callable[[str, int], Any] | None = None,
              workers: int | None = None) -> ReproduceSummary:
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
    workers : int, optional
        Processes drawing figures at the same time (:mod:`neurogel.reproduce.pool`), the
        costliest first, while this process computes the table and the drug section;
        default: every core.  With 1 everything runs here, one after the other.  The files
        and values do not depend on it.
    """
    from ..neurite.whole import shared_solves
    from . import manifest as mf
    from .figures import FIGURES
    from .paper_comparison import Comparison, compare, row_keys
    from .pool import Drawn, draw, figure_pool, submit_figures
    from .report import find_errata, write_report

    names = list(only) if only else list(FIGURES)
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        raise ParameterError(f"unknown figure(s) {unknown}; valid names are {list(FIGURES)}")
    if workers is not None and workers < 1:
        raise ParameterError(f"workers must be a positive integer, got {workers!r}")
    tick = progress or (lambda _stage, _n: None)
    start = time.perf_counter()
    old = mf.load(out)
    digest = mf.source_digest()
    keys = {n: mf.figure_key(n, FIGURES[n].caption, quick, digest) for n in FIGURES}
    kept = {n: {**e, "reused": True, "stale": e.get("key") != keys[n]}
            for n, e in old["figures"].items() if n in FIGURES and n not in names}
    manifest: dict[str, Any] = {"neurogel_version": __version__, "quick": quick,
                                "source_digest": digest, "figures": dict(kept)}
    todo = [n for n in names if force or not mf.is_fresh(old["figures"].get(n), keys[n], out)]
    # the costliest first (the last run's time, else the registered estimate): the figures
    # drawn last are then the short ones and the processes finish together
    todo.sort(key=lambda n: -float(old["figures"].get(n, {}).get("seconds", FIGURES[n].cost)))
    lock = threading.Lock()
    failed: list[str] = []
    stopping = threading.Event()

    def record(d: Drawn | None) -> None:
        if d is None or stopping.is_set():  # cancelled, or ended by a Ctrl-C
            return
        entry: dict[str, object] = {"caption": FIGURES[d.name].caption, "quick": quick}
        if d.error is None:
            entry.update(key=keys[d.name], files=d.files)
        else:
            entry.update(files=[], error=d.error)
        entry["seconds"] = d.seconds
        with lock:
            if d.error is not None:
                failed.append(d.name)
            manifest["figures"][d.name] = entry
            mf.dump(manifest, out)
            tick("figures", 0)

    out.mkdir(parents=True, exist_ok=True)
    tick("figures", len(names))
    for name in names:
        if name not in todo:
            manifest["figures"][name] = {**old["figures"][name], "reused": True, "stale": False}
            mf.dump(manifest, out)
            tick("figures", 0)
    cached = old.get("comparisons", {})
    rows = ([Comparison(**r) for r in cached["rows"]]
            if not force and cached.get("source_digest") == digest and cached.get("rows")
            else None)
    kept_drugs = old.get("drugs", {})
    drugs = (kept_drugs["html"] if (not force and kept_drugs.get("source_digest") == digest
                                    and kept_drugs.get("quick") == quick
                                    and kept_drugs.get("html")) else None)

    def table() -> None:
        with shared_solves():  # the trends and the drug section meet at the same states
            _table()

    def _table() -> None:
        nonlocal rows, drugs
        if rows is None:
            tick("comparisons", len(row_keys()))
            rows = compare(progress=lambda _key: tick("comparisons", 0))
        with lock:
            manifest["comparisons"] = {"source_digest": digest,
                                       "rows": [r.to_dict() for r in rows]}
            mf.dump(manifest, out)
        if drugs is None:
            from .paper_comparison.trends import drug_report
            from .report import drug_section

            tick("drugs", 1)
            drugs = drug_section(drug_report(21 if quick else 41))
            tick("drugs", 0)
        with lock:
            manifest["drugs"] = {"source_digest": digest, "quick": quick, "html": drugs}
            mf.dump(manifest, out)

    n_proc = min(workers or os.cpu_count() or 1, len(todo))
    if n_proc <= 1:
        for name in todo:
            record(draw(name, quick, out))
        table()
    else:
        # each figure is recorded as it is done (callbacks of the pool's thread); leaving the
        # pool joins that thread, so every figure is recorded after it
        with figure_pool(n_proc) as pool:
            try:
                futures = submit_figures(pool, todo, quick, out,
                                         lambda name, f: record(_outcome(f, name)))
                table()
                wait(futures)
            except BaseException:
                stopping.set()
                raise
    # the report lists the figures in the order of a run drawing them one after the other
    manifest["figures"] = {**kept, **{n: manifest["figures"][n] for n in names}}
    mf.dump(manifest, out)
    report = write_report(out, manifest, rows, find_errata(), time.perf_counter() - start,
                          drugs)
    return ReproduceSummary(out=out, report=report, drawn=len(todo) - len(failed),
                            reused=len(names) - len(todo), failed=failed)


def _outcome(fut: Future[Any], name: str) -> Any:
    """The :class:`~neurogel.reproduce.pool.Drawn` of the finished drawing of ``name``;
    ``None`` when it was cancelled; a worker that died gives the figure its error."""
    from .pool import Drawn

    if fut.cancelled():
        return None
    exc = fut.exception()
    return fut.result() if exc is None else Drawn(name, error=f"{type(exc).__name__}: {exc}")
