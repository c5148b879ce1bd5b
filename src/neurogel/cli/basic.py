"""Commands of the closed forms: ``params``, ``state``, ``static``, ``threshold``."""

from __future__ import annotations

from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..outputs import check_output
from ..parameters import ParameterError
from ..physical import PhysicalParameters, Scales
from ..routes import DEFAULT_ROUTE, difference_from_full, get_route, route_names, static_state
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
    emit_answer,
    guarded,
    parameter_summary,
    save_parameters,
)

if TYPE_CHECKING:
    from ..parameters import Dimensionless

#: Routes (:mod:`neurogel.routes`) with a point evaluator: static lengths.
StaticRoute = StrEnum("StaticRoute", {name: name for name in route_names("point")})
#: Routes with a threshold evaluator: stalling thresholds.
ThresholdRoute = StrEnum("ThresholdRoute", {name: name for name in route_names("threshold")})
#: Routes with a neurite evaluator: whole-neurite states.
StateRoute = StrEnum("StateRoute", {name: name for name in route_names("neurite")})

_ROUTES_HELP = (f"Default {DEFAULT_ROUTE}: the full model, Eq. (16) (steady solvers). "
                "Approximations, also printing their relative difference from the full "
                "model: eps0, closed form of the limit eps -> 0 (Eqs. (21)-(22)); metamodel, "
                "the meta-model front law (Eq. (25)). Others: see docs/cli.md.")


def _scales(p: Dimensionless, phys: PhysicalParameters | None) -> Scales:
    """Scales of the physical set given, or of Table I's set with these groups (no pint)."""
    return phys.scales if phys is not None else Scales.at(p)


@app.command()
@guarded
def params(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    save: Annotated[Path | None, typer.Option(
        "--save", help="Write the parameter set to a file that every --params reads back: "
        ".toml (a [physical] table with units, the groups it implies as comments) or .json "
        "(the layout of --json).")] = None,
    overwrite: OverwriteOpt = False, as_json: JsonOpt = False,
) -> None:
    """Show the dimensionless groups, derived widths and the characteristic scales."""
    if save is not None:
        check_output(save, option="--save", overwrite=overwrite)
        if save.suffix.lower() not in (".toml", ".json"):
            raise ParameterError(f"--save must end in .toml or .json, got {str(save)!r}")
    p, phys = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp)
    if phys is not None and p != phys.to_dimensionless():  # flags over a physical file
        phys = PhysicalParameters.from_dimensionless(p, base=phys)
    out = parameter_summary(p, phys)
    if save is not None:
        save_parameters(save, out)
    if not as_json:
        physical = out.pop("physical")
        out.update({f"{k} ({q['unit']})": q["value"] for k, q in physical.items()})
    emit(out, as_json, "neurogel parameters")


@app.command()
@guarded
def state(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    route: Annotated[StateRoute, typer.Option(
        "--route", help=f"Default {DEFAULT_ROUTE}: steady states of the full model coupled to "
        "the growth cone. metamodel: closed forms of the three stall loads (Eqs. (22), (25), "
        "(33)), with its relative difference from the full model.")
    ] = StateRoute[DEFAULT_ROUTE],
    as_json: JsonOpt = False,
) -> None:
    """Whole-neurite state (collapse/static/motile) from the three stall loads."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu, vp=vp)

    def solve(name: str) -> Any:
        return get_route(name, "neurite").neurite(p)  # type: ignore[misc]

    st = solve(route.value)
    res = {"route": route.value, **st.to_dict(), **st.physical_values(_scales(p, phys))}
    emit_answer(res, difference_from_full(route.value, st, solve), as_json,
                f"neurite state (route {route.value})")
    finish(res["state"])


@app.command()
@guarded
def static(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None,
    route: Annotated[StaticRoute, typer.Option("--route", help=_ROUTES_HELP)] = (
        StaticRoute[DEFAULT_ROUTE]),
    as_json: JsonOpt = False,
) -> None:
    """Static length of the axoplasm at the load --Q."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu)
    r = static_state(p, route.value)
    difference = difference_from_full(route.value, r, lambda name: static_state(p, name))
    s = _scales(p, phys)
    out: dict[str, Any] = {"route": route.value, "Q": p.Q, "length": r.length, "Q_s": r.Q_s,
                           "status": int(r.status), "message": r.message,
                           "state": r.state.value}
    out.update(Q_Pa=s.value("stress", p.Q), Q_pN=s.value("force", p.Q))
    out.update(r.physical_values(s))
    emit_answer(out, difference, as_json, f"static length (route {route.value})")
    if not r.success and not as_json:
        typer.echo(r.message, err=True)
    finish(out["state"])


@app.command()
@guarded
def threshold(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None,
    route: Annotated[ThresholdRoute, typer.Option("--route", help=_ROUTES_HELP)] = (
        ThresholdRoute[DEFAULT_ROUTE]),
    as_json: JsonOpt = False,
) -> None:
    """Stalling threshold Q_s of the axoplasm (Q_s0 for eps -> 0)."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu)

    def solve(name: str) -> Any:
        return get_route(name, "threshold").threshold(p)  # type: ignore[misc]

    r = solve(route.value)
    s = _scales(p, phys)
    out: dict[str, Any] = {"route": route.value, "Q_mu": p.Qmu, "Q_s": r.Q_s,
                           "status": int(r.status), "message": r.message}
    out.update(Q_mu_Pa=s.value("stress", p.Qmu), Q_mu_pN=s.value("force", p.Qmu))
    out.update(r.physical_values(s))
    emit_answer(out, difference_from_full(route.value, r, solve), as_json,
                f"stalling threshold (route {route.value})")
    finish(status=out["status"])
