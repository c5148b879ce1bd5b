"""Command ``protocol``: run the whole neurite through a protocol file (drugs, towing, changes).

Exit codes: 0 when the protocol ran to its end or the neurite collapsed (both are answers),
1 when a segment failed numerically (the trace up to the failure is still written), 2 on
bad input (the file is refused before any work).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from ..limits import MAX_CELLS, check_count
from ..outputs import FIGURE_SUFFIXES, check_outputs, write_output
from .app import app
from .options import JsonOpt, OverwriteOpt, emit, guarded


@app.command()
@guarded
def protocol(
    file: Annotated[Path, typer.Argument(help="Protocol file (TOML): duration, events, "
                                         "parameters with units.")],
    out: Annotated[Path | None, typer.Option(
        "--out", help="Write the trace (.nc netCDF, CF attributes).")] = None,
    plot: Annotated[Path | None, typer.Option(
        "--plot", help="Draw length, tip velocity and tip force over time (PNG/PDF).")] = None,
    n_cells: Annotated[int | None, typer.Option(
        "--n-cells", help="Finite volumes (overrides the file's [run] n_cells).")] = None,
    overwrite: OverwriteOpt = False,
    as_json: JsonOpt = False,
) -> None:
    """Run the coupled neurite through the events of FILE: length (um), tip velocity (um/h),
    tip load and state over time (h), with the instants of the changes, and whether the
    neurite settled on the state predicted at the end or is still heading to it."""
    from ..axoplasm import SolverOptions
    from ..neurite.protocol_file import read_protocol
    from ..neurite.protocol_run import run_protocol

    check_outputs({"--out": out, "--plot": plot}, overwrite=overwrite,
                  suffixes={"--out": (".nc",), "--plot": FIGURE_SUFFIXES})
    spec = read_protocol(file)
    options = spec.options
    if n_cells is not None:
        check_count(n_cells, "--n-cells", 8, MAX_CELLS)
        options = SolverOptions(**{**options.__dict__, "n_cells": n_cells})
    result = run_protocol(spec.protocol, options, **spec.run)
    ds = result.dataset
    summary: dict[str, Any] = {
        "protocol": spec.protocol.name or file.name, "duration_h": spec.protocol.duration,
        "events": [e.label for e in spec.protocol.events], "state": result.state.value,
        "status": int(result.status), "message": result.message,
        "t_final_h": result.t_final, "steps": result.steps,
        "final_length_um": float(ds.length.values[-1]) if ds.time.size else None,
        "final_velocity_um_per_h": float(ds.velocity.values[-1]) if ds.time.size else None,
        **result.end.to_dict()}
    if out is not None:
        from ..cf import write_dataset

        summary["out"] = str(write_output(out, lambda p: write_dataset(ds, p),
                                          option="--out", overwrite=overwrite))
    if plot is not None:
        from ..neurite.protocol_plot import plot_protocol

        figure = plot_protocol(ds)
        summary["plot"] = str(write_output(plot, lambda p: figure.savefig(p, dpi=120),
                                           option="--plot", overwrite=overwrite))
    emit(summary, as_json, "protocol run")
    if not result.success:
        raise typer.Exit(code=1)
