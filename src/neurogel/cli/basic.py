"""Commands of the closed forms: ``params``, ``state``, ``static``, ``threshold``."""

from __future__ import annotations

import math
from enum import Enum
from typing import Annotated, Any

import typer

from ..analytic import metamodel, neurite, static_eps0
from ..parameters import Dimensionless
from ..physical import PhysicalParameters
from ..results import Status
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


class StaticMethod(str, Enum):
    """Methods for static lengths and thresholds."""

    eps0 = "eps0"
    metamodel = "metamodel"
    full = "full"


class StateMethod(str, Enum):
    """Routes to the whole-neurite state."""

    metamodel = "metamodel"
    full = "full"


MethodOpt = Annotated[StaticMethod, typer.Option("--method", help="Model used.")]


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


def _state_physical(result: dict[str, Any], p: Dimensionless, ph: PhysicalParameters) -> None:
    s = ph.scales
    for key in ("Q_mu", "Q_s", "Q_gc", "Q_tip"):
        if key in result and isinstance(result[key], float) and math.isfinite(result[key]):
            result[f"{key}_Pa"] = result[key] * s.stress.magnitude
            result[f"{key}_pN"] = s.force(result[key]).magnitude
    if isinstance(result.get("length"), float):
        result["length_um"] = result["length"] * s.length.magnitude
    if isinstance(result.get("velocity"), float):
        result["velocity_um_per_h"] = result["velocity"] * s.velocity.magnitude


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
    if method is StateMethod.metamodel:
        res = dict(neurite.neurite_state_metamodel(p).to_dict(), status=0, message="closed form")
    else:
        from ..neurite.whole import solve_neurite_full

        full = solve_neurite_full(p)
        res = dict(full.state.to_dict(), status=int(full.status), message=full.message)
    _state_physical(res, p, _physical_view(p, phys))
    emit(res, as_json, f"neurite state ({method.value})")
    finish(res["state"])


@app.command()
@guarded
def static(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None,
    method: MethodOpt = StaticMethod.eps0, as_json: JsonOpt = False,
) -> None:
    """Static length of the axoplasm at the load --Q."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu)
    out: dict[str, Any] = {"method": method.value, "Q": p.Q}
    if method is StaticMethod.eps0:
        r = static_eps0.static_length(p)
        out.update(length=r.length, Q_s=r.Q_s0, status=int(r.status), message=r.message)
    elif method is StaticMethod.metamodel:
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
                    ("collapse" if p.Q <= p.Qmu else "motile")
                    if out["status"] == Status.NO_SOLUTION else "failed")
    ph = _physical_view(p, phys)
    if math.isfinite(out["length"]):
        out["length_um"] = out["length"] * ph.scales.length.magnitude
    emit(out, as_json, "static length")
    if out["status"] < 0 and not as_json:
        typer.echo(out["message"], err=True)
    finish(out["state"])


@app.command()
@guarded
def threshold(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, Qmu: QmuOpt = None,
    method: MethodOpt = StaticMethod.eps0, as_json: JsonOpt = False,
) -> None:
    """Stalling threshold Q_s of the axoplasm (Q_s0 for eps -> 0)."""
    p, phys = build_params(params, a=a, eps=eps, w=w, Qc=Qc, Qmu=Qmu)
    out: dict[str, Any] = {"method": method.value, "Q_mu": p.Qmu}
    if method is StaticMethod.eps0:
        out.update(Q_s=static_eps0.threshold(p), status=0, message="closed form")
    elif method is StaticMethod.metamodel:
        out.update(Q_s=metamodel.threshold(p), status=0, message="closed form")
    else:
        from ..axoplasm.steady import stalling_threshold

        r = stalling_threshold(p)
        out.update(Q_s=r.Q_s, status=int(r.status), message=r.message)
    ph = _physical_view(p, phys)
    if math.isfinite(out["Q_s"]):
        out["Q_s_Pa"] = out["Q_s"] * ph.scales.stress.magnitude
    emit(out, as_json, "stalling threshold")
    finish(status=out["status"])
