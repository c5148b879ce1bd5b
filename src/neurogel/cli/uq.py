"""Commands ``uq`` (state probabilities over the Table I ranges), ``sensitivity`` (Sobol'
indices) and ``fit`` (calibration against a CSV of observations)."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer

from ..limits import (
    MAX_MCMC_STEPS,
    MAX_STARTS,
    chain_bytes,
    check_count,
    check_memory,
    check_workers,
    sample_bytes,
)
from ..outputs import check_output, write_output
from ..parameters import ParameterError
from ..physical import PhysicalParameters
from ..plotting import check_figure, save_figure
from ..results import STATE_NAMES
from ..routes import APPROXIMATIONS, DEFAULT_ROUTE, route_names
from .app import app
from .exits import finish
from .options import JsonOpt, OverwriteOpt, emit, guarded

#: The routes with a whole-neurite evaluator (:func:`neurogel.uq.model.check_route`).
Route = StrEnum("Route", {name: name for name in route_names("neurite")})


class Distribution(StrEnum):
    """Distribution of a parameter given by name only."""

    uniform = "uniform"
    log_uniform = "log-uniform"


class Sampler(StrEnum):
    """Ways of filling the parameter space."""

    random = "random"
    sobol = "sobol"
    lhs = "lhs"


_S = "Parameter space"
_R = "Running"
VaryOpt = Annotated[list[str] | None, typer.Option(
    "--vary", help="Varying physical parameter NAME (Table I range) or NAME=LOW:HIGH[:DIST] "
    "with units, e.g. L=10um:20um; repeatable. Default: every Table I range (E, E_tau, "
    "zeta_c, chi_cbar, L).",
    rich_help_panel=_S)]
DistOpt = Annotated[Distribution, typer.Option(
    "--dist", help="Distribution of parameters given without one.", rich_help_panel=_S)]
FixOpt = Annotated[list[str] | None, typer.Option(
    "--fix", help="Fixed physical parameter NAME=VALUE with its unit, e.g. "
    "'sigma_mu=-4.7 Pa'; repeatable.", rich_help_panel=_S)]
PhysOpt = Annotated[Path | None, typer.Option(
    "--params", help="TOML/JSON file with a 'physical' table for the fixed parameters.",
    rich_help_panel=_S)]
SeedOpt = Annotated[int, typer.Option("--seed", help="Random seed (reproducible runs).")]
RouteOpt = Annotated[Route, typer.Option(
    "--route", help="Whole-neurite model: the full model by default; the meta-model (an "
    "approximation) or the time-dependent run by name.", rich_help_panel=_R)]
StoreOpt = Annotated[Path | None, typer.Option(
    "--store", help="Zarr sweep store of the evaluated sample (created, or resumed when it "
    "holds the same sample and route).",
    rich_help_panel=_R)]
WorkersOpt = Annotated[int | None, typer.Option(
    "--workers", min=1, help="Local worker processes (default: one per core).",
    rich_help_panel=_R)]
SchedulerOpt = Annotated[str | None, typer.Option(
    "--scheduler", help="Dask scheduler address, or 'local' for a LocalCluster of --workers.",
    rich_help_panel=_R)]
OutOpt = Annotated[Path | None, typer.Option("--out", help="Write the result (.nc or .zarr).")]
PlotOpt = Annotated[Path | None, typer.Option(
    "--plot", help="Draw the result (PNG or PDF, by the suffix).")]


def _base(params: Path | None, fix: list[str] | None) -> PhysicalParameters:
    base = PhysicalParameters.from_file(params) if params is not None else PhysicalParameters()
    changes: dict[str, Any] = {}
    for text in fix or []:
        name, sep, value = text.partition("=")
        if not sep:
            raise ParameterError(f"--fix {text!r} must read NAME=VALUE")
        changes[name.strip()] = value.strip()  # a quantity such as "5 Pa"
    return base.replace(**changes)


def _space(vary: list[str] | None, dist: Distribution, params: Path | None,
           fix: list[str] | None, option: str = "--vary") -> Any:
    from ..uq.space import ParameterSpace

    space = ParameterSpace.from_specs(vary or [], dist.value, _base(params, fix))
    fixed = {text.partition("=")[0].strip() for text in fix or []}
    both = sorted(fixed & set(space.names))
    if both:
        role = "fitted" if option == "--fit" else "varied"
        given = f"given to {option}" if vary else f"{role} by default (Table I ranges)"
        raise ParameterError(f"--fix {', '.join(both)}: also {given}; a parameter is either "
                             f"fixed or {role}, not both")
    return space


def _check(overwrite: bool, **targets: Path | None) -> None:
    """Check every output location (before any work); keys are option names, ``_`` for ``-``."""
    for name, path in targets.items():
        if path is not None:
            option = "--" + name.replace("_", "-")
            if path.suffix.lower() not in (".nc", ".zarr"):
                raise ParameterError(f"{option} {str(path)!r} must end in .nc or .zarr")
            check_output(path, option=option, overwrite=overwrite)


def _route_fields(route: str, as_json: bool) -> dict[str, Any]:
    """What every output of these commands says of its route: its name and, for an
    approximation of the full model, that its difference from the full model was not
    computed (that is a second run, by the full model)."""
    out: dict[str, Any] = {"route": route}
    if route in APPROXIMATIONS:
        note = (f"not computed (an approximation of the full model; run again with "
                f"--route {DEFAULT_ROUTE} to compare)")
        out.update({"difference_from_full": None, "difference_note": note} if as_json
                   else {"difference from the full model": note})
    return out


def _write(ds: Any, out: Path | None, overwrite: bool, option: str = "--out") -> None:
    if out is not None:
        from ..cf import write_dataset

        write_output(out, lambda tmp: write_dataset(ds, tmp), option=option,
                     overwrite=overwrite)


@app.command()
@guarded
def uq(
    vary: VaryOpt = None, dist: DistOpt = Distribution.uniform, fix: FixOpt = None,
    params: PhysOpt = None,
    n: Annotated[int, typer.Option("--n", min=1, help="Number of samples.")] = 1000,
    seed: SeedOpt = 0,
    sampler: Annotated[Sampler, typer.Option("--sampler", help="Sampling design.")] =
    Sampler.random,
    level: Annotated[float, typer.Option("--level", help="Confidence level.")] = 0.95,
    route: RouteOpt = Route[DEFAULT_ROUTE], store: StoreOpt = None, workers: WorkersOpt = None,
    scheduler: SchedulerOpt = None, out: OutOpt = None, plot: PlotOpt = None,
    overwrite: OverwriteOpt = False, as_json: JsonOpt = False,
) -> None:
    """Probability of each state and distributions of velocity (um/h) and length (um)."""
    from ..uq.propagate import QUANTILES, propagate, quantile_key

    space = _space(vary, dist, params, fix)
    check_memory(sample_bytes(n, space.dimension), f"--n {n}")
    workers = check_workers(workers, n, scheduler)
    _check(overwrite, out=out)
    check_figure(plot, overwrite=overwrite)
    res = propagate(space, n, seed=seed, method=sampler.value, route=route.value,
                    store=store, workers=workers, scheduler=scheduler, level=level)
    s = res.summary
    _write(s, out, overwrite)
    if plot is not None:
        from ..uq.plots import plot_propagation

        save_figure(plot_propagation(res), plot, overwrite=overwrite)
    table: dict[str, Any] = {**_route_fields(route.value, False), "samples": n, "seed": seed,
                             "parameters": " ".join(space.names)}
    for state in STATE_NAMES:
        e = res.probability(state)
        table[f"P({state})"] = f"{e.value:.4f} [{e.low:.4f}, {e.high:.4f}]"
    for name, unit in (("velocity", "um/h"), ("length", "um")):
        m = s[f"{name}_mean"].values
        table[f"mean {name} ({unit})"] = f"{m[0]:.4g} [{m[1]:.4g}, {m[2]:.4g}]"
        for q, row in zip(QUANTILES, s[f"{name}_quantile"].values, strict=True):
            table[f"{name} {quantile_key(q)} ({unit})"] = (
                f"{row[0]:.4g} [{row[1]:.4g}, {row[2]:.4g}]")
    if as_json:
        emit({**_route_fields(route.value, True), **res.numbers(), "seed": seed,
              "sampler": sampler.value, **space.numbers(),
              "out": str(out) if out else None, "plot": str(plot) if plot else None}, True)
    else:
        emit(table, False, f"state of the neurite over {n} samples, {route.value} route "
                           f"({level:.0%} intervals)")


@app.command()
@guarded
def sensitivity(
    vary: VaryOpt = None, dist: DistOpt = Distribution.uniform, fix: FixOpt = None,
    params: PhysOpt = None,
    n: Annotated[int, typer.Option("--n", help="Base sample size N (a power of 2); "
                                               "N (d + 2) evaluations.")] = 512,
    output: Annotated[list[str] | None, typer.Option(
        "--quantity", help="Model quantity to analyse (velocity, margin_s, margin_mu, Q_s, "
        "Q_gc, Q_mu); repeatable. (--out names a file, as in every command.)")] = None,
    seed: SeedOpt = 0,
    level: Annotated[float, typer.Option("--level", help="Confidence level.")] = 0.95,
    route: RouteOpt = Route[DEFAULT_ROUTE], store: StoreOpt = None, workers: WorkersOpt = None,
    scheduler: SchedulerOpt = None, out: OutOpt = None, plot: PlotOpt = None,
    overwrite: OverwriteOpt = False, as_json: JsonOpt = False,
) -> None:
    """Sobol' indices (first order S1, total ST, with intervals) of the chosen outputs."""
    from ..uq.sensitivity import DEFAULT_OUTPUTS, ranking, sobol_indices

    space = _space(vary, dist, params, fix)
    check_memory(sample_bytes(n * (space.dimension + 2), space.dimension), f"--n {n}")
    workers = check_workers(workers, n * (space.dimension + 2), scheduler)
    _check(overwrite, out=out)
    check_figure(plot, overwrite=overwrite)
    ds = sobol_indices(space, n, outputs=output or list(DEFAULT_OUTPUTS), seed=seed,
                       route=route.value, level=level, store=store, workers=workers,
                       scheduler=scheduler)
    _write(ds, out, overwrite)
    if plot is not None:
        from ..uq.plots import plot_sobol

        save_figure(plot_sobol(ds), plot, overwrite=overwrite)
    if as_json:
        emit({**_route_fields(route.value, True), **ds.to_dict(data="list")}, True)
        return
    emit(_route_fields(route.value, False), False, "route")
    for o in ds.output.values:
        rows = {}
        for name, st in ranking(ds, str(o)):
            c = ds.sel(output=o, parameter=name)
            rows[name] = (f"S1 {float(c.S1):.3f} +- {float(c.S1_conf):.3f}   "
                          f"ST {st:.3f} +- {float(c.ST_conf):.3f}")
        emit(rows, False, f"Sobol' indices of {o}, {route.value} route (N = {n}, "
                          f"{ds.attrs['n_evaluations']} runs)")
    if ds.attrs.get("messages"):
        typer.echo(ds.attrs["messages"], err=True)


@app.command()
@guarded
def fit(
    data: Annotated[Path, typer.Option("--data", help="CSV of observations: observable, "
                                                      "force_pN, value[, sigma].")],
    fit_: Annotated[list[str], typer.Option(
        "--fit", help="Fitted parameter NAME (Table I range) or NAME=LOW:HIGH[:DIST] with "
        "units, e.g. sigma_mu=-90Pa:90Pa (log-uniform is fitted in the logarithm); "
        "repeatable.")],
    dist: DistOpt = Distribution.uniform, fix: FixOpt = None, params: PhysOpt = None,
    route: RouteOpt = Route[DEFAULT_ROUTE],
    starts: Annotated[int, typer.Option("--starts", min=1,
                                        help="Points of the starting scan.")] = 32,
    mcmc: Annotated[bool, typer.Option("--mcmc", help="Also sample the posterior (emcee).")]
    = False,
    steps: Annotated[int, typer.Option("--steps", min=2, help="MCMC steps.")] = 2000,
    burn: Annotated[int, typer.Option("--burn", min=0, help="MCMC burn-in steps.")] = 500,
    walkers: Annotated[int | None, typer.Option("--walkers", help="MCMC walkers.")] = None,
    seed: SeedOpt = 0, out: OutOpt = None,
    posterior_out: Annotated[Path | None, typer.Option(
        "--posterior-out", help="Write the posterior sample (.nc or .zarr).")] = None,
    overwrite: OverwriteOpt = False, as_json: JsonOpt = False,
) -> None:
    """Least-squares fit of physical parameters to observations, with uncertainties."""
    from ..uq.calibrate import CalibrationProblem, default_walkers, posterior
    from ..uq.calibrate import fit as run_fit
    from ..uq.observations import read_observations
    from .fitting import fit_summary, fit_table

    check_count(starts, "--starts", 1, MAX_STARTS)
    if mcmc:
        check_count(steps, "--steps", 2, MAX_MCMC_STEPS)
    space = _space(fit_, dist, params, fix, option="--fit")
    if mcmc:
        chains = walkers or default_walkers(space.dimension)
        check_memory(chain_bytes(steps, chains, space.dimension),
                     f"--steps {steps} with {chains} walkers")
    if posterior_out is not None and not mcmc:
        raise ValueError("--posterior-out writes the MCMC sample: give --mcmc with it")
    _check(overwrite, out=out, posterior_out=posterior_out)
    obs = read_observations(data)
    problem = CalibrationProblem(space, obs, route.value)
    res = run_fit(problem, n_starts=starts, seed=seed)
    _write(res.to_dataset(obs), out, overwrite)
    post = None
    if mcmc and res.success:
        post = posterior(problem, res, n_walkers=walkers, n_steps=steps, burn=burn, seed=seed)
        _write(post, posterior_out, overwrite, "--posterior-out")
    result = {**_route_fields(route.value, as_json), **fit_summary(res, post)}
    result.update({"chi2": res.chi2, "dof": res.dof, "Qmu": res.groups.get("Qmu"),
                   "status": int(res.status), "message": res.message})
    if as_json:
        emit(result, True)
    else:
        emit(fit_table(result), False, f"fit of {', '.join(res.names)}, {route.value} route")
    finish(status=int(res.status))
