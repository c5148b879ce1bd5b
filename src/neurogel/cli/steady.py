"""Commands of the direct steady solvers of the full model: ``velocity`` and ``stability``."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..limits import check_memory, collocation_bytes
from ..physical import PhysicalParameters, Scales
from ..results import State, bistable, bistable_note, classify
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
    WOpt,
    build_params,
    emit,
    guarded,
)

if TYPE_CHECKING:
    from ..parameters import Dimensionless

DegreeOpt = Annotated[int, typer.Option("--n", help="Chebyshev degree of the collocation.")]
EigenOpt = Annotated[int, typer.Option("--n-eigenvalues", help="Leading eigenvalues printed.")]


def _scales(p: Dimensionless, phys: PhysicalParameters | None) -> Scales:
    return phys.scales if phys is not None else Scales.at(p)


def _report_failure(out: dict[str, Any], as_json: bool) -> None:
    if out["status"] < 0 and not as_json:
        typer.echo(out["message"], err=True)


@app.command()
@guarded
def velocity(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None, n: DegreeOpt = 64,
    as_json: JsonOpt = False,
) -> None:
    """Travelling-wave (motile) velocity of the axoplasm at the load --Q, full model."""
    from ..axoplasm.steady import solve_static, solve_travelling_wave, stalling_threshold

    p, phys = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu)
    check_memory(collocation_bytes(n), f"--n {n}")
    thr = stalling_threshold(p, n=n)
    wave = solve_travelling_wave(p, n=n)
    state = classify(p.Qmu, thr.Q_s, p.Q) if wave.success and thr.success else State.FAILED
    failed = wave if not wave.success else thr
    velocity = (wave.velocity if state is State.MOTILE else 0.0) if state is not State.FAILED \
        else math.nan
    message = failed.message
    if state is State.MOTILE and bistable(p.Qmu, thr.Q_s, p.Q):
        message = f"{message} {bistable_note(solve_static(p, n=n).length)}"
    out: dict[str, Any] = {
        "method": "full", "Q": p.Q, "Q_mu": p.Qmu, "Q_s": thr.Q_s if thr.success else math.nan,
        "state": state.value, "wave_velocity": wave.velocity if wave.success else math.nan,
        "velocity": velocity, "status": int(failed.status), "message": message,
        "velocity_um_per_h": _scales(p, phys).value("velocity", velocity),
    }
    emit(out, as_json, "travelling-wave velocity")
    _report_failure(out, as_json)
    finish(state)


@app.command()
@guarded
def stability(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None, n: DegreeOpt = 48,
    n_eigenvalues: EigenOpt = 5, as_json: JsonOpt = False,
) -> None:
    """Linear stability of the static state at the load --Q (eigenvalues, relaxation rate)."""
    from ..axoplasm.stability import static_stability

    if n_eigenvalues < 1:
        raise ValueError(f"--n-eigenvalues must be >= 1, got {n_eigenvalues!r}")
    p, phys = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu)
    check_memory(collocation_bytes(n), f"--n {n}")
    r = static_stability(p, n=n)
    lead = r.leading_eigenvalue if r.success else complex(math.nan, math.nan)
    out: dict[str, Any] = {
        "method": "full", "Q": p.Q, "length": r.length, "stable": r.stable if r.success else None,
        "leading_rate": r.leading_rate, "leading_eigenvalue_real": lead.real,
        "leading_eigenvalue_imag": lead.imag,
        "n_unstable": r.n_unstable if r.success else None, "status": int(r.status),
        "message": r.message,
    }
    if r.success:
        out["relaxation_time_s"] = r.physical_values(_scales(p, phys))["relaxation_time_s"]
    if as_json:
        out["eigenvalues_real"] = [z.real for z in r.eigenvalues[:n_eigenvalues]]
        out["eigenvalues_imag"] = [z.imag for z in r.eigenvalues[:n_eigenvalues]]
    emit(out, as_json, "linear stability of the static state")
    _report_failure(out, as_json)
    finish(status=int(r.status))
