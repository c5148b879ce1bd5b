"""Motor dynamics beyond c = c_bar: phase diagram with the contractile-instability region,
the instability threshold against motor diffusivity, and the dispersion relation."""

from __future__ import annotations

import numpy as np
import xarray as xr
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from ...motors import MotorParameters, MotorProblem, simulate
from ...motors.phase import phase_diagram
from ...motors.stability import fastest_mode, growth_rate, threshold
from ...parameters import Dimensionless
from ...plotting import group_label, state_cmap, state_patches
from .registry import register

CAPTION = ("Three-field model with motor dynamics (D = 0.1, tau_c = 1, a = 0.1, w = 0.1, "
           "eps = 1e-3, Qmu = 0.03): (a) collapse/static/motile axoplasm (meta-model) in the "
           "(Qc, Q) plane with the region where the homogeneous cortex is contractile-unstable "
           "(hatched); (b) instability threshold Qc* against the motor diffusivity D for three "
           "turnover times (open marks: oscillatory onset); (c) growth rate of the fastest "
           "branch of the dispersion relation around the threshold; (d) motor pattern grown from "
           "noise at 1.3 Qc* in the time-dependent solver (eps = 1, neutral tip Q = Qmu = Qc), "
           "with the wavelength of the fastest linear mode.")

_STATES = ("collapse", "static", "motile")


def draw_phase(ds: xr.Dataset, ax: Axes) -> Axes:
    """Draw a :func:`neurogel.motors.phase.phase_diagram` dataset on ``ax``."""
    cmap, norm = state_cmap(_STATES)
    ax.pcolormesh(ds.x, ds.y, ds.state, cmap=cmap, norm=norm, shading="auto", rasterized=True)
    if bool(ds.unstable.any()):
        ax.contourf(ds.x, ds.y, ds.unstable.astype(float), levels=[0.5, 1.5], colors="none",
                    hatches=["//"])
        ax.contour(ds.x, ds.y, ds.unstable.astype(float), levels=[0.5], colors="k",
                   linewidths=1.0)
    ax.set_xlabel(group_label(ds.attrs["x"]))
    ax.set_ylabel(group_label(ds.attrs["y"]))
    handles = state_patches(_STATES) + [
        Patch(facecolor="w", edgecolor="k", hatch="//", label="unstable cortex")]
    ax.legend(handles=handles, frameon=True, framealpha=0.85, fontsize=7, loc="upper left")
    return ax


def draw_pattern(ax: Axes, motors: MotorParameters, length: float, n_cells: int) -> Axes:
    """Grow a motor pattern from noise past the threshold and draw c(x) at a few times."""
    def neutral(qc: float) -> Dimensionless:  # rho = c = 1, v = 0 is exact at this tip
        return Dimensionless(eps=1.0, Qc=qc, Qmu=qc, Q=qc)

    p = neutral(1.3 * threshold(neutral(1.0), motors).Qc)
    rng = np.random.default_rng(3)
    xc = (np.arange(n_cells) + 0.5) / n_cells * length
    noise = 1e-3 * rng.standard_normal(n_cells)
    times = (0.0, 8.0, 10.0, 12.0, 24.0)
    r = simulate(MotorProblem(p, motors, l0=length, t_end=times[-1], n_cells=n_cells,
                              t_eval=times, rtol=1e-5, atol=1e-8,
                              c0=lambda x: 1.0 + np.interp(x, xc, noise)))
    for j, t in enumerate(r.t):
        ax.plot(r.x(j), r.c[j], label=f"t = {t:g}")
    k, _ = fastest_mode(p, motors)
    ax.set_xlabel("x [1]")
    ax.set_ylabel("c / c_bar [1]")
    ax.legend(frameon=False, fontsize=7)
    ax.set_title(f"(d) motor pattern, 2pi/k_max = {2 * np.pi / k:.3g}")
    return ax


@register("fig_motors", CAPTION, cost=2, kernels=True)
def make(quick: bool = False) -> Figure:
    """Draw panels (a)-(c) from closed forms and the dispersion relation, (d) from a run."""
    p = Dimensionless()
    m = MotorParameters(D=0.1, tau_c=1.0)
    n = 25 if quick else 81
    fig = Figure(figsize=(15, 3.6))
    axes = fig.subplots(1, 4)

    ds = phase_diagram(p, m, "Qc", np.linspace(0.05, 6.0, n), "Q", np.linspace(-0.05, 0.5, n))
    draw_phase(ds, axes[0])
    axes[0].set_title("(a) states and contractile instability")

    Ds = np.logspace(-3, 1, 15 if quick else 50)
    for tau, colour in zip((0.3, 1.0, 3.0), ("C0", "C1", "C2"), strict=True):
        ths = [threshold(p, m.replace(D=d, tau_c=tau)) for d in Ds]
        qc = np.array([t.Qc for t in ths])
        osc = np.array([t.kind == "oscillatory" for t in ths])
        axes[1].loglog(Ds, qc, color=colour, label=f"tau_c = {tau:g}")
        axes[1].loglog(Ds[osc], qc[osc], "o", mfc="none", color=colour, ms=4)
    axes[1].set_xlabel("motor diffusivity D [1]")
    axes[1].set_ylabel("instability threshold Qc* [1]")
    axes[1].legend(frameon=False)
    axes[1].set_title("(b) instability threshold")

    th = threshold(p, m)
    k = np.linspace(0.01, 3.0 * th.k, 200 if quick else 600)
    for f in (0.8, 1.0, 1.2):
        axes[2].plot(k, growth_rate(k, p.replace(Qc=f * th.Qc), m), label=f"Qc = {f:g} Qc*")
    axes[2].axhline(0.0, color="k", lw=0.5)
    axes[2].axvline(th.k, color="k", ls=":", lw=0.8, label="fastest mode k_c")
    axes[2].set_ylim(-1.0, 0.5)
    axes[2].set_xlabel("wavenumber k [1]")
    axes[2].set_ylabel("growth rate Re s(k) [1]")
    axes[2].legend(frameon=False)
    axes[2].set_title(f"(c) dispersion, wavelength 2pi/k_c = {th.wavelength:.3g}")

    draw_pattern(axes[3], m, length=8.0 if quick else 16.0, n_cells=80 if quick else 160)
    fig.tight_layout()
    return fig
