"""``neurogel simulate``: a time-dependent run of the axoplasm free-boundary problem."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import typer

from ..axoplasm.names import METHODS
from ..limits import MAX_CELLS, MAX_SAVES, check_count, check_memory, simulation_bytes
from ..outputs import DATASET_SUFFIXES, FIGURE_SUFFIXES, check_outputs, write_output
from .app import app
from .exits import finish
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
    emit,
    guarded,
)

_S = "Solver"
#: Finite volumes of an axoplasm run unless --n-cells is given.
DEFAULT_CELLS = 200
_M = "Motors (Eq. (9), scaled)"


@app.command(name="simulate")
@guarded
def simulate_command(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    l0: Annotated[str | None, typer.Option(
        "--l0", help="Initial length with its unit, e.g. '10 um' (rho = 1; a bare number with "
        "--dimensionless, in units of sqrt(eta/zeta_mu)). Default: the eps->0 static state if "
        "it exists, else the density layer width.", rich_help_panel=_S)] = None,
    t_end: Annotated[str | None, typer.Option(
        "--t-end", help="Time budget with its unit, e.g. '24 h' (a bare number with "
        "--dimensionless, in units of eta/E). Default 2000/min(eps, 1) in units of eta/E.",
        rich_help_panel=_S)] = None,
    n_cells: Annotated[int | None, typer.Option(
        "--n-cells", help="Finite volumes (default 200; with --motors that command's default).",
        rich_help_panel=_S)] = None,
    rtol: Annotated[float, typer.Option("--rtol", help="Relative tolerance.",
                                        rich_help_panel=_S)] = 1e-6,
    method: Annotated[str, typer.Option(
        "--method", help=f"Time integrator: {' or '.join(METHODS)} (the ESDIRK pairs of "
        "neurogel.engine.tableaus).", rich_help_panel=_S)] = METHODS[0],
    growth_cone: Annotated[bool, typer.Option(
        "--growth-cone", help="Couple the tip load to the growth cone, V_gc(Q) = dl/dt.",
        rich_help_panel=_S)] = False,
    n_saves: Annotated[int, typer.Option(
        "--n-saves", help="Saved snapshots: between N and 2N over the span the run covers.",
        rich_help_panel=_S)] = 101,
    dimensionless: Annotated[bool, typer.Option(
        "--dimensionless", help="Save and plot in the scales of Eq. (15) instead of um, h, "
        "um/h and Pa.")] = False,
    motors: Annotated[bool, typer.Option(
        "--motors", help="Three-field model with motor dynamics (Eq. (9)); same as "
        "`neurogel motors simulate`.", rich_help_panel=_M)] = False,
    D: Annotated[float | None, typer.Option(
        "--D", help="With --motors: motor diffusivity (default 0.1).",
        rich_help_panel=_M)] = None,
    tau_c: Annotated[float | None, typer.Option(
        "--tau-c", help="With --motors: turnover time (default 1).", rich_help_panel=_M)] = None,
    c_tip: Annotated[float | None, typer.Option(
        "--c-tip", help="With --motors: c0/c_bar (default 1).", rich_help_panel=_M)] = None,
    out: Annotated[Path | None, typer.Option(
        "--out", help="Write the Dataset (.nc netCDF or .zarr).")] = None,
    plot: Annotated[Path | None, typer.Option(
        "--plot", help="Draw l(t) and kymographs of rho and v_mu (PNG/PDF).")] = None,
    overwrite: OverwriteOpt = False, as_json: JsonOpt = False,
) -> None:
    """Integrate the axoplasm from an initial length until collapse, static or motile."""
    from ..physical import Scales

    if method not in METHODS:
        raise ValueError(f"--method must be one of {', '.join(METHODS)}, got {method!r}")
    motor_options = {"--D": D, "--tau-c": tau_c, "--c-tip": c_tip}
    if not motors and any(v is not None for v in motor_options.values()):
        given = ", ".join(k for k, v in motor_options.items() if v is not None)
        raise ValueError(f"{given} set the motor model: give --motors with it")
    p, phys = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp)
    s = phys.scales if phys is not None else Scales.at(p)
    length0 = None if l0 is None else s.dimensionless_from("length", l0, "--l0", dimensionless)
    t_budget = None if t_end is None else s.dimensionless_from("time", t_end, "--t-end",
                                                               dimensionless)
    if t_budget is not None and not (math.isfinite(t_budget) and t_budget > 0):
        raise ValueError(f"--t-end must be a finite positive time, got {t_end!r}")
    if length0 is not None and not (math.isfinite(length0) and length0 > 0):
        raise ValueError(f"--l0 must be a finite positive length, got {l0!r}")
    if motors:
        from ..engine.compiled import compile_notice
        from ..motors.simulate import COMPILE_SECONDS as MOTOR_SECONDS
        from ..motors.simulate import prepare as prepare_motors
        from .motors import simulate_command as motors_simulate

        if growth_cone or plot is not None:
            raise ValueError("--motors takes neither --growth-cone nor --plot")
        with compile_notice("the motor model's time solver", MOTOR_SECONDS):  # a cache miss
            prepare_motors()
        given = {"D": D, "tau_c": tau_c, "c_tip": c_tip, "l0": length0, "t_end": t_budget,
                 "n_cells": n_cells}  # the rest: `motors simulate`'s own defaults
        motors_simulate(params=params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu, rtol=rtol,
                        method=method, out=out, overwrite=overwrite, as_json=as_json,
                        **{k: v for k, v in given.items() if v is not None})
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from ..axoplasm import AxoplasmProblem, ProgressInfo, SolverOptions, TipCoupling, simulate
    from ..axoplasm.output import write_dataset
    from ..axoplasm.timestep import COMPILE_SECONDS, default_budget, default_start, prepare
    from ..engine.compiled import compile_notice

    n_cells = DEFAULT_CELLS if n_cells is None else n_cells
    check_memory(simulation_bytes(n_cells, n_saves), f"--n-cells {n_cells} --n-saves {n_saves}")
    check_count(n_cells, "--n-cells", 8, MAX_CELLS)
    check_count(n_saves, "--n-saves", 2, MAX_SAVES)
    check_outputs({"--out": out, "--plot": plot}, overwrite=overwrite,
                  suffixes={"--out": DATASET_SUFFIXES, "--plot": FIGURE_SUFFIXES})
    length, rho0 = (length0, None) if length0 is not None else default_start(p)
    problem = AxoplasmProblem(
        p, l0=length, t_end=t_budget if t_budget is not None else default_budget(p), rho0=rho0,
        coupling=TipCoupling.growth_cone(p) if growth_cone else None, physical=phys)
    options = SolverOptions(n_cells=n_cells, rtol=rtol, atol=rtol * 1e-2, method=method)
    with compile_notice("the axoplasm's time solver", COMPILE_SECONDS):   # on a cache miss
        prepare(method)
    if as_json:
        result = simulate(problem, options, n_saves=n_saves, saves_over_run=True)
    else:
        # the bar shows the run in the units of its record (the file and the plot)
        def shown(kind: str, value: float) -> float:
            return value if dimensionless else s.value(kind, value)

        t_unit, l_unit = ("", "") if dimensionless else (" h", " um")
        columns = (TextColumn("simulating"), BarColumn(),
                   TextColumn("t = {task.completed:.4g}" + t_unit),
                   TextColumn("l = {task.fields[length]:.5g}" + l_unit), TimeElapsedColumn())
        with Progress(*columns, transient=True) as bar:
            task = bar.add_task("run", total=shown("time", problem.t_end),
                                length=shown("length", problem.l0))

            def update(info: ProgressInfo) -> None:
                bar.update(task, completed=shown("time", info.t),
                           length=shown("length", info.length))

            result = simulate(problem, options, n_saves=n_saves, saves_over_run=True,
                              progress=update)
    summary: dict[str, Any] = result.summary()
    summary.update(result.physical_values(s))
    # times in hours, as in the file: the record ends at decision_time (the decision)
    summary.update(t_final_h=s.value("time", result.t_final),
                   decision_time_h=s.value("time", result.decision_time),
                   n_saved=len(result.snapshots.times))
    ds = None
    if out is not None or plot is not None:
        ds = result.to_xarray(physical=not dimensionless)
    if out is not None and ds is not None:
        summary["out"] = str(write_output(out, lambda tmp: write_dataset(ds, tmp),
                                          option="--out", overwrite=overwrite))
    if plot is not None and ds is not None:
        from ..axoplasm.plotting import plot_run

        figure = plot_run(ds)
        write_output(plot, lambda tmp: figure.savefig(tmp, dpi=120), option="--plot",
                     overwrite=overwrite)
        summary["plot"] = str(plot)
    emit(summary, as_json, "axoplasm simulation")
    finish(result.state)
