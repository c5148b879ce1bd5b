"""Rows checked with the solvers of the full model: the stall threshold and the fitted
exponent (Fig. 5(a)), the flow profiles (Fig. 5(b)), the eps trends (Sec. II.G), the solid and
fluid limits (Sec. II.E), the large-eps law (Sec. II.F) and the default neurite (Sec. IV.B).

The solvers are imported inside each row, so a build without them reports ``not available``;
a solver that does not converge gives ``failed`` with its message.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import numpy as np

from ...analytic import large_eps, metamodel, static_eps0
from ...parameters import PAPER_DEFAULTS
from ...physical import PAPER_PHYSICAL
from ...results import State
from .table import AGREE, DIFFER, FAILED, increasing_in_eps, relative_verdict, row


def _full_threshold(eps: float) -> tuple[float, str]:
    """Q_s of the full model by the steady solver, or raise ImportError."""
    from ...axoplasm.steady import stalling_threshold

    r = stalling_threshold(PAPER_DEFAULTS.replace(eps=eps))
    if int(r.status) < 0:
        return math.nan, r.message
    return float(r.Q_s), ""


@row("full-model threshold", "Sec. II.G, Fig. 5(a)",
     "Qmu < Q_s < Qs0 at eps = 1e-3, the meta-model (m ~ 1/5) approximating Q_s")
def _qs_full() -> tuple[str, str, str]:
    p = PAPER_DEFAULTS
    qs, msg = _full_threshold(p.eps)
    if not math.isfinite(qs):
        return "solver failed", FAILED, msg
    qs0, qm = static_eps0.threshold(p), metamodel.threshold(p)
    ok = p.Qmu < qs < qs0
    rel = abs(qm - qs) / (qs - p.Qmu) if qs > p.Qmu else math.inf
    return (f"Q_s = {qs:.5g} (axoplasm.steady); meta-model {qm:.5g}",
            AGREE if ok else DIFFER,
            f"ordering {'holds' if ok else 'fails'}; meta-model off by {rel:.1%} of Q_s - Qmu")


#: The eps values of the fitted exponent m (Fig. 5(a)'s range; a = 0.1, w = 0.1, Qc - Qmu = 0.3).
EXPONENT_EPS = tuple(float(e) for e in np.logspace(-3, 1, 9))


@functools.lru_cache(maxsize=1)
def full_model_exponent() -> tuple[Any, str]:
    """The meta-model exponent m fitted to the full model's Q_s(eps) on :data:`EXPONENT_EPS`:
    ``(fit, "")``, or ``(None, reason)``.  The one value quoted by the report's table and by
    the title of Fig. 5(a)."""
    from ...sweep.boundaries import fit_exponent, stalling_boundary

    base = PAPER_DEFAULTS.replace(Qmu=0.0, Qc=0.3)
    eps = np.array(EXPONENT_EPS)
    boundary = stalling_boundary(base, eps, method="full")
    failed = int(np.sum(boundary["status"].values < 0))
    if failed:
        return None, f"{failed} of {eps.size} threshold solves failed"
    fit = fit_exponent(base, eps, boundary["Q_s"].values)
    if not fit.status.success:
        return None, fit.message
    return fit, ""


@row("meta-model exponent m", "Sec. II.H, Fig. 5(a)",
     "m ~ 1/5 chosen so that the meta-model threshold approximates the full phase diagram "
     "(a = 0.1, w = 0.1, Qc - Qmu = 0.3)")
def _exponent() -> tuple[str, str, str]:
    fit, reason = full_model_exponent()
    if fit is None:
        return "fit failed", FAILED, reason
    verdict, why = relative_verdict(fit.m, 0.2, 0.25)
    return (f"m = {fit.m:.3f} fitted to the full-model Q_s(eps), eps in [1e-3, 10] (9 values); "
            f"rms residual {fit.rms:.2g}", verdict, why)


@row("stall load at large eps", "Sec. II.F, Fig. 5(a)",
     "for large eps there is no static front unless Q = Qmu: Q_s -> Qmu as eps -> infinity")
def _qs_large_eps() -> tuple[str, str, str]:
    from ...axoplasm.steady import stalling_threshold

    p = PAPER_DEFAULTS
    eps = [1e2, 1e3, 1e4]
    found = [stalling_threshold(p.replace(eps=e)) for e in eps]
    if not all(r.success for r in found):
        return "threshold solver failed", FAILED, "; ".join(r.message for r in found)
    gap = [r.Q_s - p.Qmu for r in found]
    law = large_eps.threshold(p.replace(eps=eps[-1])) - p.Qmu
    ok = all(b < a for a, b in zip(gap, gap[1:], strict=False)) and gap[-1] < 0.2 * gap[0]
    return (", ".join(f"Q_s - Qmu = {g:.3g} at eps = {e:g}" for e, g in zip(eps, gap,
                                                                             strict=True))
            + f"; large-eps law {law:.3g} at eps = 1e4", AGREE if ok else DIFFER,
            "decreasing towards Qmu (like eps^(-1/2), errata entry 5)" if ok
            else "not decreasing towards Qmu")


@row("large-eps velocity law", "Sec. II.F, second paragraph",
     "V ~ (1-w) sqrt(a) eps (1 - e^(Qmu-Q))/e^(Qmu-Q): velocity grows like eps")
def _large_eps() -> tuple[str, str, str]:
    from ...axoplasm.steady import solve_travelling_wave

    p = PAPER_DEFAULTS.replace(Q=0.1)
    e1, e2 = 1e3, 1e4
    waves = [solve_travelling_wave(p.replace(eps=e)) for e in (e1, e2)]
    if not all(w.success for w in waves):
        return "wave solver failed", FAILED, "; ".join(w.message for w in waves)
    cortex = large_eps.tip_cortex_velocity(p)
    slope = math.log((waves[1].velocity - cortex) / (waves[0].velocity - cortex)) / math.log(
        e2 / e1)
    printed = large_eps.paper_velocity(p.replace(eps=e2))
    return (f"full wave: V - v(l) grows like eps^{slope:.2f} over eps in [1e3, 1e4]; at "
            f"eps = 1e4 V = {waves[1].velocity:.4g}, derived law "
            f"{large_eps.velocity(p.replace(eps=e2)):.4g}, printed law {printed:.4g}",
            DIFFER if abs(slope - 1.0) > 0.2 else AGREE,
            "the tip layer has width sqrt((1-w)(1+p)/eps), not 1/eps as in the paper's ansatz, "
            "so the leading term grows like sqrt(eps) (errata, entry 5)")


@row("velocity increases with eps, full model", "Sec. II.G, Fig. 3(c)",
     "for Q > Q_s the tip moves with a finite velocity which increases with eps")
def _v_eps_full() -> tuple[str, str, str]:
    from ...axoplasm.steady import solve_travelling_wave

    p = PAPER_DEFAULTS.replace(Q=0.1)
    eps = [1e-3, 1e-2, 1e-1, 1.0]
    waves = [solve_travelling_wave(p.replace(eps=e)) for e in eps]
    if not all(w.success for w in waves):
        return "wave solver failed", FAILED, "; ".join(w.message for w in waves)
    return increasing_in_eps(eps, [w.velocity for w in waves], "travelling wave, Q = 0.1")


@row("time to collapse decreases with eps", "Sec. II.G",
     "for Q < Qmu the neurite collapses, faster as eps increases")
def _collapse_time() -> tuple[str, str, str]:
    from ...axoplasm import AxoplasmProblem, simulate

    eps = [0.05, 0.2, 1.0]
    runs = [simulate(AxoplasmProblem(PAPER_DEFAULTS.replace(eps=e, Q=0.0), l0=10.0,
                                     t_end=400.0 / e), n_cells=40) for e in eps]
    if not all(r.state is State.COLLAPSE for r in runs):
        return ("not all runs collapsed: " + ", ".join(r.state.value for r in runs),
                DIFFER, "; ".join(r.message for r in runs))
    t = [r.t_final for r in runs]
    ok = all(b < a for a, b in zip(t, t[1:], strict=False))
    return (", ".join(f"t({e:g}) = {x:.4g}" for e, x in zip(eps, t, strict=True))
            + " (simulation from l0 = 10, Q = 0, 40 cells)", AGREE if ok else DIFFER,
            "collapse time decreasing in eps" if ok else "collapse time not decreasing in eps")


@row("motile flow profile", "Sec. II.G, Fig. 5(b)",
     "in the motile state the microtubule flow increases towards the tip and develops a "
     "boundary layer at the junction with the growth cone")
def _motile_profile() -> tuple[str, str, str]:
    from ...axoplasm.steady import solve_travelling_wave

    p = PAPER_DEFAULTS.replace(Q=0.1)
    wave = solve_travelling_wave(p)
    if not wave.success:
        return "wave solver failed", FAILED, wave.message
    order = np.argsort(wave.xi)
    xi, v_mu = wave.xi[order], wave.v_mu[order]
    width = p.density_layer_width
    ratios = [float(np.interp(-k * width, xi, v_mu) / v_mu[-1]) for k in (1, 3)]
    monotone = bool(np.all(np.diff(v_mu) >= -1e-12 * abs(v_mu[-1])))
    ok = monotone and ratios[1] < 0.1
    return (f"v_mu(tip) = {v_mu[-1]:.3g}; v_mu/v_mu(tip) = {ratios[0]:.2f} one layer width "
            f"({width:.3g}) behind the tip, {ratios[1]:.2f} three widths behind (travelling "
            f"wave, eps = 1e-3, Q = 0.1)", AGREE if ok else DIFFER,
            ("increasing towards the tip" if monotone else "not monotone") +
            "; the rise is confined to the density layer at the tip")


@row("collapse flow profile", "Sec. II.G, Fig. 5(b)",
     "collapse comes with a backward flow of microtubules along the entire axoplasm")
def _collapse_profile() -> tuple[str, str, str]:
    from ...axoplasm import AxoplasmProblem, simulate

    problem = AxoplasmProblem(PAPER_DEFAULTS.replace(eps=0.05, Q=0.0), l0=10.0, t_end=8000.0)
    res = simulate(problem, n_cells=40, n_saves=11)
    if res.state is not State.COLLAPSE:
        return f"run ended {res.state.value}", DIFFER, res.message
    ds = res.to_xarray()
    keep = [k for k in range(1, ds.sizes["time"] - 1)
            if float(ds["length"][k]) >= 0.01 * problem.l0]
    if not keep:
        return "no saved time during the collapse", FAILED, "too few saved times"
    inner = ds["v_mu"].values[keep, 1:]      # every face but the soma, where v_mu = 0
    backward = bool(np.all(inner < 0.0))
    return (f"v_mu < 0 on {np.mean(inner < 0):.0%} of the faces at {len(keep)} saved times "
            f"(simulation, eps = 0.05, Q = 0, l from 10 down to "
            f"{float(ds['length'][keep[-1]]):.2g})", AGREE if backward else DIFFER,
            "backward flow everywhere while the neurite shortens" if backward
            else "some faces flow forward")


@row("no-cortex limit w -> 0", "Sec. II.E, Fig. 3(a)",
     "V = p sqrt(eps (1 + 1/a))/sqrt(1 + p), p = e^(Q - Qmu) - 1")
def _solid_limit() -> tuple[str, str, str]:
    from ...analytic import solid
    from ...axoplasm.steady import solve_travelling_wave

    q = PAPER_DEFAULTS.replace(w=1e-3, Q=0.1, eps=0.1)
    wave = solve_travelling_wave(q)
    if not wave.success:
        return "wave solver failed", FAILED, wave.message
    closed = solid.tip_velocity(q.a, q.eps, q.Q, q.Qmu)
    rel = abs(wave.velocity - closed) / closed
    return (f"full wave at w = 1e-3: V = {wave.velocity:.5g}; formula {closed:.5g}",
            AGREE if rel < 0.01 else DIFFER,
            f"relative difference {rel:.2%} (tolerance 1% at w = 1e-3)")


@row("no-microtubule limit w -> 1", "Sec. II.E, Fig. 3(b)",
     "V = (Q - Qc)/sqrt(a) for Q >= Qc")
def _fluid_limit() -> tuple[str, str, str]:
    from ...analytic import fluid
    from ...axoplasm.steady import solve_travelling_wave

    widths = [0.99, 0.999]
    waves = [solve_travelling_wave(PAPER_DEFAULTS.replace(w=w, Q=0.4, eps=0.1))
             for w in widths]
    if not all(x.success for x in waves):
        return "wave solver failed", FAILED, "; ".join(x.message for x in waves)
    closed = fluid.limiting_velocity(PAPER_DEFAULTS.a, 0.4, PAPER_DEFAULTS.Qc)
    err = [abs(x.velocity - closed) / closed for x in waves]
    ok = err[1] < err[0] and err[1] < 0.02
    return (", ".join(f"w = {w:g}: V = {x.velocity:.4g}" for w, x in zip(widths, waves,
                                                                           strict=True))
            + f"; formula {closed:.4g} (Q = 0.4)", AGREE if ok else DIFFER,
            f"relative differences {err[0]:.1%} and {err[1]:.1%}, shrinking as w -> 1 "
            "(tolerance 2% at w = 0.999)")


@row("default neurite, full model", "Sec. IV.B",
     "the neurite moves at about 10 um/h at the defaults")
def _default_full() -> tuple[str, str, str]:
    from ...neurite.whole import neurite_state_full

    s = neurite_state_full(PAPER_DEFAULTS)
    scale = PAPER_PHYSICAL.scales
    if s.state is State.MOTILE:
        v = s.velocity * scale.velocity.to("um/h").magnitude
        verdict, why = relative_verdict(v, 10.0, 0.5)
        return f"motile at {v:.3g} um/h (full model)", verdict, why
    if s.state is State.FAILED:
        return "solver failed", FAILED, "the full whole-neurite solver did not converge"
    return (f"{s.state.value}: Q_gc = {s.Q_gc:.4g}, Q_s = {s.Q_s:.4g} (full model)", DIFFER,
            "the growth cone's stall load lies below the full model's stall threshold "
            "(errata, entry 9)")


