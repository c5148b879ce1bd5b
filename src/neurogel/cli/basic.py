"""Commands of the closed forms: ``params``, ``state``, ``static``, ``threshold``."""

from __future__ import annotations

import math
from enum import Enum
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..physical import TABLE_I, PhysicalParameters, Scales, si_from_dimensionless
from .app import app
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

if TYPE_CHECKING:
    from ..parameters import Dimensionless


class StaticRoute(str, Enum):
    """Routes to static lengths and thresholds."""

    eps0 = "eps0"
    metamodel = "metamodel"
    full = "full"


class StateRoute(str, Enum):
    """Routes to the whole-neurite state."""

    metamodel = "metamodel"
    full = "full"


RouteOpt = Annotated[StaticRoute, typer.Option(
    "--route", help="eps0: closed form of the limit eps -> 0 (Eqs. (21)-(22)); metamodel: "
    "the meta-model front law (Eq. (25)); full: the full model, Eq. (16) (collocation).")]


def _scales(p: Dimensionless, phys: PhysicalParameters | None) -> Scales:
    """Scales of the physical set given, or of Table I's set with these groups (no pint)."""
    return phys.scales if phys is not None else Scales.at(p)


@app.command()
@guarded
def params(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Show the dimensionless groups, derived widths and the characteristic scales."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp)
    s = _scales(p, phys)
    si = phys.si() if phys is not None else si_from_dimensionless(p)
    out: dict[str, Any] = dict(p.to_dict())
    out.update(
        density_layer_width=p.density_layer_width,
        velocity_layer_width=p.velocity_layer_width,
        Q_gc=p.Q_gc,
        length_scale_um=s.value("length", 1.0),
        hydrodynamic_length_um=s.value("hydrodynamic_length", 1.0),
        time_scale_s=s.si("time"),
        velocity_scale_um_per_h=s.value("velocity", 1.0),
        stress_scale_Pa=s.value("stress", 1.0),
        force_scale_pN=s.value("force", 1.0),
    )
    physical = {k: {"value": v, "unit": TABLE_I[k].unit} for k, v in si.items()}
    if as_json:
        out["physical"] = physical
    else:
        out.update({f"{k} ({q['unit']})": q["value"] for k, q in physical.items()})
    emit(out, as_json, "neurogel parameters")


def _state_physical(result: dict[str, Any], s: Scales) -> None:
    for key in ("Q_mu", "Q_s", "Q_gc", "Q_tip"):
        if key in result and isinstance(result[key], float) and math.isfinite(result[key]):
            result[f"{key}_Pa"] = s.value("stress", result[key])
            result[f"{key}_pN"] = s.value("force", result[key])
    if isinstance(result.get("length"), float):
        result["length_um"] = s.value("length", result["length"])
    if isinstance(result.get("velocity"), float):
        result["velocity_um_per_h"] = s.value("velocity", result["velocity"])


@app.command()
@guarded
def state(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None, vp: VpOpt = None,
    route: Annotated[StateRoute, typer.Option(
        "--route", help="metamodel: closed forms of the three stall loads (Eqs. (22), (25), "
        "(33)); full: steady states of the full model coupled to the growth cone.")
    ] = StateRoute.metamodel,
    as_json: JsonOpt = False,
) -> None:
    """Whole-neurite state (collapse/static/motile) from the three stall loads."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu, vp=vp)
    if route is StateRoute.metamodel:
        from ..analytic import neurite

        res = neurite.neurite_state_metamodel(p).to_dict()
    else:
        from ..neurite.whole import neurite_state_full

        res = neurite_state_full(p).to_dict()
    res = dict(res)
    _state_physical(res, _scales(p, phys))
    emit(res, as_json, f"neurite state ({route.value})")


@app.command()
@guarded
def static(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None,
    route: RouteOpt = StaticRoute.eps0, as_json: JsonOpt = False,
) -> None:
    """Static length of the axoplasm at the load --Q."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu)
    out: dict[str, Any] = {"route": route.value, "Q": p.Q}
    if route is StaticRoute.eps0:
        from ..analytic import static_eps0

        r = static_eps0.static_length(p)
        out.update(length=r.length, Q_s=r.Q_s0, status=int(r.status), message=r.message)
    elif route is StaticRoute.metamodel:
        from ..analytic import metamodel

        length = metamodel.static_length(p)
        ok = 0.0 < length < math.inf
        out.update(length=length if ok else math.nan, Q_s=metamodel.threshold(p),
                   status=0 if ok else -6,
                   message="" if ok else "No static state: Q is outside (Qmu, Q_s).")
    else:
        from ..axoplasm.steady import solve_static, stalling_threshold

        r = solve_static(p)
        out.update(length=r.length, Q_s=stalling_threshold(p).Q_s, status=int(r.status),
                   message=r.message)
    out["state"] = ("static" if out["status"] >= 0 else
                    ("collapse" if p.Q <= p.Qmu else "motile"))
    s = _scales(p, phys)
    out["Q_Pa"] = s.value("stress", p.Q)
    out["Q_pN"] = s.value("force", p.Q)
    out["length_um"] = s.value("length", out["length"])
    emit(out, as_json, "static length")
    if out["status"] < 0 and not as_json:
        typer.echo(out["message"], err=True)


@app.command()
@guarded
def threshold(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None,
    route: RouteOpt = StaticRoute.eps0, as_json: JsonOpt = False,
) -> None:
    """Stalling threshold Q_s of the axoplasm (Q_s0 for eps -> 0)."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu)
    out: dict[str, Any] = {"route": route.value, "Q_mu": p.Qmu}
    if route is StaticRoute.eps0:
        from ..analytic import static_eps0

        out.update(Q_s=static_eps0.threshold(p), status=0, message="closed form")
    elif route is StaticRoute.metamodel:
        from ..analytic import metamodel

        out.update(Q_s=metamodel.threshold(p), status=0, message="closed form")
    else:
        from ..axoplasm.steady import stalling_threshold

        r = stalling_threshold(p)
        out.update(Q_s=r.Q_s, status=int(r.status), message=r.message)
    s = _scales(p, phys)
    for key in ("Q_mu", "Q_s"):
        out[f"{key}_Pa"] = s.value("stress", out[key])
        out[f"{key}_pN"] = s.value("force", out[key])
    emit(out, as_json, "stalling threshold")
