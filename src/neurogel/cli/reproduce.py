"""``neurogel reproduce``: the main job, drawing every registered figure of the paper."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from .app import app


@app.command()
def reproduce(
    out_dir: Annotated[Path, typer.Option("--out-dir", help="Output folder.")] = Path(
        "neurogel-output"),
    only: Annotated[list[str] | None, typer.Option("--only", help="Figure name(s).")] = None,
    quick: Annotated[bool, typer.Option("--quick", help="Reduced resolution.")] = False,
    force: Annotated[bool, typer.Option("--force", help="Redraw figures whose inputs are "
                                        "unchanged.")] = False,
    overwrite: Annotated[bool, typer.Option(
        "--overwrite", help="Write into a folder that holds other files (none is removed)."
    )] = False,
    workers: Annotated[int | None, typer.Option(
        "--workers", min=1, help="Processes drawing figures at the same time (default: all "
        "cores; 1: one after the other)."
    )] = None,
) -> None:
    """Reproduce the paper's figures as PNG and PDF into --out-dir (default ./neurogel-output),
    then write the self-contained report report.html beside them.

    A figure whose files exist and whose inputs (version, --quick, source) are unchanged since
    the run recorded in manifest.json is reused; --force redraws it.
    """
    from rich.progress import Progress, TaskID

    from ..outputs import check_output_folder
    from ..parameters import ParameterError
    from ..reproduce.manifest import MANIFEST_NAME
    from ..reproduce.run import reproduce as run

    try:
        check_output_folder(out_dir, option="--out-dir", marker=MANIFEST_NAME,
                            overwrite=overwrite)
    except ParameterError as exc:
        typer.echo(f"error: {exc}", err=True)
        raise typer.Exit(2) from None

    labels = {"figures": "reproducing figures", "comparisons": "comparing with the paper",
              "drugs": "drug dose-responses"}
    with Progress() as bar:
        tasks: dict[str, TaskID] = {}

        def progress(stage: str, total: int) -> None:
            if stage not in tasks:
                tasks[stage] = bar.add_task(labels[stage], total=total)
            else:
                bar.advance(tasks[stage])

        try:
            summary = run(out_dir, only=only, quick=quick, force=force, progress=progress,
                          workers=workers)
        except ParameterError as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(2) from None
    typer.echo(f"wrote {summary.drawn} figure(s), reused {summary.reused}, into {summary.out}; "
               f"report: {summary.report}")
    if summary.failed:
        typer.echo(f"error: {len(summary.failed)} figure(s) failed: {summary.failed} "
                   "(see the report)", err=True)
        raise typer.Exit(1)
