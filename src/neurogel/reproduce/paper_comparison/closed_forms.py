"""Rows checked with the closed forms: Table I scales and groups, the loads, the eps -> 0 static
states (Eqs. eq_integ_length, eq_thresh_static), the meta-model (Sec. II.H) and the default
neurite (Sec. IV.B)."""

from __future__ import annotations

import math

import numpy as np

from ...analytic import growth_cone, metamodel, neurite, static_eps0
from ...equations import eq
from ...parameters import PAPER_DEFAULTS, PAPER_TEXT
from ...physical import PAPER_PHYSICAL
from ...results import State
from .table import AGREE, DIFFER, exact_verdict, increasing_in_eps, relative_verdict, row


def _scale_row(key: str, paper_text: str, paper_value: float, unit: str, attr: str) -> None:
    @row(key, "Table I", paper_text)
    def _() -> tuple[str, str, str]:
        q = getattr(PAPER_PHYSICAL.scales, attr).to(unit).magnitude
        return (f"{q:.3g} {unit}", *relative_verdict(q, paper_value, 0.15))


_scale_row("length scale", "sqrt(eta/zeta_mu) ~ 4.4e-7 m", 0.44, "um", "length")
_scale_row("hydrodynamic length", "l_c = sqrt(eta/zeta_c) ~ 1.5e-6 m", 1.5, "um",
           "hydrodynamic_length")
_scale_row("time scale", "eta/E ~ 3 s", 3.0, "s", "time")
_scale_row("velocity scale", "E/sqrt(eta zeta_mu) ~ 1.5e-7 m/s", 0.15, "um/s", "velocity")
_scale_row("stress scale", "E ~ 300 Pa", 300.0, "Pa", "stress")


@row("dimensionless groups", "Sec. IV.B",
     "a ~ 0.1, eps ~ 0.001, w ~ 0.1, vp ~ 0.14, Qc ~ 0.3 from Table I")
def _groups() -> tuple[str, str, str]:
    p = PAPER_PHYSICAL.to_dimensionless()
    stated = {"a": 0.1, "eps": 1e-3, "w": 0.1, "vp": 0.14, "Qc": 0.3}
    ours = {k: getattr(p, k) for k in stated}
    worst = max(abs(ours[k] - v) / v for k, v in stated.items())
    text = ", ".join(f"{k} = {v:.3g}" for k, v in ours.items())
    verdict = AGREE if worst <= 0.15 else DIFFER
    return (text + " (Table I mid values)", verdict,
            f"largest relative difference {worst:.0%} (tolerance 15% for values given as ~)")


@row("Qmu in Pa", "Sec. IV.B", "Qmu ~ 0.03, i.e. a pulling stress of 9 Pa")
def _qmu_pa() -> tuple[str, str, str]:
    pa = PAPER_DEFAULTS.Qmu * PAPER_PHYSICAL.scales.stress.magnitude
    force = PAPER_PHYSICAL.scales.force(PAPER_DEFAULTS.Qmu).magnitude
    return (f"{pa:.3g} Pa ({force:.3g} pN over the cross-section)",
            *relative_verdict(pa, 9.0, 0.05))


@row("growth-cone stall load", eq("velocity_cone"), "Q_gc = sqrt(a) vp = 0.0443 at the defaults")
def _q_gc() -> tuple[str, str, str]:
    q = growth_cone.stall_load(PAPER_TEXT)
    table_i = growth_cone.stall_load(PAPER_DEFAULTS)
    return (f"Q_gc = {q:.4g} at the text's rounded vp = 0.14, L >> 2 l_c (analytic.growth_cone); "
            f"{table_i:.4g} at Table I (vp = 0.149, L/(2 l_c) = 5.30, errata)",
            *exact_verdict(q, math.sqrt(0.1) * 0.14))


@row("static threshold Qs0", f"{eq('eq_thresh_static')}, Appendix A, Fig. 4",
     "static lengths exist exactly for Qmu < Q < Qs0 = (Qmu + f0 Qc)/(1 + f0) "
     "(0.05477 at the defaults)")
def _qs0() -> tuple[str, str, str]:
    p = PAPER_DEFAULTS
    qs0 = static_eps0.threshold(p)
    below = static_eps0.static_length(p.replace(Q=p.Qmu + 0.999 * (qs0 - p.Qmu)))
    above = static_eps0.static_length(p.replace(Q=qs0 + 0.01 * (qs0 - p.Qmu)))
    ok = below.success and not above.success
    return (f"Qs0 = {qs0:.5g}; root of {eq('eq_integ_length')} just below: l = {below.length:.3g}; "
            f"just above: {above.message or 'no root'}",
            AGREE if ok and abs(qs0 - 0.054771) < 1e-5 else DIFFER,
            "root found just below Qs0 and none above" if ok else "existence interval differs")


@row("static length vs load", "Fig. 4, Sec. II.F",
     "the static length increases monotonically from 0 to infinity between Qmu and Qs0, "
     "for every a and w of Fig. 4 (Qc - Qmu = 5)")
def _monotone() -> tuple[str, str, str]:
    base = PAPER_DEFAULTS.replace(Qmu=0.0, Qc=5.0)
    curves = ([base.replace(a=a) for a in (0.05, 0.1, 0.5, 1.0, 5.0)]
              + [base.replace(w=w) for w in (0.05, 0.3, 0.5, 0.8)])
    s = np.linspace(1e-3, 1 - 1e-6, 40)
    shortest, longest, bad = math.inf, 0.0, []
    for p in curves:
        qs0 = static_eps0.threshold(p)
        lengths = np.array([static_eps0.static_length(p.replace(Q=qs0 * x)).length
                            for x in s])
        if not (np.all(np.isfinite(lengths)) and np.all(np.diff(lengths) > 0)):
            bad.append(f"a = {p.a:g}, w = {p.w:g}")
            continue
        shortest, longest = min(shortest, lengths[0]), max(longest, lengths[-1])
    ok = not bad and shortest < 0.1 and longest > 20
    return (f"{len(curves)} curves of {eq('eq_integ_length')} (40 loads each over Q/Qs0 in "
            f"[1e-3, 1 - 1e-6]): {len(curves) - len(bad)} monotone, l from {shortest:.2g} "
            f"to {longest:.3g}", AGREE if ok else DIFFER,
            "increasing on every interval, small near Qmu, large near Qs0" if ok
            else f"not monotone for {', '.join(bad) or 'none'}; or the range is too short")


@row("meta-model threshold", f"Sec. II.H, {eq('finite_length')}, Fig. 3(c)",
     "Qmu < Q_s < Qs0 at eps = 1e-3; Q_s -> Qs0 as eps -> 0 and Q_s -> Qmu as eps -> inf")
def _qs_meta() -> tuple[str, str, str]:
    p = PAPER_DEFAULTS
    qs, qs0 = metamodel.threshold(p), static_eps0.threshold(p)
    small = metamodel.threshold(p.replace(eps=1e-12))
    large = metamodel.threshold(p.replace(eps=1e30))
    ok = p.Qmu < qs < qs0 and abs(small - qs0) < 1e-9 and abs(large - p.Qmu) < 1e-4
    return (f"Q_s = {qs:.5g} (Qs0 = {qs0:.5g}); eps = 1e-12: {small:.5g}; eps = 1e30: "
            f"{large:.4g} (Qmu = {p.Qmu:g})", AGREE if ok else DIFFER,
            "ordering and both limits hold" if ok else "ordering or a limit fails")


@row("velocity increases with eps", "Sec. II.G, Fig. 3(c)",
     "for Q > Q_s the tip moves with a finite velocity which increases with eps")
def _v_eps() -> tuple[str, str, str]:
    p = PAPER_DEFAULTS.replace(Q=0.1)
    eps = [1e-3, 1e-2, 1e-1, 1.0]
    v = [metamodel.motile_velocity(p.replace(eps=e)) for e in eps]
    return increasing_in_eps(eps, v, "meta-model, Q = 0.1")


@row("default neurite velocity", "Sec. IV.B",
     "Qmu ~ 0.03 chosen so that the neurite moves at about 10 um/h at the defaults")
def _default_velocity() -> tuple[str, str, str]:
    s = neurite.neurite_state_metamodel(PAPER_DEFAULTS)
    scale = PAPER_PHYSICAL.scales
    if s.state is State.MOTILE:
        v = s.velocity * scale.velocity.to("um/h").magnitude
        verdict, why = relative_verdict(v, 10.0, 0.5)
        return f"motile at {v:.3g} um/h (meta-model)", verdict, why
    return (f"{s.state.value}: Q_gc = {s.Q_gc:.4g} < Q_s = {s.Q_s:.4g}, length "
            f"{s.length * scale.length.to('um').magnitude:.3g} um (meta-model)", DIFFER,
            "with the paper's own Q_s (n = 2, m = 1/5) the growth cone cannot pull the "
            "axoplasm past its stall load at these defaults (errata, entry 9)")


