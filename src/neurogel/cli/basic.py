"""Commands of the closed forms: ``params``, ``state``, ``static``, ``threshold``."""

from __future__ import annotations

from enum import StrEnum
from typing import Annotated, Any

import typer

from ..parameters import Dimensionless
from ..physical import PhysicalParameters
from ..routes import get_route, route_names, static_state
from .app import app
from .exits import finish
from .options import (
    AOpt,
    EpsOpt,
    JsonOpt,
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

#: Routes (:mod:`neurogel.routes`) with a point evaluator: static lengths.
StaticMethod = StrEnum("StaticMethod", {name: name for name in route_names("point")})
#: Routes with a threshold evaluator: stalling thresholds.
ThresholdMethod = StrEnum("ThresholdMethod", {name: name for name in route_names("threshold")})
#: Routes with a neurite evaluator: whole-neurite states.
StateMethod = StrEnum("StateMethod", {name: name for name in route_names("neurite")})


def _physical_view(p: Dimensionless, phys: PhysicalParameters | None) -> PhysicalParameters:
    return phys if phys is not None else PhysicalParameters.from_dimensionless(p)


@app.command()
@guarded
def params(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Show the dimensionless groups, derived widths and the characteristic scales."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp)
    ph = _physical_view(p, phys)
    s = ph.scales
    out: dict[str, Any] = dict(p.to_dict())
    out.update(
        density_layer_width=p.density_layer_width,
        velocity_layer_width=p.velocity_layer_width,
        Q_gc=p.Q_gc,
        length_scale_um=s.length.magnitude,
        hydrodynamic_length_um=s.hydrodynamic_length.magnitude,
        time_scale_s=s.time.magnitude,
        velocity_scale_um_per_h=s.velocity.magnitude,
        stress_scale_Pa=s.stress.magnitude,
        physical={k: v for k, v in ph.to_dict().items()},
    )
    if not as_json:
        out.pop("physical")
    emit(out, as_json, "neurogel parameters")


@app.command()
@guarded
def state(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    method: Annotated[StateMethod, typer.Option("--method", help="Route.")] = StateMethod.metamodel,
    as_json: JsonOpt = False,
) -> None:
    """Whole-neurite state (collapse/static/motile) from the three stall loads."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu, vp=vp)
    st = get_route(method.value, "neurite").neurite(p)  # type: ignore[misc]
    res = {**st.to_dict(), **st.physical_values(_physical_view(p, phys).scales)}
    emit(res, as_json, f"neurite state ({method.value})")
    finish(res["state"])


@app.command()
@guarded
def static(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None,
    method: Annotated[StaticMethod, typer.Option("--method", help="Route.")] = StaticMethod.eps0,
    as_json: JsonOpt = False,
) -> None:
    """Static length of the axoplasm at the load --Q."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu)
    r = static_state(p, method.value)
    scales = _physical_view(p, phys).scales
    out: dict[str, Any] = {"method": method.value, "Q": p.Q, "length": r.length, "Q_s": r.Q_s,
                           "status": int(r.status), "message": r.message,
                           "state": r.state.value}
    out.update({k: v for k, v in r.physical_values(scales).items() if k == "length_um"})
    emit(out, as_json, "static length")
    if not r.success and not as_json:
        typer.echo(r.message, err=True)
    finish(out["state"])


@app.command()
@guarded
def threshold(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None,
    method: Annotated[ThresholdMethod, typer.Option("--method", help="Route.")] = (
        ThresholdMethod.eps0),
    as_json: JsonOpt = False,
) -> None:
    """Stalling threshold Q_s of the axoplasm (Q_s0 for eps -> 0)."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu)
    r = get_route(method.value, "threshold").threshold(p)  # type: ignore[misc]
    out: dict[str, Any] = {"method": method.value, "Q_mu": p.Qmu, "Q_s": r.Q_s,
                           "status": int(r.status), "message": r.message}
    out.update(r.physical_values(_physical_view(p, phys).scales))
    emit(out, as_json, "stalling threshold")
    finish(status=out["status"])
