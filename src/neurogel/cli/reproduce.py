"""``neurogel reproduce``: the main job, drawing every registered figure of the paper."""

from __future__ import annotations

import json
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
) -> None:
    """Reproduce the paper's figures as PNG and PDF into --out (default ./neurogel-output)."""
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
    manifest = {"neurogel_version": __version__, "quick": quick, "figures": {}}
    with Progress() as progress:
        task = progress.add_task("reproducing figures", total=len(names))
        for name in names:
            spec = FIGURES[name]
            t0 = time.perf_counter()
            paths = save(spec.make(quick), out, name)
            manifest["figures"][name] = {"caption": spec.caption,
                                         "files": [p.name for p in paths],
                                         "seconds": round(time.perf_counter() - t0, 3)}
            progress.advance(task)
    (out / "manifest.json").write_text(json.dumps(manifest, indent=2) + "\n")
    typer.echo(f"wrote {len(names)} figure(s) to {out}")
