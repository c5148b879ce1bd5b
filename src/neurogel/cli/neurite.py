"""Commands of the whole neurite: ``treat`` (drugs of Table II), ``tow`` (towing) and ``trends``
(the paper's experimental trends as checks)."""

from __future__ import annotations

from enum import StrEnum
from typing import Annotated, Any

import typer

from ..analytic.neurite import NeuriteState
from ..physical import PhysicalParameters
from ..routes import route_names
from ..treatments import DRUGS
from .app import app
from .exits import finish_all
from .options import (
    AOpt,
    EpsOpt,
    JsonOpt,
    ParamsOpt,
    QcOpt,
    QmuOpt,
    VpOpt,
    WOpt,
    build_params,
    emit,
    format_value,
    guarded,
)

#: Routes (:mod:`neurogel.routes`) to the whole-neurite state.
Route = StrEnum("Route", {name: name for name in route_names("neurite")})
#: Routes with a point evaluator: models of the towed axoplasm.
TowRoute = StrEnum("TowRoute", {name: name for name in route_names("point")})


Drug = StrEnum("Drug", {name: name for name in DRUGS})  # type: ignore[misc]

RouteOpt = Annotated[Route, typer.Option(
    "--route", help="Route to the neurite state: metamodel (closed forms) or full (steady "
    "states of the full model).")]


def _with_units(state: NeuriteState, ph: PhysicalParameters) -> dict[str, Any]:
    """A NeuriteState mapping with its physical values (Pa, pN, um, um/h)."""
    return {**state.to_dict(), **state.physical_values(ph.scales)}


@app.command()
@guarded
def treat(
    drug: Annotated[list[Drug], typer.Option(
        "--drug", help=f"Drug of Table II: {', '.join(DRUGS)}; repeatable, applied in the "
        "order given.")],
    dose: Annotated[list[float], typer.Option(
        "--dose", help="Dose in [0, 1] (fraction of the maximal effect), one per --drug.")],
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    route: RouteOpt = Route.metamodel, as_json: JsonOpt = False,
) -> None:
    """Neurite state before and after drug treatments applied in sequence (paper defaults
    unless parameters are given)."""
    from ..neurite.whole import neurite_state
    from ..treatments import Treatment, apply_treatments

    if len(drug) != len(dose):
        raise ValueError(f"give one --dose per --drug: got {len(drug)} drug(s) and "
                         f"{len(dose)} dose(s)")
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu, vp=vp)
    treatments = [Treatment(str(d.value), x) for d, x in zip(drug, dose, strict=True)]
    q = apply_treatments(p, treatments)
    ph_before = phys or PhysicalParameters.from_dimensionless(p)
    ph_after = PhysicalParameters.from_dimensionless(q, base=ph_before)
    before = _with_units(neurite_state(p, route.value), ph_before)
    after = _with_units(neurite_state(q, route.value), ph_after)
    out = {"treatments": [t.label() for t in treatments], "route": route.value,
           "parameters_before": p.to_dict(), "parameters_after": q.to_dict(),
           "before": before, "after": after}
    if as_json:
        emit(out, True)
        finish_all((before["state"], after["state"]))
        return
    changed = {k: (v, q.to_dict()[k]) for k, v in p.to_dict().items() if q.to_dict()[k] != v}
    typer.echo(f"treatments: {', '.join(out['treatments'])}  (route {route.value})")
    for k, (v0, v1) in changed.items():
        typer.echo(f"  {k}: {v0:.6g} -> {v1:.6g}")
    rows = {k: f"{_fmt(before.get(k))} -> {_fmt(after.get(k))}"
            for k in before if k not in ("route",)}
    emit(rows, False, "neurite state before -> after")
    finish_all((before["state"], after["state"]))


def _fmt(v: Any) -> str:
    return format_value(v)


@app.command()
@guarded
def tow(
    force: Annotated[list[str] | None, typer.Option(
        "--force", help="Tip force with its unit, e.g. 10pN (repeatable; default: three forces "
        "around the thresholds).")] = None,
    diameter: Annotated[str, typer.Option(
        "--diameter", help="Neurite diameter with its unit.")] = "1um",
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None,
    route: Annotated[TowRoute, typer.Option(
        "--route", help="Axoplasm model: metamodel, eps0 (closed form of eps -> 0) or full.")
                     ] = TowRoute.metamodel,
    as_json: JsonOpt = False,
) -> None:
    """Towing: length (um) or growth velocity (um/h) of the axoplasm pulled by a tip force,
    and the two force thresholds (growth cone lifted)."""
    from ..neurite.towing import thresholds
    from ..neurite.towing import tow as tow_one

    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu)
    ph = (phys or PhysicalParameters.from_dimensionless(p)).replace(diameter=diameter)
    thr = thresholds(p, route.value, ph)
    s = ph.scales
    forces = ([s.value("force", s.load_from_force(f)) for f in force] if force else
              thr.sample_forces())
    rs = [tow_one(p, F, route.value, ph).to_dict() for F in forces]
    out = {"route": route.value, "diameter_um": ph.diameter.to("um").magnitude,
           "F_mu_pN": thr.F_mu_pN,
           "F_s_pN": thr.F_s_pN, "Q_mu": thr.Q_mu, "Q_s": thr.Q_s, "responses": rs}
    if as_json:
        emit(out, True)
    else:
        emit({k: v for k, v in out.items() if k != "responses"}, False, "towing thresholds")
        for r in rs:
            emit({k: r[k] for k in ("force_pN", "Q", "state", "length_um", "velocity_um_per_h",
                                    "message")}, False, f"tip force {r['force_pN']:.4g} pN")
    finish_all(r["state"] for r in rs)


@app.command()
@guarded
def trends(
    route: RouteOpt = Route.metamodel,
    only: Annotated[list[str] | None, typer.Option("--only", help="Trend key(s).")] = None,
    scan: Annotated[bool, typer.Option("--scan/--no-scan",
                                       help="Also scan the tested dose over [0, 1].")] = True,
    strict: Annotated[bool, typer.Option(
        "--strict", help="Exit with code 1 when a trend is not reproduced.")] = False,
    as_json: JsonOpt = False,
) -> None:
    """Run the paper's experimental trends as checks and print the predicted state changes."""
    from ..neurite.trends import DOSES, run_trends

    results = run_trends(route.value, scan=scan and route is Route.metamodel, keys=only)
    failed = [r.key for r in results if r.verdict == "not reproduced"]
    if as_json:
        emit({"route": route.value, "doses": DOSES,
              "results": [r.to_dict() for r in results], "not_reproduced": failed}, True)
        if strict and failed:
            raise typer.Exit(code=1)
        return
    typer.echo("dose table: " + ", ".join(f"{k} {v:g}" for k, v in DOSES.items()))
    for r in results:
        typer.echo(r.report())
    counts = {v: sum(r.verdict == v for r in results)
              for v in ("reproduced", "not reproduced", "vacuous", "negligible")}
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
        emit({"points": {str(pt): {k: ds[k].sel(point=pt).item() for k in ds.data_vars}
                         for pt in ds.point.values},
              "messages": {r.label: r.full_message for r in rows}}, True)
        return
    for r in rows:
        typer.echo(f"{r.row()} | full/meta: V x {r.ratio('velocity'):.3g}, "
                   f"l x {r.ratio('length'):.3g}")
