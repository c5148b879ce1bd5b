"""``neurogel reproduce``: the main job, drawing every registered figure of the paper."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import typer
from rich.progress import Progress

from .._version import __version__
from .app import app


@app.command()
def reproduce(
    out: Annotated[Path, typer.Option("--out", help="Output folder.")] = Path("neurogel-output"),
    only: Annotated[list[str] | None, typer.Option("--only", help="Figure name(s).")] = None,
    quick: Annotated[bool, typer.Option("--quick", help="Reduced resolution.")] = False,
    force: Annotated[bool, typer.Option("--force", help="Redraw figures whose inputs are "
                                        "unchanged.")] = False,
) -> None:
    """Reproduce the paper's figures as PNG and PDF into --out (default ./neurogel-output),
    then write the self-contained report report.html beside them.

    A figure whose files exist and whose inputs (version, --quick, source) are unchanged since
    the run recorded in manifest.json is reused; --force redraws it.
    """
    import matplotlib

    matplotlib.use("Agg")
    from ..figures import FIGURES
    from ..figures.registry import save

    names = list(only) if only else list(FIGURES)
    unknown = [n for n in names if n not in FIGURES]
    if unknown:
        typer.echo(f"error: unknown figure(s) {unknown}; valid names are {list(FIGURES)}",
                   err=True)
        raise typer.Exit(2)
    from .. import manifest as mf
    from ..paper_comparison import Comparison, compare, row_keys
    from ..report import find_errata, write_report

    start = time.perf_counter()
    old = mf.load(out)
    digest = mf.source_digest()
    kept = {n: {**e, "reused": True,
                "stale": e.get("key") != mf.figure_key(n, FIGURES[n].caption, quick, digest)}
            for n, e in old["figures"].items() if n in FIGURES and n not in names}
    manifest = {"neurogel_version": __version__, "quick": quick, "source_digest": digest,
                "figures": kept}
    drawn, failed = 0, []
    with Progress() as progress:
        task = progress.add_task("reproducing figures", total=len(names))
        for name in names:
            spec = FIGURES[name]
            key = mf.figure_key(name, spec.caption, quick, digest)
            if not force and mf.is_fresh(old["figures"].get(name), key, out):
                manifest["figures"][name] = {**old["figures"][name], "reused": True,
                                             "stale": False}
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
            progress.advance(task)
        cached = old.get("comparisons", {})
        if not force and cached.get("source_digest") == digest and cached.get("rows"):
            rows = [Comparison(**r) for r in cached["rows"]]
        else:
            check = progress.add_task("comparing with the paper", total=len(row_keys()))
            rows = compare(progress=lambda _key: progress.advance(check))
        manifest["comparisons"] = {"source_digest": digest, "rows": [r.to_dict() for r in rows]}
        mf.dump(manifest, out)
    report = write_report(out, manifest, rows, find_errata(), time.perf_counter() - start)
    typer.echo(f"wrote {drawn} figure(s), reused {len(names) - drawn - len(failed)}, into "
               f"{out}; report: {report}")
    if failed:
        typer.echo(f"error: {len(failed)} figure(s) failed: {failed} (see the report)", err=True)
        raise typer.Exit(1)
