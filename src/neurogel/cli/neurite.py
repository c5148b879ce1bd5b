"""Commands of the whole neurite: ``treat`` (drugs of Table II), ``tow`` (towing) and ``trends``
(the paper's experimental trends as checks)."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any

import typer

from ..analytic.neurite import NeuriteState
from ..outputs import check_output, write_output
from ..physical import TABLE_I, PhysicalParameters
from ..routes import route_names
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
    dose: Annotated[list[float] | None, typer.Option(
        "--dose", help="Dose in [0, 1] (fraction of the maximal effect), one per --drug.")
    ] = None,
    dose_response: Annotated[bool, typer.Option(
        "--dose-response", help="Scan the dose of the drug(s), all at the same dose, from 0 "
        "to 1 on both routes and locate each change of state.")] = False,
    n_doses: Annotated[int, typer.Option("--n-doses", help="Doses of the scan.")] = 41,
    out: Annotated[Path | None, typer.Option(
        "--out", help="Write the dose-response Dataset (.nc file).")] = None,
    overwrite: OverwriteOpt = False,
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    route: RouteOpt = Route.metamodel, as_json: JsonOpt = False,
) -> None:
    """Neurite state before and after drug treatments applied in sequence (paper defaults
    unless parameters are given); with --dose-response, the state, length (um) and velocity
    (um/h) along the dose on the full model and the meta-model."""
    from ..neurite.whole import neurite_state
    from ..treatments import Treatment, apply_treatments

    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu, vp=vp)
    if dose_response:
        if dose:
            raise ValueError("--dose-response scans the dose itself: give no --dose")
        _dose_response(" + ".join(drug), p, n_doses, out, overwrite, as_json)
        return
    if out is not None:
        raise ValueError("--out writes the dose-response: use it with --dose-response")
    dose = dose or []
    if len(drug) != len(dose):
        raise ValueError(f"give one --dose per --drug: got {len(drug)} drug(s) and "
                         f"{len(dose)} dose(s)")
    treatments = [Treatment(str(d), x) for d, x in zip(drug, dose, strict=True)]
    q = apply_treatments(p, treatments)
    ph_before = PhysicalParameters.from_dimensionless(p, base=phys)
    ph_after = apply_treatments(ph_before, treatments)  # the groups q, to rounding
    before = _with_units(neurite_state(p, route.value), ph_before)
    after = _with_units(neurite_state(q, route.value), ph_after)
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
    emit(rows, False, "neurite state before -> after")
    finish_all((before["state"], after["state"]))


def _dose_response(regimen: str, p: Any, n_doses: int, out: Path | None, overwrite: bool,
                   as_json: bool) -> None:
    """Print (and optionally write) the dose-response of ``regimen`` from ``p``."""
    import numpy as np
    from rich.table import Table

    from ..neurite.dose_response import dose_response

    if n_doses < 2:
        raise ValueError(f"--n-doses must be >= 2, got {n_doses}")
    if out is not None:
        if out.suffix != ".nc":
            raise ValueError(f"--out must end in .nc, got {str(out)!r}")
        check_output(out, option="--out", overwrite=overwrite)
    ds = dose_response(regimen, p, np.linspace(0.0, 1.0, n_doses))
    routes = [str(m) for m in ds.route.values]
    changes = {m: [{"dose": float(d), "from": str(f), "to": str(t), "boundary": str(b)}
                   for d, f, t, b in zip(*(ds[k].sel(route=m).values for k in (
                       "change_dose", "change_from", "change_to", "change_boundary")),
                       strict=True) if np.isfinite(d)] for m in routes}
    if out is not None:
        write_output(out, lambda tmp: ds.to_netcdf(tmp, engine="h5netcdf"), option="--out",
                     overwrite=overwrite)
    if as_json:
        emit({"regimen": regimen, "drugs": ds.attrs["drugs"], "effects": ds.attrs["effects"],
              "doses": ds.dose.values.tolist(),
              "routes": {m: {k: ds[k].sel(route=m).values.tolist() for k in (
                  "state_name", "length_um", "velocity_um_per_h", "Q_s", "Q_gc", "Q_mu")}
                  for m in routes},
              "state_changes": changes, "out": str(out) if out else None}, True)
        finish_all(ds.state_name.values.ravel())
        return
    table = Table(title=f"dose-response: {regimen} ({ds.attrs['effects']})")
    table.add_column("dose")
    for m in routes:
        short = "meta" if m == "metamodel" else m
        table.add_column(f"{short} state")
        table.add_column(f"{short} l (um)")
        table.add_column(f"{short} V (um/h)")
    for j, d in enumerate(ds.dose.values):
        cells = [f"{d:.3g}"]
        for m in routes:
            r = ds.sel(route=m).isel(dose=j)
            cells += [str(r.state_name.values), f"{float(r.length_um):.4g}",
                      f"{float(r.velocity_um_per_h):.4g}"]
        table.add_row(*cells)
    console().print(table)
    for m in routes:
        text = "; ".join(f"{c['from']} -> {c['to']} at dose {c['dose']:.4g}"
                         for c in changes[m]) or "none"
        typer.echo(f"state changes ({m}): {text}")
    if out is not None:
        typer.echo(f"written: {out}")
    finish_all(ds.state_name.values.ravel())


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
    route: RouteOpt = Route.full,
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

    results = run_trends(route.value, keys=only, n_doses=n_doses)
    counts = verdict_counts(results)
    failed = [r.key for r in results if r.verdict == "not reproduced"]
    if as_json:
        emit({"route": route.value, "dose_ranges": DOSE_RANGES, "counts": counts,
              "results": [r.to_dict() for r in results], "not_reproduced": failed}, True)
        if strict and failed:
            raise typer.Exit(code=1)
        return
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
        emit({"points": {str(pt): {k: ds[k].sel(point=pt).item() for k in ds.data_vars}
                         for pt in ds.point.values},
              "messages": {r.label: r.full_message for r in rows}}, True)
        return
    for r in rows:
        typer.echo(f"{r.row()} | full/meta: V x {r.ratio('velocity'):.3g}, "
                   f"l x {r.ratio('length'):.3g}")
