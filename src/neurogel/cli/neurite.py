"""Commands of the whole neurite: ``treat`` (drugs of Table II), ``tow`` (towing) and ``trends``
(the paper's experimental trends as checks)."""

from __future__ import annotations

import math
from enum import StrEnum
from typing import Annotated, Any

import typer

from ..analytic.neurite import NeuriteState
from ..physical import PhysicalParameters
from ..routes import route_names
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
    console,
    emit,
    guarded,
    to_jsonable,
)

#: Routes (:mod:`neurogel.routes`) to the whole-neurite state.
Route = StrEnum("Route", {name: name for name in route_names("neurite")})
#: Routes with a point evaluator: models of the towed axoplasm.
TowMethod = StrEnum("TowMethod", {name: name for name in route_names("point")})


RouteOpt = Annotated[Route, typer.Option("--method", help="Route to the neurite state.")]


def _with_units(state: NeuriteState, ph: PhysicalParameters) -> dict[str, Any]:
    """A NeuriteState mapping with its physical values (Pa, pN, um, um/h)."""
    return {**state.to_dict(), **state.physical_values(ph.scales)}


@app.command()
@guarded
def treat(
    drug: Annotated[list[str], typer.Option("--drug", help="Drug of Table II (repeatable).")],
    dose: Annotated[list[float], typer.Option(
        "--dose", help="Dose in [0, 1] (fraction of the maximal effect), one per --drug.")],
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    method: RouteOpt = Route.metamodel, as_json: JsonOpt = False,
) -> None:
    """Neurite state before and after drug treatments applied in sequence (paper defaults
    unless parameters are given)."""
    from ..neurite.whole import neurite_state
    from ..treatments import Treatment, apply_treatments

    if len(drug) != len(dose):
        raise ValueError(f"give one --dose per --drug: got {len(drug)} drug(s) and "
                         f"{len(dose)} dose(s)")
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu, vp=vp)
    treatments = [Treatment(d, x) for d, x in zip(drug, dose, strict=True)]
    q = apply_treatments(p, treatments)
    ph_before = phys or PhysicalParameters.from_dimensionless(p)
    ph_after = PhysicalParameters.from_dimensionless(q, base=ph_before)
    before = _with_units(neurite_state(p, method.value), ph_before)
    after = _with_units(neurite_state(q, method.value), ph_after)
    out = {"treatments": [t.label() for t in treatments], "method": method.value,
           "parameters_before": p.to_dict(), "parameters_after": q.to_dict(),
           "before": before, "after": after}
    if as_json:
        emit(out, True)
        finish_all((before["state"], after["state"]))
        return
    changed = {k: (v, q.to_dict()[k]) for k, v in p.to_dict().items() if q.to_dict()[k] != v}
    console.print(f"treatments: {', '.join(out['treatments'])}  (method {method.value})")
    for k, (v0, v1) in changed.items():
        console.print(f"  {k}: {v0:.6g} -> {v1:.6g}")
    rows = {k: f"{_fmt(before.get(k))} -> {_fmt(after.get(k))}"
            for k in before if k not in ("method",)}
    emit(rows, False, "neurite state before -> after")
    finish_all((before["state"], after["state"]))


def _fmt(v: Any) -> str:
    v = to_jsonable(v)
    return f"{v:.6g}" if isinstance(v, float) else str(v)


@app.command()
@guarded
def tow(
    force: Annotated[list[float], typer.Option("--force", help="Tip force in pN (repeatable).")
                     ] = None,  # type: ignore[assignment]
    diameter: Annotated[float, typer.Option("--diameter", help="Neurite diameter in um.")] = 1.0,
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None,
    method: Annotated[TowMethod, typer.Option("--method", help="Axoplasm model.")
                      ] = TowMethod.metamodel,
    as_json: JsonOpt = False,
) -> None:
    """Towing: length (um) or growth velocity (um/h) of the axoplasm pulled by a tip force,
    and the two force thresholds (growth cone lifted)."""
    from ..neurite.towing import thresholds
    from ..neurite.towing import tow as tow_one

    if not (math.isfinite(diameter) and diameter > 0):
        raise ValueError(f"--diameter must be a positive length in um, got {diameter!r}")
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu)
    ph = (phys or PhysicalParameters.from_dimensionless(p)).replace(diameter=f"{diameter} um")
    thr = thresholds(p, method.value, ph)
    forces = list(force) if force else thr.sample_forces()
    rs = [tow_one(p, F, method.value, ph).to_dict() for F in forces]
    out = {"method": method.value, "diameter_um": diameter, "F_mu_pN": thr.F_mu_pN,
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
    method: RouteOpt = Route.metamodel,
    only: Annotated[list[str] | None, typer.Option("--only", help="Trend key(s).")] = None,
    scan: Annotated[bool, typer.Option("--scan/--no-scan",
                                       help="Also scan the tested dose over [0, 1].")] = True,
    as_json: JsonOpt = False,
) -> None:
    """Run the paper's experimental trends as checks and print the predicted state changes."""
    from ..neurite.trends import DOSES, run_trends

    results = run_trends(method.value, scan=scan and method is Route.metamodel, keys=only)
    if as_json:
        emit({"method": method.value, "doses": DOSES,
              "results": [r.to_dict() for r in results]}, True)
        return
    typer.echo("dose table: " + ", ".join(f"{k} {v:g}" for k, v in DOSES.items()))
    for r in results:
        typer.echo(r.report())
    counts = {v: sum(r.verdict == v for r in results)
              for v in ("reproduced", "not reproduced", "vacuous", "negligible")}
    typer.echo("summary: " + ", ".join(f"{n} {v}" for v, n in counts.items()))


@app.command("compare-routes")
@guarded
def compare_routes_cmd(
    simulate: Annotated[bool, typer.Option("--simulate/--no-simulate",
                                           help="Also run the coupled simulation.")] = False,
    n_cells: Annotated[int, typer.Option("--n-cells", help="Cells of the simulation.")] = 100,
    grid: Annotated[bool, typer.Option("--grid/--no-grid",
                                       help="Summarise an eps-Qmu grid instead.")] = False,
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
