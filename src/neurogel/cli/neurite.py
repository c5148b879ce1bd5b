"""Commands of the whole neurite: ``treat`` (drugs of Table II), ``tow`` (towing) and ``trends``
(the paper's experimental trends as checks)."""

from __future__ import annotations

import math
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer

from ..analytic.neurite import NeuriteState
from ..limits import MAX_DOSES, check_count, check_memory, sweep_bytes
from ..outputs import check_output, write_output
from ..physical import TABLE_I, PhysicalParameters
from ..plotting import check_figure, save_figure
from ..results import State
from ..routes import APPROXIMATIONS, DEFAULT_ROUTE, difference_from_full, route_names
from ..treatments import DRUGS
from .app import app
from .exits import finish_all
from .options import (
    AOpt,
    EpsOpt,
    JsonOpt,
    OverwriteOpt,
    ParamsOpt,
    QcOpt,
    QmuOpt,
    VpOpt,
    WOpt,
    build_params,
    console,
    emit,
    format_value,
    guarded,
    naming,
    split_list,
)

#: Routes (:mod:`neurogel.routes`) to the whole-neurite state.
Route = StrEnum("Route", {name: name for name in route_names("neurite")})
#: Routes with a point evaluator: models of the towed axoplasm.
TowRoute = StrEnum("TowRoute", {name: name for name in route_names("point")})


Drug = StrEnum("Drug", {name: name for name in DRUGS})  # type: ignore[misc]

PlotOpt = Annotated[Path | None, typer.Option(
    "--plot", help="Draw the result (PNG or PDF, by the suffix).")]

RouteOpt = Annotated[Route, typer.Option(
    "--route", help=f"Route to the neurite state: {DEFAULT_ROUTE} (steady states of the full "
    "model, the default), metamodel (the closed forms, an approximation: its relative "
    "difference from the full model is printed beside it) or simulation.")]


def _with_units(state: NeuriteState, ph: PhysicalParameters) -> dict[str, Any]:
    """A NeuriteState mapping with its physical values (Pa, pN, um, um/h)."""
    return {**state.to_dict(), **state.physical_values(ph.scales)}


@app.command()
@guarded
def treat(
    drug: Annotated[list[Drug], typer.Option(
        "--drug", help=f"Drug of Table II: {', '.join(DRUGS)}; repeatable, applied in the "
        "order given.")],
    dose: Annotated[list[float] | None, typer.Option(
        "--dose", help="Dose in [0, 1] (fraction of the maximal effect), one per --drug.")
    ] = None,
    dose_response: Annotated[bool, typer.Option(
        "--dose-response", help="Scan the dose of the drug(s), all at the same dose, from 0 "
        "to 1 on the route of --route (and on the full model beside an approximation) and "
        "locate each change of state.")] = False,
    n_doses: Annotated[int, typer.Option("--n-doses", help="Doses of the scan.")] = 41,
    out: Annotated[Path | None, typer.Option(
        "--out", help="Write the dose-response Dataset (.nc file).")] = None,
    plot: Annotated[Path | None, typer.Option(
        "--plot", help="With --dose-response: draw the state bands and the length and "
        "velocity along the dose (PNG or PDF).")] = None,
    overwrite: OverwriteOpt = False,
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    route: RouteOpt = Route[DEFAULT_ROUTE], as_json: JsonOpt = False,
) -> None:
    """Neurite state before and after drug treatments applied in sequence (paper defaults
    unless parameters are given); with --dose-response, the state, length (um) and velocity
    (um/h) along the dose."""
    from ..treatments import Treatment, apply_treatments

    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu, vp=vp)
    if dose_response:
        if dose:
            raise ValueError("--dose-response scans the dose itself: give no --dose")
        _dose_response(" + ".join(drug), p, route.value, n_doses, out, plot, overwrite,
                       as_json)
        return
    for given, option in ((out, "--out"), (plot, "--plot")):
        if given is not None:
            raise ValueError(f"{option} draws or writes the dose-response: use it with "
                             "--dose-response")
    dose = dose or []
    if len(drug) != len(dose):
        raise ValueError(f"give one --dose per --drug: got {len(drug)} drug(s) and "
                         f"{len(dose)} dose(s)")
    treatments = [Treatment(str(d), x) for d, x in zip(drug, dose, strict=True)]
    q = apply_treatments(p, treatments)
    ph_before = PhysicalParameters.from_dimensionless(p, base=phys)
    ph_after = apply_treatments(ph_before, treatments)  # the groups q, to rounding
    before = _answer(p, route.value, ph_before)
    after = _answer(q, route.value, ph_after)
    physical = {k: {"before": v, "after": ph_after.si()[k], "unit": TABLE_I[k].unit}
                for k, v in ph_before.si().items() if ph_after.si()[k] != v}
    out = {"treatments": [t.label() for t in treatments], "route": route.value,
           "parameters_before": p.to_dict(), "parameters_after": q.to_dict(),
           "physical_changed": physical, "before": before, "after": after}
    if as_json:
        emit(out, True)
        finish_all((before["state"], after["state"]))
        return
    changed = {k: (v, q.to_dict()[k]) for k, v in p.to_dict().items() if q.to_dict()[k] != v}
    typer.echo(f"treatments: {', '.join(out['treatments'])}  (route {route.value})")
    for k, (v0, v1) in changed.items():
        typer.echo(f"  {k}: {v0:.6g} -> {v1:.6g}")
    for k, c in physical.items():
        typer.echo(f"  {k}: {c['before']:.6g} -> {c['after']:.6g} {c['unit']}")
    rows = {k: f"{_fmt(before.get(k))} -> {_fmt(after.get(k))}"
            for k in before if k not in ("route",)}
    emit(rows, False, f"neurite state before -> after (route {route.value})")
    finish_all((before["state"], after["state"]))


def _answer(p: Any, route: str, ph: PhysicalParameters) -> dict[str, Any]:
    """The neurite state of ``p`` by ``route`` with its physical values and, for an
    approximation, its distance from the full model
    (:func:`neurogel.routes.difference_from_full`)."""
    from ..neurite.whole import neurite_state

    def solve(name: str) -> NeuriteState:
        return neurite_state(p, name)

    st = solve(route)
    difference = difference_from_full(route, st, solve)
    return {"route": route, **_with_units(st, ph),
            **(difference.to_dict() if difference is not None else {})}


def _dose_response(regimen: str, p: Any, route: str, n_doses: int, out: Path | None,
                   plot: Path | None, overwrite: bool, as_json: bool) -> None:
    """Print (and optionally write) the dose-response of ``regimen`` from ``p`` by ``route``,
    and by the full model beside an approximation with the relative difference of each
    dose (:func:`neurogel.routes.difference_from_full`)."""
    import numpy as np
    from rich.table import Table

    from ..neurite.dose_response import dose_response

    check_count(n_doses, "--n-doses", 2, MAX_DOSES)
    check_memory(sweep_bytes(n_doses), f"--n-doses {n_doses}")
    if out is not None:
        if out.suffix != ".nc":
            raise ValueError(f"--out must end in .nc, got {str(out)!r}")
        check_output(out, option="--out", overwrite=overwrite)
    check_figure(plot, overwrite=overwrite)
    methods = (route, DEFAULT_ROUTE) if route in APPROXIMATIONS else (route,)
    ds = dose_response(regimen, p, np.linspace(0.0, 1.0, n_doses), methods=methods)
    routes = [str(m) for m in ds.route.values]
    differences = _dose_differences(ds, route)
    changes = {m: [{"dose": float(d), "from": str(f), "to": str(t), "boundary": str(b)}
                   for d, f, t, b in zip(*(ds[k].sel(route=m).values for k in (
                       "change_dose", "change_from", "change_to", "change_boundary")),
                       strict=True) if np.isfinite(d)] for m in routes}
    if out is not None:
        from ..cf import write_dataset

        write_output(out, lambda tmp: write_dataset(ds, tmp), option="--out",
                     overwrite=overwrite)
    if plot is not None:
        from ..neurite.dose_response_plot import plot_dose_response

        save_figure(plot_dose_response(ds), plot, overwrite=overwrite)
    if as_json:
        emit({"route": route, "regimen": regimen, "drugs": ds.attrs["drugs"],
              "effects": ds.attrs["effects"], "doses": ds.dose.values.tolist(),
              "routes": {m: {k: ds[k].sel(route=m).values.tolist() for k in (
                  "state_name", "length_um", "velocity_um_per_h", "Q_s", "Q_gc", "Q_mu")}
                  for m in routes},
              "state_changes": changes, "out": str(out) if out else None,
              "plot": str(plot) if plot else None,
              **({"difference_from_full": [d.to_dict() for d in differences]}
                 if differences else {})}, True)
        finish_all(ds.state_name.sel(route=route).values)
        return
    table = Table(title=f"dose-response: {regimen} ({ds.attrs['effects']}), route {route}")
    table.add_column("dose")
    for m in routes:
        short = "meta" if m == "metamodel" else m  # a column header, the caption says
        for quantity in ("state", "l (um)", "V (um/h)"):
            table.add_column(f"{short} {quantity}")
    if differences:
        table.add_column("vs full")
        table.caption = (f"vs full: relative difference of the {route} route from the full "
                         "model (length when static, velocity when motile)")
    for j, d in enumerate(ds.dose.values):
        cells = [f"{d:.3g}"]
        for m in routes:
            r = ds.sel(route=m).isel(dose=j)
            cells += [str(r.state_name.values), f"{float(r.length_um):.4g}",
                      f"{float(r.velocity_um_per_h):.4g}"]
        if differences:
            rel = differences[j].relative_difference
            cells.append(f"{100 * rel:+.3g} %" if rel is not None
                         else f"n/a: {differences[j].reason}")
        table.add_row(*cells)
    console().print(table)
    for m in routes:
        text = "; ".join(f"{c['from']} -> {c['to']} at dose {c['dose']:.4g}"
                         for c in changes[m]) or "none"
        typer.echo(f"state changes ({m}): {text}")
    for written in (out, plot):
        if written is not None:
            typer.echo(f"written: {written}")
    finish_all(ds.state_name.sel(route=route).values)


def _dose_differences(ds: Any, route: str) -> list[Any]:
    """Per dose, the distance of the approximation ``route`` from the full model of the
    dose-response ``ds`` (empty when ``route`` is no approximation)."""
    if route not in APPROXIMATIONS:
        return []

    def state(name: str, j: int) -> NeuriteState:
        r = ds.sel(route=name).isel(dose=j)
        return NeuriteState(State(str(r.state_name.values)), float(r.length),
                            float(r.velocity), float(r.Q_mu), float(r.Q_s), float(r.Q_gc),
                            math.nan, name, str(r.message))

    return [difference_from_full(route, state(route, j), lambda name, j=j: state(name, j))
            for j in range(ds.sizes["dose"])]


def _fmt(v: Any) -> str:
    return format_value(v)


def _loads(text: str, scales: Any) -> list[float]:
    """Dimensionless tip loads of one ``--force``: a force (``10pN``) or a ramp
    ``START:STOP:N`` of ``N >= 2`` evenly spaced forces, each end read as one force
    (:meth:`neurogel.physical.Scales.load_from_force`)."""
    import numpy as np

    if ":" not in text:
        return [scales.load_from_force(text, f"--force {text!r}")]
    parts = text.split(":")
    if len(parts) != 3 or not parts[2].strip().isdigit() or int(parts[2]) < 2:
        raise ValueError(f"--force {text!r}: a ramp reads START:STOP:N with N >= 2 forces, "
                         "e.g. 0pN:30pN:7")
    lo, hi = (scales.load_from_force(p.strip(), f"--force {text!r}") for p in parts[:2])
    return np.linspace(lo, hi, int(parts[2])).tolist()


@app.command()
@guarded
def tow(
    force: Annotated[list[str] | None, typer.Option(
        "--force", help="Tip force with its unit, e.g. 10pN, or a ramp START:STOP:N of N "
        "evenly spaced forces, e.g. 0pN:30pN:7 (repeatable; default: three forces around the "
        "thresholds).")] = None,
    diameter: Annotated[str, typer.Option(
        "--diameter", help="Neurite diameter with its unit.")] = "1um",
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None,
    route: Annotated[TowRoute, typer.Option(
        "--route", help=f"Axoplasm model: {DEFAULT_ROUTE} (the full model, the default), or "
        "the approximations metamodel and eps0 (closed form of eps -> 0), printed with their "
        "relative difference from the full model.")] = TowRoute[DEFAULT_ROUTE],
    plot: PlotOpt = None, overwrite: OverwriteOpt = False,
    as_json: JsonOpt = False,
) -> None:
    """Towing: length (um) or growth velocity (um/h) of the axoplasm pulled by a tip force,
    and the two force thresholds (growth cone lifted)."""
    from ..neurite.towing import thresholds
    from ..neurite.towing import tow as tow_one

    check_figure(plot, overwrite=overwrite)
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu)
    base = phys or PhysicalParameters.from_dimensionless(p)
    with naming("--diameter"):
        ph = base.replace(diameter=diameter)
    s = ph.scales
    loads = [q for f in split_list(force, "--force") for q in _loads(f, s)]
    thr = thresholds(p, route.value, ph)
    thr_difference = difference_from_full(route.value, thr,
                                          lambda name: thresholds(p, name, ph))
    forces = [s.value("force", q) for q in loads] if loads else thr.sample_forces()
    rs, lines = [], []
    for F in forces:
        r = tow_one(p, F, route.value, ph)
        d = difference_from_full(route.value, r, lambda name, F=F: tow_one(p, F, name, ph))
        rs.append({**r.to_dict(), **(d.to_dict() if d is not None else {})})
        lines.append(d.describe() if d is not None else "")
    out = {"route": route.value, "diameter_um": ph.diameter.to("um").magnitude,
           "F_mu_pN": thr.F_mu_pN,
           "F_s_pN": thr.F_s_pN, "Q_mu": thr.Q_mu, "Q_s": thr.Q_s,
           **(thr_difference.to_dict() if thr_difference is not None else {}),
           "responses": rs}
    if plot is not None:
        from ..neurite.towing_plot import plot_towing

        out["plot"] = str(save_figure(plot_towing(out), plot, overwrite=overwrite))
    if as_json:
        emit(out, True)
    else:
        emit({k: v for k, v in out.items() if k != "responses"}, False,
             f"towing thresholds (route {route.value})")
        if thr_difference is not None:
            typer.echo(thr_difference.describe())
        for r, line in zip(rs, lines, strict=True):
            emit({k: r[k] for k in ("force_pN", "Q", "state", "length_um", "velocity_um_per_h",
                                    "message")}, False,
                 f"tip force {r['force_pN']:.4g} pN (route {route.value})")
            if line:
                typer.echo(line)
    finish_all(r["state"] for r in rs)


@app.command()
@guarded
def trends(
    route: RouteOpt = Route[DEFAULT_ROUTE],
    only: Annotated[list[str] | None, typer.Option("--only", help="Trend key(s).")] = None,
    n_doses: Annotated[int, typer.Option(
        "--n-doses", help="Doses of the scan of each tested drug over its range.")] = 41,
    strict: Annotated[bool, typer.Option(
        "--strict", help="Exit with code 1 when a trend is not reproduced.")] = False,
    as_json: JsonOpt = False,
) -> None:
    """Run the paper's experimental trends as checks by the one verdict rule (each tested
    drug scanned over its dose range, from the paper's defaults and from the motile
    reference) and print the predicted state changes."""
    from ..neurite.trends import DOSE_RANGES, run_trends, verdict_counts

    check_count(n_doses, "--n-doses", 2, MAX_DOSES)
    results = run_trends(route.value, keys=only, n_doses=n_doses)
    counts = verdict_counts(results)
    failed = [r.key for r in results if r.verdict == "not reproduced"]
    if as_json:
        emit({"route": route.value, "dose_ranges": DOSE_RANGES, "counts": counts,
              "results": [r.to_dict() for r in results], "not_reproduced": failed}, True)
        if strict and failed:
            raise typer.Exit(code=1)
        return
    typer.echo(f"trends (route {route.value})")
    for r in results:
        typer.echo(r.report())
    typer.echo("summary: " + ", ".join(f"{n} {v}" for v, n in counts.items()))
    if strict and failed:
        typer.echo(f"error: trend(s) not reproduced: {', '.join(failed)}", err=True)
        raise typer.Exit(code=1)


@app.command("compare-routes")
@guarded
def compare_routes_cmd(
    simulate: Annotated[bool, typer.Option("--simulate/--no-simulate",
                                           help="Also run the coupled simulation.")] = False,
    n_cells: Annotated[int, typer.Option("--n-cells", help="Cells of the simulation.")] = 100,
    grid: Annotated[bool, typer.Option(
        "--eps-qmu-grid", help="Summarise the ratios on a 6 x 13 grid of eps and Qmu instead "
        "of the points.")] = False,
    as_json: JsonOpt = False,
) -> None:
    """Whole-neurite state by the meta-model and the full model (steady coupled, optionally
    simulated) at points across the phase diagram, eps = 1e-3 and 1."""
    from ..neurite.compare import (
        compare_grid,
        compare_routes,
        comparison_points,
        summarize_grid,
        to_dataset,
    )

    if grid:
        import numpy as np

        from ..parameters import PAPER_DEFAULTS

        ds = compare_grid(PAPER_DEFAULTS, ("eps", np.logspace(-4, 1, 6)),
                          ("Qmu", np.linspace(-0.06, 0.06, 13)))
        summary = summarize_grid(ds)
        per_eps = {f"velocity_ratio_eps={e:g}": float(ds.velocity_ratio.sel(x=e).median())
                   for e in ds.x.values}
        emit({**summary, **per_eps}, as_json, "full / meta-model on the eps-Qmu grid")
        return

    rows = compare_routes(comparison_points(), simulate=simulate, n_cells=n_cells)
    if as_json:
        ds = to_dataset(rows)
        emit({"route": ds.attrs["route"],
              "points": {str(pt): {k: ds[k].sel(point=pt).item() for k in ds.data_vars}
                         for pt in ds.point.values},
              "messages": {r.label: r.full_message for r in rows}}, True)
        return
    typer.echo("routes: meta = metamodel, full = the full model (steady coupled)"
               + (", sim = coupled simulation" if simulate else "")
               + "; meta vs full: relative difference of the static length (static) or the "
               "velocity (motile)")
    for r in rows:
        typer.echo(r.row())
