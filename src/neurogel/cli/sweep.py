"""Commands ``sweep`` (a resumable parameter sweep into a zarr store) and ``phase-diagram``
(Fig. 5(a) from a store, computing the sweep first when a grid is given)."""

from __future__ import annotations

import math
import sys
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..jsonable import dumps
from ..limits import CHUNK_POINTS, check_memory, check_workers, sweep_bytes
from ..outputs import FIGURE_SUFFIXES, check_outputs, write_output
from ..routes import DEFAULT_ROUTE, route_names
from .app import app
from .exits import INTERRUPTED, finish_sweep
from .options import (
    AOpt,
    EpsOpt,
    JsonOpt,
    OverwriteOpt,
    ParamsOpt,
    QcOpt,
    QmuOpt,
    QOpt,
    VpOpt,
    WOpt,
    build_params,
    console,
    guarded,
    warn_public,
)

if TYPE_CHECKING:
    from rich.table import Table

    from ..parameters import Dimensionless
    from ..physical import PhysicalParameters

#: The routes with a point evaluator (:data:`neurogel.sweep.methods.METHODS`).
SweepRoute = StrEnum("SweepRoute", {name: name for name in route_names("point")})


class Executor(StrEnum):
    """Where the blocks run."""

    processes = "processes"
    dask = "dask"


GridOpt = Annotated[list[str] | None, typer.Option(
    "--grid", help="Swept parameter, NAME=START:STOP:N[:log] or NAME=V1,V2,...; repeatable.")]
PointsOpt = Annotated[Path | None, typer.Option(
    "--points", help="CSV file of points (header: parameter names) instead of --grid.")]
RouteOpt = Annotated[SweepRoute, typer.Option(
    "--route", help="Per-point route: full (steady states of the full model), simulation "
    "(time-dependent runs), metamodel or eps0 (closed forms).")]
StoreOpt = Annotated[Path, typer.Option("--store", help="Zarr store (created or resumed).")]
WorkersOpt = Annotated[int | None, typer.Option(
    "--workers", min=1, help="Local processes (default: all cores available; at most those, "
    "and never more than the points), or LocalCluster workers with --executor dask.")]
ExecutorOpt = Annotated[Executor, typer.Option(
    "--executor", help="processes: local process pool; dask: a Dask LocalCluster.")]
SchedulerOpt = Annotated[str | None, typer.Option(
    "--scheduler", help="Address of a running Dask scheduler (tcp://host:port).")]
ChunkOpt = Annotated[int, typer.Option("--chunk-points", min=1,
                                       help="Target points per block of a new store.")]
OutOpt = Annotated[Path, typer.Option("--out", help="Image file (format from its suffix).")]
QuietOpt = Annotated[bool, typer.Option("--quiet", help="No progress bar.")]
DashboardOpt = Annotated[str | None, typer.Option(
    "--dashboard-address", help="Where the Dask dashboard of --executor dask listens "
    "(host:port; port 0 picks a free one). Default: a free port of 127.0.0.1; another host "
    "exposes it to the network.")]
RepairOpt = Annotated[bool, typer.Option(
    "--repair", help="Repair a damaged store: recreate its missing arrays and compute again "
    "the points whose stored data are lost.")]
WaitOpt = Annotated[bool, typer.Option(
    "--wait", help="When another process is writing the store, wait for it instead of "
    "failing at once.")]


def _build_grid(grid: list[str] | None, points: Path | None, base: Dimensionless,
                physical: PhysicalParameters | None = None) -> Any:
    """The sweep of ``--grid`` axes (groups, or physical parameters with units) or of a
    ``--points`` file; physical axes change the ``--params`` file's physical set (with the
    flags' groups over it), or the one the groups stand for."""
    from ..physical import PhysicalParameters
    from ..sweep import Grid, read_points

    if bool(grid) == (points is not None):
        raise ValueError("give the sweep either as --grid NAME=... (repeatable) or as "
                         "--points FILE.csv, exactly one of the two")
    si = None if physical is None else \
        PhysicalParameters.from_dimensionless(base, base=physical).si()
    obj = read_points(points, base) if points is not None else \
        Grid(base, tuple(_axis(g) for g in grid or ()), si)
    check_memory(sweep_bytes(obj.size), f"--points {points}" if points is not None else
                 " ".join(f"--grid {g}" for g in grid or ()))
    return obj


def _refuse_swept_flags(grid_obj: Any, flags: dict[str, float | None]) -> None:
    """A group given as a flag and swept too (or moved by a swept physical parameter) would
    be silently overridden by the sweep: refused by name."""
    given = {k for k, v in flags.items() if v is not None}
    swept = grid_obj.set_groups()
    clash = sorted(given & set(swept))
    if clash:
        raise ValueError(f"--{clash[0]} is given and swept too (by {swept[clash[0]]!r}); "
                         "drop the flag or the axis")


def _axis(spec: str) -> Any:
    """One --grid axis; a refusal names the option."""
    from ..parameters import ParameterError
    from ..sweep import parse_axis

    try:
        return parse_axis(spec)
    except ParameterError as exc:
        if "--grid" in str(exc):
            raise
        raise ParameterError(f"--grid {spec!r}: {exc}") from None


def _summary_table(s: Any) -> Table:
    from rich.table import Table

    table = Table(title=f"sweep summary: {s.path} ({s.method})", header_style="bold")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    for state in ("collapse", "static", "motile", "undecided", "failed"):
        if s.counts.get(state):
            table.add_row(f"points {state}", str(s.counts[state]))
    table.add_row("points total", str(s.total))
    table.add_row("computed now / resumed", f"{s.computed} / {s.resumed}")
    table.add_row("wall time of this run", f"{s.elapsed:.2f} s")
    if s.computed:
        table.add_row("rate", f"{s.rate:,.1f} points/s")
    if math.isfinite(s.point_time):
        table.add_row("mean solver time per point", f"{1e3 * s.point_time:.3f} ms")
    for msg, n in sorted(s.failures.items(), key=lambda kv: -kv[1])[:5]:
        table.add_row(f"failed ({n})", msg[:80])
    table.add_row("complete", "yes" if s.complete else "no")
    return table


def _summary_dict(s: Any) -> dict[str, Any]:
    return {"store": str(s.path), "route": s.method, "total": s.total, "computed": s.computed,
            "resumed": s.resumed, "elapsed_s": s.elapsed, "counts": s.counts,
            "failures": s.failures, "point_time_s": s.point_time, "complete": s.complete}


def _run(grid_obj: Any, route: str, store: Path, workers: int | None, executor: Executor,
         scheduler: str | None, chunk_points: int, show: bool, wait: bool,
         dashboard: str | None = None, repair: bool = False) -> Any:
    from ..sweep import run_sweep
    from .progress import SweepBar

    local = executor is Executor.processes and scheduler is None
    if dashboard is not None:
        if local or scheduler is not None:
            raise ValueError("--dashboard-address is the dashboard of the LocalCluster of "
                             "--executor dask (without --scheduler); it has no effect here")
        warn_public("--dashboard-address", dashboard.rpartition(":")[0], "the Dask dashboard",
                    "127.0.0.1:0")
    n = check_workers(workers, grid_obj.size, scheduler)
    if not local and workers is None:
        n = min(n, 2)  # a LocalCluster of two workers by default
    try:
        with SweepBar(show) as bar:
            return run_sweep(grid_obj, route, store, workers=n if local else None,
                             scheduler=scheduler,
                             dask_workers=None if local or scheduler else n,
                             chunk_points=chunk_points, progress=bar, wait=wait,
                             dashboard=dashboard, repair=repair)
    except KeyboardInterrupt:
        typer.echo(f"interrupted: finished blocks are stored in {store}; run the same "
                   "command again to resume", err=True)
        raise typer.Exit(INTERRUPTED) from None


@app.command()
@guarded
def sweep(
    store: StoreOpt, grid: GridOpt = None, points: PointsOpt = None,
    route: RouteOpt = SweepRoute[DEFAULT_ROUTE], params: ParamsOpt = None, a: AOpt = None,
    eps: EpsOpt = None, w: WOpt = None, Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None,
    vp: VpOpt = None, workers: WorkersOpt = None, executor: ExecutorOpt = Executor.processes,
    scheduler: SchedulerOpt = None, chunk_points: ChunkOpt = CHUNK_POINTS, quiet: QuietOpt = False,
    wait: WaitOpt = False, dashboard: DashboardOpt = None, repair: RepairOpt = False,
    as_json: JsonOpt = False,
) -> None:
    """Sweep a grid (or list) of parameters into a zarr store; re-running resumes it.

    Each point records the state, static length or velocity, the loads Q_mu, Q_s, Q_gc, the
    solver status and message and its wall time.
    """
    base, physical = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp)
    grid_obj = _build_grid(grid, points, base, physical)
    _refuse_swept_flags(grid_obj, dict(a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp))
    summary = _run(grid_obj, route.value, store, workers, executor, scheduler, chunk_points,
                   not (quiet or as_json), wait, dashboard, repair)
    if as_json:
        sys.stdout.write(dumps(_summary_dict(summary)) + "\n")
    else:
        console().print(_summary_table(summary))
    finish_sweep(summary.counts)


@app.command("phase-diagram")
@guarded
def phase_diagram(
    store: StoreOpt, out: OutOpt = Path("phase-diagram.png"), grid: GridOpt = None,
    route: RouteOpt = SweepRoute[DEFAULT_ROUTE], params: ParamsOpt = None, a: AOpt = None,
    w: WOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None, workers: WorkersOpt = None,
    executor: ExecutorOpt = Executor.processes, scheduler: SchedulerOpt = None,
    chunk_points: ChunkOpt = CHUNK_POINTS, quiet: QuietOpt = False, wait: WaitOpt = False,
    dashboard: DashboardOpt = None, overwrite: OverwriteOpt = False,
    as_json: JsonOpt = False,
) -> None:
    """Plot the (Q, eps) phase diagram of Figure 5(a) from a store; with --grid, sweep it
    first."""
    check_outputs({"--out": out}, overwrite=overwrite, suffixes={"--out": FIGURE_SUFFIXES})
    grid_obj = None
    if grid:
        base, _ = build_params(params, a=a, w=w, Qc=Qc, Qmu=Qmu)
        grid_obj = _build_grid(grid, None, base)
        names = sorted(ax.name for ax in grid_obj.axes)
        if names != ["Q", "eps"] or any(ax.physical for ax in grid_obj.axes):
            raise ValueError(f"a phase diagram needs --grid over exactly Q and eps (the "
                             "groups, bare numbers), got "
                             f"{' and '.join(names)}; give --grid Q=... --grid eps=...")
    import matplotlib

    matplotlib.use("Agg")
    from ..reproduce.figures.fig5a import phase_diagram_data, plot_phase_diagram
    from ..sweep import open_dataset, summarize
    from ..sweep.boundaries import grid_boundary, inconsistent_cells
    from ..sweep.store import check_store

    if grid_obj is not None:
        _run(grid_obj, route.value, store, workers, executor, scheduler, chunk_points,
             not (quiet or as_json), wait, dashboard)
    elif not store.exists():
        raise ValueError(f"store {str(store)!r} does not exist; give --grid Q=... --grid "
                         "eps=... to compute it")
    check_store(store)
    summary = summarize(store)
    if not summary.complete:
        raise ValueError(f"store {str(store)!r} is incomplete ({sum(summary.counts.values())} "
                         f"of {summary.total} points); resume it with neurogel sweep first")
    data = phase_diagram_data(open_dataset(store))
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5.5, 4.2))
    plot_phase_diagram(data, fig.subplots())
    fig.tight_layout()
    write_output(out, lambda tmp: fig.savefig(tmp, dpi=150, bbox_inches="tight"),
                 option="--out", overwrite=overwrite)
    ds = open_dataset(store).load()
    bracket = grid_boundary(ds)
    q_s = ds["Q_s"].where(ds["done"]).max("Q")
    rows = int(((q_s >= bracket.Q_s_lower) & (q_s <= bracket.Q_s_upper)).sum())
    result = {"store": str(store), "file": str(out), "m_fit": data.m_fit,
              "m_fit_rms": data.m_rms, "m_paper": 0.2, "counts": summary.counts,
              "inconsistent_cells": inconsistent_cells(ds),
              "eps_rows": int(q_s.size), "eps_rows_bracketing_Q_s": rows}
    if as_json:
        sys.stdout.write(dumps(result) + "\n")
    else:
        console().print(f"wrote {out}; meta-model exponent fitted to the "
                      f"computed boundary m = {data.m_fit:.4f} (rms {data.m_rms:.2e}), "
                      f"paper m = 1/5; Q_s bracketed by the grid in {rows}/{q_s.size} eps rows, "
                      f"{result['inconsistent_cells']} inconsistent cells")
    finish_sweep(summary.counts)
