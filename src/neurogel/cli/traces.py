"""Command ``fit-traces``: fit Table I parameters to time-lapse length traces under protocols.

The traces come from a long or wide CSV file (:mod:`neurogel.uq.trace_data`), the protocol of
each condition from a mapping file (:mod:`neurogel.uq.protocol_map`) and/or ``--protocol``.
Exit codes: 0 for a converged fit, 1 when the optimiser failed, 2 on bad input (refused
before any run).
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ..limits import (
    MAX_CELLS,
    MAX_MCMC_STEPS,
    MAX_STARTS,
    chain_bytes,
    check_count,
    check_memory,
    check_workers,
    sample_bytes,
)
from ..outputs import FIGURE_SUFFIXES, check_outputs, write_output
from .app import app
from .options import JsonOpt, OverwriteOpt, emit, guarded, naming


@app.command("fit-traces")
@guarded
def fit_traces(
    data: Annotated[Path, typer.Argument(
        help="CSV of traces: long (trace, time, length[, condition, sigma]) or wide (a time "
        "column, one column per neurite named <condition>_<n>); units in the header "
        "(time_min, 't [h]', length_um).")],
    fit_: Annotated[list[str], typer.Option(
        "--fit", help="Fitted parameter NAME=LOW:HIGH[:DIST] (log-uniform is fitted in the "
        "logarithm); repeatable.")],
    protocols_file: Annotated[Path | None, typer.Option(
        "--protocols", help="TOML mapping file: [protocols] condition = \"file.toml\" "
        "(paths relative to it), optionally [conditions] column = \"condition\".")] = None,
    protocol: Annotated[list[str] | None, typer.Option(
        "--protocol", help="CONDITION=FILE.toml: the protocol of one condition (repeatable; "
        "with or instead of --protocols).")] = None,
    time_unit: Annotated[str | None, typer.Option(
        "--time-unit", help="Unit of a time column whose header states none (s, min, h).")]
    = None,
    length_unit: Annotated[str | None, typer.Option(
        "--length-unit", help="Unit of length columns whose header states none (default "
        "um).")] = None,
    x0: Annotated[list[str] | None, typer.Option(
        "--x0", help="Starting value of each --fit parameter, in order, with its unit (e.g. "
        "'9 Pa'); default: the best of a scan of the bounds.")] = None,
    starts: Annotated[int, typer.Option("--starts", min=1,
                                        help="Points of the starting scan.")] = 8,
    l0: Annotated[str | None, typer.Option(
        "--l0", help="Start every trace from a fresh neurite of this length (e.g. '3 um'); "
        "default: each from a fresh neurite of its own first measured length.")] = None,
    n_cells: Annotated[int, typer.Option("--n-cells", help="Finite volumes per run.")] = 32,
    mcmc: Annotated[bool, typer.Option("--mcmc", help="Also sample the posterior (emcee).")]
    = False,
    steps: Annotated[int, typer.Option("--steps", min=2, help="MCMC steps.")] = 200,
    burn: Annotated[int, typer.Option("--burn", min=0, help="MCMC burn-in steps.")] = 50,
    walkers: Annotated[int | None, typer.Option("--walkers", help="MCMC walkers.")] = None,
    workers: Annotated[int, typer.Option("--workers", min=1,
                                         help="Processes running the traces.")] = 1,
    scheduler: Annotated[str | None, typer.Option(
        "--scheduler", help="Dask scheduler address, or 'local' for a local cluster.")] = None,
    seed: Annotated[int, typer.Option("--seed", help="Random seed.")] = 0,
    out: Annotated[Path | None, typer.Option(
        "--out", help="Write data, fitted runs and band (.nc).")] = None,
    plot: Annotated[Path | None, typer.Option(
        "--plot", help="Draw data against the fitted runs (PNG/PDF).")] = None,
    overwrite: OverwriteOpt = False,
    as_json: JsonOpt = False,
) -> None:
    """Fit Table I parameters to measured length traces, each run under its protocol: least
    squares with uncertainties, and an emcee posterior band with --mcmc."""
    import numpy as np

    from ..axoplasm import SolverOptions
    from ..neurite.protocol_file import read_protocol
    from ..neurite.protocols import magnitude
    from ..parameters import ParameterError
    from ..physical import to_si
    from ..uq.calibrate import default_walkers, fit, posterior
    from ..uq.protocol_map import ProtocolMap, protocol_pairs, read_protocol_map
    from ..uq.space import ParameterSpace
    from ..uq.trace_data import read_traces
    from ..uq.traces import TraceCalibration, initial_runs, protocols_by_trace, trace_curves
    from .fitting import fit_summary, fit_table

    check_outputs({"--out": out, "--plot": plot}, overwrite=overwrite,
                  suffixes={"--out": (".nc",), "--plot": FIGURE_SUFFIXES})
    check_count(starts, "--starts", 1, MAX_STARTS)
    check_count(n_cells, "--n-cells", 8, MAX_CELLS)
    if mcmc:
        check_count(steps, "--steps", 2, MAX_MCMC_STEPS)
    l0_um = None if l0 is None else magnitude("--l0", l0, "um")
    mapping = (ProtocolMap({}) if protocols_file is None
               else read_protocol_map(protocols_file)).merged(protocol_pairs(protocol or []))
    if not mapping.protocols:
        raise ValueError("give the protocol of every condition with --protocols MAP.toml or "
                         "--protocol CONDITION=FILE.toml")
    traces = read_traces(data, time_unit=time_unit, length_unit=length_unit,
                         conditions=mapping.conditions)
    by_condition = {c: read_protocol(p).protocol for c, p in mapping.protocols.items()}
    try:
        protocols = protocols_by_trace(traces, by_condition)
    except ParameterError as exc:
        raise ParameterError(f"trace file {str(data)!r}: {exc}") from None
    space = ParameterSpace.from_specs(fit_, base=next(iter(protocols.values())).base)
    if x0 is not None and len(x0) != space.dimension:
        raise ValueError(f"give one --x0 per --fit parameter: {len(x0)} for "
                         f"{space.dimension}")
    check_memory(sample_bytes(starts, space.dimension), f"--starts {starts}")
    if mcmc:
        chains = walkers or default_walkers(space.dimension)
        check_memory(chain_bytes(steps, chains, space.dimension),
                     f"--steps {steps} with {chains} walkers")
    workers = check_workers(workers, len(protocols), scheduler)
    runs = initial_runs(traces, l0_um)
    cal = TraceCalibration(space, traces, protocols, SolverOptions(n_cells=n_cells, rtol=1e-8,
                                                                  atol=1e-10),
                           workers=workers, scheduler=scheduler, runs=runs)
    with naming("--x0"):
        start = None if x0 is None else np.array(
            [to_si(name, value) for name, value in zip(space.names, x0, strict=True)])
    res = fit(cal, n_starts=starts, seed=seed, diff_step=1e-3, x0=start)
    samples = post = None
    if mcmc and res.success:
        post = posterior(cal, res, n_walkers=walkers, n_steps=steps, burn=burn, seed=seed)
        draws = post["samples"].values
        samples = draws[:: max(draws.shape[0] // 40, 1)]
    result = fit_summary(res, post)
    result.update(chi2=res.chi2, dof=res.dof, evaluations=res.nfev,
                  status=int(res.status), message=res.message, traces=len(traces),
                  conditions=len(by_condition), observations=cal.observations.size,
                  skipped_cells=sum(tr.skipped for tr in traces.values()))
    if as_json:
        result["trace_data"] = {n: {"condition": tr.condition, "points": int(tr.time_h.size),
                                    "skipped_cells": tr.skipped,
                                    "l0_um": magnitude("l0", runs[n]["l0"], "um")}
                                for n, tr in traces.items()}
    if (out is not None or plot is not None) and res.success:
        ds = trace_curves(cal, res.values, samples)
        if out is not None:
            result["out"] = str(write_output(out, lambda p: ds.to_netcdf(p, engine="h5netcdf"),
                                             option="--out", overwrite=overwrite))
        if plot is not None:
            from ..uq.trace_plot import plot_trace_fit

            figure = plot_trace_fit(ds, f"fit of {', '.join(res.names)}")
            result["plot"] = str(write_output(plot, lambda p: figure.savefig(p, dpi=120),
                                              option="--plot", overwrite=overwrite))
    emit(result if as_json else fit_table(result), as_json,
         f"fit of {', '.join(res.names)} to {len(traces)} trace(s)")
    if not res.success:
        raise typer.Exit(code=1)
