"""The paper's stated numbers, trends and figures, set against values computed live here.

Every row of :func:`compare` quotes what the paper states (a number of Table I or of the text,
a closed form evaluated at the paper's point, or a trend) and computes ours with the library
at the moment it is called; nothing here is a stored result.  The verdict is

``agree``          ours matches the statement within the tolerance the row names;
``differ``         it does not, and the reason says why (often an erratum, docs/errata.md);
``not available``  the computation needs a part of the package this build lacks, or it failed
                   (the reason then says how); no number is invented.

Examples
--------
>>> rows = compare(keys=["stress scale"])
>>> rows[0].verdict, rows[0].ours
('agree', '300 Pa')
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass

import numpy as np

from .analytic import growth_cone, large_eps, metamodel, neurite, static_eps0
from .parameters import PAPER_DEFAULTS, ParameterError
from .physical import PAPER_PHYSICAL
from .results import State

__all__ = ["AGREE", "DIFFER", "NOT_AVAILABLE", "Comparison", "ROWS", "compare", "row_keys",
           "PaperFigure", "PAPER_FIGURES", "paper_figure"]

AGREE = "agree"
DIFFER = "differ"
NOT_AVAILABLE = "not available"


@dataclass(frozen=True)
class Comparison:
    """One line of the paper-versus-ours table.

    Attributes
    ----------
    key
        Short name of the row (unique).
    source
        Where the paper states it (table, section, equation label or figure).
    paper
        The paper's statement, in its own terms.
    ours
        Our value, computed live, with its method.
    verdict
        ``agree``, ``differ`` or ``not available``.
    reason
        Tolerance used, or why the values differ, or what is missing.
    """

    key: str
    source: str
    paper: str
    ours: str
    verdict: str
    reason: str

    def to_dict(self) -> dict[str, str]:
        """Plain mapping (for JSON and the manifest)."""
        return asdict(self)


_Computed = tuple[str, str, str] | list[Comparison]
#: Rows in table order: key -> (source, the paper's statement, function computing ours).
ROWS: dict[str, tuple[str, str, Callable[[], _Computed]]] = {}


def _row(key: str, source: str, paper: str) -> Callable[[Callable[[], _Computed]],
                                                       Callable[[], _Computed]]:
    """Register a row.

    The function returns ``(ours, verdict, reason)``, or a list of comparisons when one
    statement of the paper expands into several checks.
    """

    def deco(func: Callable[[], _Computed]) -> Callable[[], _Computed]:
        ROWS[key] = (source, paper, func)
        return func

    return deco


def _relative(ours: float, paper: float, tol: float) -> tuple[str, str]:
    """Verdict and reason for a number stated with ``~`` (relative tolerance ``tol``)."""
    rel = abs(ours - paper) / abs(paper)
    verdict = AGREE if rel <= tol else DIFFER
    return verdict, f"relative difference {rel:.0%} (tolerance {tol:.0%} for a value given as ~)"


def _exact(ours: float, paper: float) -> tuple[str, str]:
    """Verdict and reason for a closed form of the paper evaluated exactly."""
    rel = abs(ours - paper) / abs(paper)
    return (AGREE if rel <= 1e-9 else DIFFER), f"relative difference {rel:.1e} (closed form)"


def _scale_row(key: str, paper_text: str, paper_value: float, unit: str, attr: str) -> None:
    @_row(key, "Table I", paper_text)
    def _() -> tuple[str, str, str]:
        q = getattr(PAPER_PHYSICAL.scales, attr).to(unit).magnitude
        return (f"{q:.3g} {unit}", *_relative(q, paper_value, 0.15))


_scale_row("length scale", "sqrt(eta/zeta_mu) ~ 4.4e-7 m", 0.44, "um", "length")
_scale_row("hydrodynamic length", "l_c = sqrt(eta/zeta_c) ~ 1.5e-6 m", 1.5, "um",
           "hydrodynamic_length")
_scale_row("time scale", "eta/E ~ 3 s", 3.0, "s", "time")
_scale_row("velocity scale", "E/sqrt(eta zeta_mu) ~ 1.5e-7 m/s", 0.15, "um/s", "velocity")
_scale_row("stress scale", "E ~ 300 Pa", 300.0, "Pa", "stress")


@_row("dimensionless groups", "Sec. IV.B",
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


@_row("Qmu in Pa", "Sec. IV.B", "Qmu ~ 0.03, i.e. a pulling stress of 9 Pa")
def _qmu_pa() -> tuple[str, str, str]:
    pa = PAPER_DEFAULTS.Qmu * PAPER_PHYSICAL.scales.stress.magnitude
    force = PAPER_PHYSICAL.scales.force(PAPER_DEFAULTS.Qmu).magnitude
    return (f"{pa:.3g} Pa ({force:.3g} pN over the cross-section)",
            *_relative(pa, 9.0, 0.05))


@_row("growth-cone stall load", "Eq. velocity_cone", "Q_gc = sqrt(a) vp = 0.0443 at the defaults")
def _q_gc() -> tuple[str, str, str]:
    q = growth_cone.stall_load(PAPER_DEFAULTS)
    return (f"Q_gc = {q:.4g} (analytic.growth_cone)",
            *_exact(q, math.sqrt(0.1) * 0.14))


@_row("static threshold Qs0", "Eq. eq_thresh_static, Appendix A",
      "static lengths exist exactly for Qmu < Q < Qs0 = (Qmu + f0 Qc)/(1 + f0) "
      "(0.05477 at the defaults)")
def _qs0() -> tuple[str, str, str]:
    p = PAPER_DEFAULTS
    qs0 = static_eps0.threshold(p)
    below = static_eps0.static_length(p.replace(Q=p.Qmu + 0.999 * (qs0 - p.Qmu)))
    above = static_eps0.static_length(p.replace(Q=qs0 + 0.01 * (qs0 - p.Qmu)))
    ok = below.success and not above.success
    return (f"Qs0 = {qs0:.5g}; root of Eq. eq_integ_length just below: l = {below.length:.3g}; "
            f"just above: {above.message or 'no root'}",
            AGREE if ok and abs(qs0 - 0.054771) < 1e-5 else DIFFER,
            "root found just below Qs0 and none above" if ok else "existence interval differs")


@_row("static length vs load", "Fig. 4, Sec. II.F",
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
    return (f"{len(curves)} curves of Eq. eq_integ_length (40 loads each over Q/Qs0 in "
            f"[1e-3, 1 - 1e-6]): {len(curves) - len(bad)} monotone, l from {shortest:.2g} "
            f"to {longest:.3g}", AGREE if ok else DIFFER,
            "increasing on every interval, small near Qmu, large near Qs0" if ok
            else f"not monotone for {', '.join(bad) or 'none'}; or the range is too short")


@_row("meta-model threshold", "Sec. II.H, Eq. finite_length",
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


def _full_threshold(eps: float) -> tuple[float, str]:
    """Q_s of the full model by the steady solver, or raise ImportError."""
    from .axoplasm.steady import stalling_threshold

    r = stalling_threshold(PAPER_DEFAULTS.replace(eps=eps))
    if int(r.status) < 0:
        return math.nan, r.message
    return float(r.Q_s), ""


@_row("full-model threshold", "Sec. II.G, Fig. 5(a)",
      "Qmu < Q_s < Qs0 at eps = 1e-3, the meta-model (m ~ 1/5) approximating Q_s")
def _qs_full() -> tuple[str, str, str]:
    p = PAPER_DEFAULTS
    qs, msg = _full_threshold(p.eps)
    if not math.isfinite(qs):
        return "solver failed", NOT_AVAILABLE, msg
    qs0, qm = static_eps0.threshold(p), metamodel.threshold(p)
    ok = p.Qmu < qs < qs0
    rel = abs(qm - qs) / (qs - p.Qmu) if qs > p.Qmu else math.inf
    return (f"Q_s = {qs:.5g} (axoplasm.steady); meta-model {qm:.5g}",
            AGREE if ok else DIFFER,
            f"ordering {'holds' if ok else 'fails'}; meta-model off by {rel:.1%} of Q_s - Qmu")


@_row("meta-model exponent m", "Sec. II.H, Fig. 5(a)",
      "m ~ 1/5 chosen so that the meta-model threshold approximates the full phase diagram "
      "(a = 0.1, w = 0.1, Qc - Qmu = 0.3)")
def _exponent() -> tuple[str, str, str]:
    from .sweep.boundaries import fit_exponent, stalling_boundary

    base = PAPER_DEFAULTS.replace(Qmu=0.0, Qc=0.3)
    eps = np.logspace(-3, 1, 9)
    boundary = stalling_boundary(base, eps, method="full")
    failed = int(np.sum(boundary["status"].values < 0))
    if failed:
        return "threshold solver failed", NOT_AVAILABLE, f"{failed} of {eps.size} solves failed"
    fit = fit_exponent(base, eps, boundary["Q_s"].values)
    if not fit.status.success:
        return "fit failed", NOT_AVAILABLE, fit.message
    verdict, why = _relative(fit.m, 0.2, 0.25)
    return (f"m = {fit.m:.3f} fitted to the full-model Q_s(eps), eps in [1e-3, 10] (9 values); "
            f"rms residual {fit.rms:.2g}", verdict, why)


@_row("large-eps velocity law", "Sec. II.F, second paragraph",
      "V ~ (1-w) sqrt(a) eps (1 - e^(Qmu-Q))/e^(Qmu-Q): velocity grows like eps")
def _large_eps() -> tuple[str, str, str]:
    from .axoplasm.steady import solve_travelling_wave

    p = PAPER_DEFAULTS.replace(Q=0.1)
    e1, e2 = 1e3, 1e4
    waves = [solve_travelling_wave(p.replace(eps=e)) for e in (e1, e2)]
    if not all(w.success for w in waves):
        return "wave solver failed", NOT_AVAILABLE, "; ".join(w.message for w in waves)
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


@_row("velocity increases with eps", "Sec. II.G",
      "for Q > Q_s the tip moves with a finite velocity which increases with eps")
def _v_eps() -> tuple[str, str, str]:
    p = PAPER_DEFAULTS.replace(Q=0.1)
    eps = [1e-3, 1e-2, 1e-1, 1.0]
    v = [metamodel.motile_velocity(p.replace(eps=e)) for e in eps]
    ok = all(b > a for a, b in zip(v, v[1:], strict=False))
    return (", ".join(f"V({e:g}) = {x:.3g}" for e, x in zip(eps, v, strict=True))
            + " (meta-model, Q = 0.1)", AGREE if ok else DIFFER,
            "increasing in eps" if ok else "not increasing in eps")


@_row("velocity increases with eps, full model", "Sec. II.G",
      "for Q > Q_s the tip moves with a finite velocity which increases with eps")
def _v_eps_full() -> tuple[str, str, str]:
    from .axoplasm.steady import solve_travelling_wave

    p = PAPER_DEFAULTS.replace(Q=0.1)
    eps = [1e-3, 1e-2, 1e-1, 1.0]
    waves = [solve_travelling_wave(p.replace(eps=e)) for e in eps]
    if not all(w.success for w in waves):
        return "wave solver failed", NOT_AVAILABLE, "; ".join(w.message for w in waves)
    v = [w.velocity for w in waves]
    ok = all(b > a for a, b in zip(v, v[1:], strict=False))
    return (", ".join(f"V({e:g}) = {x:.3g}" for e, x in zip(eps, v, strict=True))
            + " (travelling wave, Q = 0.1)", AGREE if ok else DIFFER,
            "increasing in eps" if ok else "not increasing in eps")


@_row("time to collapse decreases with eps", "Sec. II.G",
      "for Q < Qmu the neurite collapses, faster as eps increases")
def _collapse_time() -> tuple[str, str, str]:
    from .axoplasm import AxoplasmProblem, simulate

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


@_row("motile flow profile", "Sec. II.G, Fig. 5(b)",
      "in the motile state the microtubule flow increases towards the tip and develops a "
      "boundary layer at the junction with the growth cone")
def _motile_profile() -> tuple[str, str, str]:
    from .axoplasm.steady import solve_travelling_wave

    p = PAPER_DEFAULTS.replace(Q=0.1)
    wave = solve_travelling_wave(p)
    if not wave.success:
        return "wave solver failed", NOT_AVAILABLE, wave.message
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


@_row("collapse flow profile", "Sec. II.G, Fig. 5(b)",
      "collapse comes with a backward flow of microtubules along the entire axoplasm")
def _collapse_profile() -> tuple[str, str, str]:
    from .axoplasm import AxoplasmProblem, simulate

    problem = AxoplasmProblem(PAPER_DEFAULTS.replace(eps=0.05, Q=0.0), l0=10.0, t_end=8000.0)
    res = simulate(problem, n_cells=40, n_saves=11)
    if res.state is not State.COLLAPSE:
        return f"run ended {res.state.value}", DIFFER, res.message
    ds = res.to_xarray()
    keep = [k for k in range(1, ds.sizes["time"] - 1)
            if float(ds["length"][k]) >= 0.01 * problem.l0]
    if not keep:
        return "no saved time during the collapse", NOT_AVAILABLE, "too few saved times"
    inner = ds["v_mu"].values[keep, 1:]      # every face but the soma, where v_mu = 0
    backward = bool(np.all(inner < 0.0))
    return (f"v_mu < 0 on {np.mean(inner < 0):.0%} of the faces at {len(keep)} saved times "
            f"(simulation, eps = 0.05, Q = 0, l from 10 down to "
            f"{float(ds['length'][keep[-1]]):.2g})", AGREE if backward else DIFFER,
            "backward flow everywhere while the neurite shortens" if backward
            else "some faces flow forward")


@_row("no-cortex limit w -> 0", "Sec. II.E",
      "V = p sqrt(eps (1 + 1/a))/sqrt(1 + p), p = e^(Q - Qmu) - 1")
def _solid_limit() -> tuple[str, str, str]:
    from .analytic import solid
    from .axoplasm.steady import solve_travelling_wave

    q = PAPER_DEFAULTS.replace(w=1e-3, Q=0.1, eps=0.1)
    wave = solve_travelling_wave(q)
    if not wave.success:
        return "wave solver failed", NOT_AVAILABLE, wave.message
    closed = solid.tip_velocity(q.a, q.eps, q.Q, q.Qmu)
    rel = abs(wave.velocity - closed) / closed
    return (f"full wave at w = 1e-3: V = {wave.velocity:.5g}; formula {closed:.5g}",
            AGREE if rel < 0.01 else DIFFER,
            f"relative difference {rel:.2%} (tolerance 1% at w = 1e-3)")


@_row("no-microtubule limit w -> 1", "Sec. II.E",
      "V = (Q - Qc)/sqrt(a) for Q >= Qc")
def _fluid_limit() -> tuple[str, str, str]:
    from .analytic import fluid
    from .axoplasm.steady import solve_travelling_wave

    widths = [0.99, 0.999]
    waves = [solve_travelling_wave(PAPER_DEFAULTS.replace(w=w, Q=0.4, eps=0.1))
             for w in widths]
    if not all(x.success for x in waves):
        return "wave solver failed", NOT_AVAILABLE, "; ".join(x.message for x in waves)
    closed = fluid.limiting_velocity(PAPER_DEFAULTS.a, 0.4, PAPER_DEFAULTS.Qc)
    err = [abs(x.velocity - closed) / closed for x in waves]
    ok = err[1] < err[0] and err[1] < 0.02
    return (", ".join(f"w = {w:g}: V = {x.velocity:.4g}" for w, x in zip(widths, waves,
                                                                           strict=True))
            + f"; formula {closed:.4g} (Q = 0.4)", AGREE if ok else DIFFER,
            f"relative differences {err[0]:.1%} and {err[1]:.1%}, shrinking as w -> 1 "
            "(tolerance 2% at w = 0.999)")


@_row("default neurite velocity", "Sec. IV.B",
      "Qmu ~ 0.03 chosen so that the neurite moves at about 10 um/h at the defaults")
def _default_velocity() -> tuple[str, str, str]:
    s = neurite.neurite_state_metamodel(PAPER_DEFAULTS)
    scale = PAPER_PHYSICAL.scales
    if s.state is State.MOTILE:
        v = s.velocity * scale.velocity.to("um/h").magnitude
        verdict, why = _relative(v, 10.0, 0.5)
        return f"motile at {v:.3g} um/h (meta-model)", verdict, why
    return (f"{s.state.value}: Q_gc = {s.Q_gc:.4g} < Q_s = {s.Q_s:.4g}, length "
            f"{s.length * scale.length.to('um').magnitude:.3g} um (meta-model)", DIFFER,
            "with the paper's own Q_s (n = 2, m = 1/5) the growth cone cannot pull the "
            "axoplasm past its stall load at these defaults (errata, entry 9)")


@_row("default neurite, full model", "Sec. IV.B",
      "the neurite moves at about 10 um/h at the defaults")
def _default_full() -> tuple[str, str, str]:
    from .whole_neurite import neurite_state_full

    s = neurite_state_full(PAPER_DEFAULTS)
    scale = PAPER_PHYSICAL.scales
    if s.state is State.MOTILE:
        v = s.velocity * scale.velocity.to("um/h").magnitude
        verdict, why = _relative(v, 10.0, 0.5)
        return f"motile at {v:.3g} um/h (full model)", verdict, why
    if s.state is State.FAILED:
        return "solver failed", NOT_AVAILABLE, "the full whole-neurite solver did not converge"
    return (f"{s.state.value}: Q_gc = {s.Q_gc:.4g}, Q_s = {s.Q_s:.4g} (full model)", DIFFER,
            "the growth cone's stall load lies below the full model's stall threshold "
            "(errata, entry 9)")


@_row("drug trends", "Sec. IV.C, Table II, Figs. 6-8",
      "the experimental trends of the drug treatments of Table II")
def _trends() -> list[Comparison]:
    """One comparison per check of :data:`neurogel.trends.TRENDS` (meta-model).

    A check agrees when it is reproduced at every reference point where it says something
    (not ``vacuous``) and at least one; the reason gives each reference's outcome.
    """
    from .trends import run_trends

    by_key: dict[str, list] = {}
    for r in run_trends(scan=False):
        by_key.setdefault(r.key, []).append(r)
    out = []
    for key, results in by_key.items():
        said = [r for r in results if r.verdict != "vacuous"]
        ok = bool(said) and all(r.reproduced for r in said)
        ours = "; ".join(f"{r.reference}: {r.verdict} ({r.outcomes[-1].summary()})"
                         for r in results)
        why = " | ".join(f"{r.reference}: {r.explanation}" for r in results)
        out.append(Comparison(f"drug: {key}", "Sec. IV.C, Table II, Figs. 6-8", results[0].claim,
                              ours + " (meta-model, neurogel.trends)",
                              AGREE if ok else DIFFER, why))
    return out


def row_keys() -> list[str]:
    """Keys of all rows, in table order."""
    return list(ROWS)


def _evaluate(key: str) -> list[Comparison]:
    source, paper, func = ROWS[key]
    try:
        got = func()
    except ImportError as exc:
        return [Comparison(key, source, paper, "not available", NOT_AVAILABLE,
                           f"this build lacks the module it needs ({exc.name or exc})")]
    except Exception as exc:  # a failed computation is reported, never turned into a number
        return [Comparison(key, source, paper, "not available", NOT_AVAILABLE,
                           f"the computation failed: {type(exc).__name__}: {exc}")]
    if isinstance(got, list):
        return got
    return [Comparison(key, source, paper, *got)]


def compare(keys: Iterable[str] | None = None,
            progress: Callable[[str], None] | None = None) -> list[Comparison]:
    """Compute the rows named in ``keys`` (all by default), in table order.

    Parameters
    ----------
    keys
        Row keys (:func:`row_keys`); unknown keys raise :class:`ParameterError`.
    progress
        Called with each row's key once it is computed (e.g. to advance a progress bar).

    Returns
    -------
    list of Comparison
        One per row, or several for a row that expands (the drug trends).
    """
    chosen = list(ROWS) if keys is None else list(keys)
    unknown = [k for k in chosen if k not in ROWS]
    if unknown:
        raise ParameterError(f"keys given unknown row(s) {unknown}; valid rows are {list(ROWS)}")
    out: list[Comparison] = []
    for key in chosen:
        out.extend(_evaluate(key))
        if progress is not None:
            progress(key)
    return out


@dataclass(frozen=True)
class PaperFigure:
    """A figure of the paper: its number, LaTeX label, caption and the claim it supports."""

    number: int
    label: str
    caption: str
    claim: str


#: Figures 3-8 of the paper, as printed (captions shortened to their content).
PAPER_FIGURES: dict[int, PaperFigure] = {f.number: f for f in (
    PaperFigure(3, "fig:Scheme_VQ",
                "(a) Velocity-force relation in the absence of a cortical acto-myosin network. "
                "(b) Velocity-force relation in the absence of a microtubule network. "
                "(c) Two-threshold velocity-force relation in the general case.",
                "Without cortex the neurite grows for Q > Qmu and collapses below, with "
                "V = p sqrt(eps(1 + 1/a))/sqrt(1 + p); without microtubules it moves at "
                "(Q - Qc)/sqrt(a) for Q >= Qc and collapses below; in general there are two "
                "thresholds, Qmu and Q_s, with static states between them."),
    PaperFigure(4, "fig:lengthstatic",
                "Length-force relations for the static solutions given by Eq. eq_integ_length "
                "for different values of a (a) and w (b). Parameter Qc - Qmu = 5.",
                "The static length increases monotonically from 0 to infinity between Qmu and "
                "Qs0."),
    PaperFigure(5, "fig:phasediag",
                "(a) Numerically constructed phase diagram of the axoplasm, a = 0.1, w = 0.1, "
                "Qc - Qmu = 0.3; dashed: the meta-model. (b) Typical steady profiles of the "
                "microtubule velocity and density in the three phases for eps = 0.001.",
                "In the (Q, eps) plane: collapse for Q < Qmu, static for Qmu <= Q <= Q_s, "
                "motile for Q > Q_s, with Qmu < Q_s < Qs0; collapse comes with a backward "
                "microtubule flow along the whole axoplasm, motion with a flow increasing "
                "towards the tip and a boundary layer there."),
    PaperFigure(6, "fig:phasedrugs1",
                "Perturbation of the microtubule network by nocodazole, taxol (inset: "
                "latrunculin and BDM reducing Qc): whole-neurite phase diagrams from Qmu, Q_s "
                "and Q_gc at the default parameters.",
                "Nocodazole (Qmu up) stops or collapses the neurite, a collapse rescued by "
                "latrunculin or BDM (Qc down); high taxol (eps down) slows elongation."),
    PaperFigure(7, "fig:phasedrugs2",
                "Perturbations of the acto-myosin meshwork by cytochalasin and blebbistatin: "
                "whole-neurite phase diagram from Qmu, Q_s and Q_gc.",
                "Low cytochalasin (vp down) reduces the velocity, high cytochalasin (Qc down) "
                "increases it; blebbistatin (Qc down) initiates motility, which cytochalasin "
                "abolishes."),
    PaperFigure(8, "fig:phaseadhe",
                "Perturbations of the substrate adhesion by trypsin, blebbistatin and "
                "cytochalasin: whole-neurite phase diagrams from Qmu, Q_s and Q_gc.",
                "Trypsin (a down) leads to collapse or stall; blebbistatin lowers motility on "
                "less adherent substrates; the slowing by cytochalasin is attenuated on more "
                "adhesive substrates."),
)}


def paper_figure(name: str) -> PaperFigure | None:
    """The paper's figure a registered figure name refers to (``"fig5"``, ``"fig5b"``...).

    Examples
    --------
    >>> paper_figure("fig4").label
    'fig:lengthstatic'
    >>> paper_figure("convergence") is None
    True
    """
    match = re.match(r"fig(\d+)", name)
    return PAPER_FIGURES.get(int(match.group(1))) if match else None
