"""``neurogel motors``: the three-field model with motor dynamics (simulate, static, wave,
stability, phase)."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from ..axoplasm.names import METHODS
from ..limits import check_memory, simulation_bytes, sweep_bytes
from ..motors.names import AXES, ROUTES
from ..outputs import check_output, write_output
from .app import app
from .options import (
    AOpt,
    EpsOpt,
    JsonOpt,
    OverwriteOpt,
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
    from ..motors.parameters import MotorParameters

motors_app = typer.Typer(help="Three-field model with motor dynamics, equation (9).",
                         no_args_is_help=True)
app.add_typer(motors_app, name="motors")

_M = "Motors (Eq. (9), scaled)"
DOpt = Annotated[float, typer.Option("--D", help="Motor diffusivity D zeta_mu/E > 0 (inf: c = "
                                     "c_bar).", rich_help_panel=_M)]
TauOpt = Annotated[float, typer.Option("--tau-c", help="Motor turnover time tau_c E/eta >= 0.",
                                       rich_help_panel=_M)]
CtipOpt = Annotated[float, typer.Option("--c-tip", help="Tip concentration c0/c_bar >= 0.",
                                        rich_help_panel=_M)]

Method = Enum("Method", {m: m for m in METHODS}, type=str)  # type: ignore[misc]
Axis = Enum("Axis", {a: a for a in AXES}, type=str)  # type: ignore[misc]
Route = Enum("Route", {r: r for r in ROUTES}, type=str)  # type: ignore[misc]


def _motors(D: float, tau_c: float, c_tip: float) -> MotorParameters:
    from ..motors.parameters import MotorParameters

    return MotorParameters(D=D, tau_c=tau_c, c_tip=c_tip)


@motors_app.command("simulate")
@guarded
def simulate_command(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None,
    D: DOpt = 0.1, tau_c: TauOpt = 1.0, c_tip: CtipOpt = 1.0,
    l0: Annotated[float, typer.Option("--l0", help="Initial length.")] = 1.0,
    t_end: Annotated[float, typer.Option("--t-end", help="Final time.")] = 10.0,
    n_cells: Annotated[int, typer.Option("--n-cells", help="Finite volumes.")] = 100,
    rtol: Annotated[float, typer.Option("--rtol", help="Relative tolerance.")] = 1e-6,
    method: Annotated[Method, typer.Option("--method", help="Time integrator.")] = METHODS[0],
    out: Annotated[Path | None, typer.Option("--out", help="Write the Dataset (.nc).")] = None,
    overwrite: OverwriteOpt = False, as_json: JsonOpt = False,
) -> None:
    """Integrate the three-field model from uniform rho = c = 1 on [0, l0]."""
    from ..motors.problem import MotorProblem
    from ..motors.simulate import simulate

    p, _ = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu)
    check_memory(simulation_bytes(n_cells, 0), f"--n-cells {n_cells}")
    if out is not None and out.suffix != ".nc":
        raise ValueError(f"--out must end in .nc, got {str(out)!r}")
    if out is not None:
        check_output(out, option="--out", overwrite=overwrite)
    pb = MotorProblem(p, _motors(D, tau_c, c_tip), l0=l0, t_end=t_end, n_cells=n_cells,
                      rtol=rtol, atol=rtol * 1e-3)
    r = simulate(pb, method=str(getattr(method, "value", method)))
    summary: dict[str, Any] = dict(
        status=int(r.status), message=r.message, state=str(r.state), t_final=r.t[-1],
        decision_time=r.decision_time, length=r.length[-1], velocity=r.ldot[-1],
        c_min=float(r.c[-1].min()),
        c_max=float(r.c[-1].max()), mt_balance_error=r.mt_balance_error,
        motor_balance_error=r.motor_balance_error, **r.stats)
    if out is not None:
        from ..cf import write_dataset

        ds = r.to_xarray()
        write_output(out, lambda tmp: write_dataset(ds, tmp), option="--out",
                     overwrite=overwrite)
        summary["out"] = str(out)
    emit(summary, as_json, "motor model simulation")
    if not r.success:
        raise typer.Exit(code=1)


@motors_app.command("static")
@guarded
def static_command(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None,
    D: DOpt = 0.1, tau_c: TauOpt = 1.0, c_tip: CtipOpt = 1.0, as_json: JsonOpt = False,
) -> None:
    """Static state solved directly (collocation) from the eps -> 0 closed form."""
    from ..motors.steady import static_state

    p, _ = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu)
    st = static_state(p, _motors(D, tau_c, c_tip))
    emit(dict(status=int(st.status), message=st.message, length=st.length,
              mass_residual=st.mass_residual, motor_residual=st.motor_residual), as_json,
         "motor model static state")
    if not st.success:
        raise typer.Exit(code=1)


@motors_app.command("wave")
@guarded
def wave_command(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None,
    D: DOpt = 0.1, tau_c: TauOpt = 1.0, c_tip: CtipOpt = 1.0, as_json: JsonOpt = False,
) -> None:
    """Travelling wave (tip speed V; V > 0 motile) solved directly (collocation)."""
    from ..motors.waves import travelling_wave

    p, _ = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu)
    wv = travelling_wave(p, _motors(D, tau_c, c_tip))
    emit(dict(status=int(wv.status), message=wv.message, velocity=wv.velocity,
              domain_length=wv.domain_length), as_json, "motor model travelling wave")
    if not wv.success:
        raise typer.Exit(code=1)


@motors_app.command("stability")
@guarded
def stability_command(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Qc: QcOpt = None, D: DOpt = 0.1, tau_c: TauOpt = 1.0, as_json: JsonOpt = False,
) -> None:
    """Contractility threshold and selected wavelength of the homogeneous cortex."""
    from ..motors.stability import instability

    p, _ = build_params(params, a=a, eps=eps, w=w, Qc=Qc)
    m = _motors(D, tau_c, 1.0)
    out = instability(p, m)
    th = out.threshold
    emit(dict(Qc_star=th.Qc, kind=th.kind, k_critical=th.k, wavelength=th.wavelength,
              hopf_frequency=th.frequency, Qc=out.Qc, unstable=out.unstable,
              k_fastest=out.k_fastest, growth_rate=out.growth_rate,
              fastest_wavelength=out.fastest_wavelength),
         as_json, "contractile instability")


@motors_app.command("phase")
@guarded
def phase_command(
    params: ParamsOpt = None, a: AOpt = None, eps: EpsOpt = None, w: WOpt = None,
    Q: QOpt = None, Qc: QcOpt = None, Qmu: QmuOpt = None,
    D: DOpt = 0.1, tau_c: TauOpt = 1.0,
    x: Annotated[Axis, typer.Option("--x", help="Group on the horizontal axis.")] = "Qc",
    x_range: Annotated[tuple[float, float], typer.Option("--x-range")] = (0.1, 6.0),
    y: Annotated[Axis, typer.Option("--y", help="Group on the vertical axis.")] = "Q",
    y_range: Annotated[tuple[float, float], typer.Option("--y-range")] = (-0.05, 0.5),
    n: Annotated[int, typer.Option("--n", help="Points per axis.")] = 41,
    route: Annotated[Route, typer.Option("--route", help="Stalling threshold: meta-model "
                                         "(c = c_bar) or zero-speed waves of the motor "
                                         "model.")] = "metamodel",
    out: Annotated[Path | None, typer.Option("--out", help="Write the Dataset (.nc).")] = None,
    plot: Annotated[Path | None, typer.Option("--plot", help="Draw it (PNG/PDF).")] = None,
    overwrite: OverwriteOpt = False, as_json: JsonOpt = False,
) -> None:
    """Collapse/static/motile (meta-model) with the contractile-instability region."""
    import numpy as np

    from ..motors.phase import phase_diagram

    p, _ = build_params(params, a=a, eps=eps, w=w, Q=Q, Qc=Qc, Qmu=Qmu)
    if n < 2:
        raise ValueError(f"--n must be >= 2, got {n}")
    check_memory(sweep_bytes(n * n), f"--n {n}")
    for option, target in (("--out", out), ("--plot", plot)):
        if target is not None:
            check_output(target, option=option, overwrite=overwrite)
    xn, yn = str(getattr(x, "value", x)), str(getattr(y, "value", y))
    ds = phase_diagram(p, _motors(D, tau_c, 1.0), xn, np.linspace(*x_range, n), yn,
                       np.linspace(*y_range, n), route=str(getattr(route, "value", route)))
    summary: dict[str, Any] = dict(
        x=xn, y=yn, points=int(ds.state.size),
        fraction_unstable=float(ds.unstable.mean()),
        fraction_collapse=float((ds.state == 0).mean()),
        fraction_static=float((ds.state == 1).mean()),
        fraction_motile=float((ds.state == 2).mean()))
    if out is not None:
        write_output(out, lambda tmp: ds.to_netcdf(tmp, engine="h5netcdf"), option="--out",
                     overwrite=overwrite)
        summary["out"] = str(out)
    if plot is not None:
        from matplotlib.figure import Figure

        from ..reproduce.figures.fig_motors import draw_phase

        fig = Figure(figsize=(5, 4))
        draw_phase(ds, fig.subplots())
        write_output(plot, lambda tmp: fig.savefig(tmp, dpi=120, bbox_inches="tight"),
                     option="--plot", overwrite=overwrite)
        summary["plot"] = str(plot)
    emit(summary, as_json, "motor phase diagram")
