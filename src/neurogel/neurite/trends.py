"""The experimental trends of the paper (Introduction bullets, Sec. IV.C) as executable checks.

One rule gives every verdict (:data:`VERDICT_RULE`)
-------------------------------------------------
Each claim is checked at each reference point, on each route (the full model is the answer,
the meta-model is reported beside it), and reported separately for each:

1. *Starting state.*  The neurite before the tested drug: untreated, or after the claim's
   pretreatment (e.g. nocodazole before latrunculin) applied at its full effect (dose 1, or
   the top of its concentration regime).
2. *Right start or "not testable here".*  A claim is about a change: of state ("collapse or
   stall", "initiates motility", "abolishes motility", "rescues") or of velocity ("slows",
   "speeds up").  Each kind needs a starting state it can change: a rescue a collapsed or
   static neurite, an initiation a non-motile one, an abolition and every velocity claim a
   motile one, "collapse or stall" a static or motile one.  From any other start the verdict
   is ``not testable here``.
3. *The dose is the dose-response's.*  The tested drug is scanned over its whole dose range
   (:data:`DOSE_RANGES`: (0, 1], or the low (0, 0.5] / high (0.5, 1] concentration the claim
   names) on :data:`N_DOSES` doses, and the state changes along it are located by root
   finding (:mod:`neurogel.neurite.dose_response`).
4. *Verdict.*  ``reproduced`` when the claimed change happens at some dose of the range (the
   doses where it does are reported), ``not reproduced`` when it happens at none, ``failed``
   when the starting state could not be computed.

Two reference points are used, the same for both routes, and every result names its own:

``paper defaults``   the package's defaults, Table I of the paper
                     (:data:`neurogel.parameters.PAPER_DEFAULTS`: a=0.1, eps=1e-3, w=0.1,
                     vp=0.149, L/(2 l_c)=5.30, Qc=0.3, Qmu=0.03).  Both routes find it
                     *static* (Q_mu < Q_gc < Q_s), not motile at ~10 um/h as the text claims
                     (docs/errata.md);
``motile reference`` the same point with ``Qmu`` lowered until the meta-model, the model of
                     the paper's Figs. 6-8, moves at the 10 um/h the text states
                     (:func:`motile_reference`); the full model is evaluated at the same
                     point, where it moves more slowly.

Substrates of different adhesivity are modelled by multiplying ``a`` by the factors of
:data:`SUBSTRATES`.  :func:`compare_routes_on_claims` sets the two routes side by side per
claim and says which one the paper's text (which states every trend as reproduced) follows.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..analytic.neurite import NeuriteState
from ..parameters import PAPER_DEFAULTS, Dimensionless, ParameterError
from ..physical import PAPER_PHYSICAL
from ..results import State
from ..routes import DEFAULT_ROUTE, get_route, with_approximations
from ..treatments import REGIME_SWITCH, Treatment, apply_treatments, scaled
from .dose_response import state_changes
from .whole import neurite_state

__all__ = [
    "intervals_text",
    "VERDICT_RULE",
    "DOSE_RANGES",
    "N_DOSES",
    "SUBSTRATES",
    "VERDICTS",
    "Outcome",
    "TrendResult",
    "ClaimComparison",
    "TRENDS",
    "motile_reference",
    "reference_points",
    "run_trend",
    "run_trends",
    "towing_trend",
    "compare_routes_on_claims",
    "verdict_counts",
]

REPRODUCED, NOT_REPRODUCED, NOT_TESTABLE, FAILED = (
    "reproduced", "not reproduced", "not testable here", "failed")
#: The verdicts of the one rule (module docstring).
VERDICTS = (REPRODUCED, NOT_REPRODUCED, NOT_TESTABLE, FAILED)

#: The verdict rule in words, as the report prints it (module docstring).
VERDICT_RULE: tuple[str, ...] = (
    "Each claim is checked at the paper's defaults and at the motile reference, on the full "
    "model (the answer) and on the meta-model, and each is reported separately.",
    "The starting state is the neurite before the tested drug: untreated, or after the "
    "claim's pretreatment at its full effect.",
    "A claim is about a change, of state (collapse or stall, initiation, abolition, rescue) "
    "or of velocity (slows, speeds up); each needs a starting state it can change (a rescue a "
    "collapsed or static neurite, an initiation a non-motile one, an abolition and every "
    "velocity claim a motile one, collapse or stall a static or motile one); from any other "
    "start the verdict is 'not testable here'.",
    "The tested drug is scanned over its whole dose range (the low or high concentration the "
    "claim names), the dose-response's; its changes of state are located by root finding.",
    "'reproduced' when the claimed change happens at some dose of the range (the doses are "
    "reported), 'not reproduced' when at none, 'failed' when the starting state could not be "
    "computed.",
)

#: Dose range of a drug named plainly, at low or at high concentration (``"cytochalasin low"``).
DOSE_RANGES: dict[str, tuple[float, float]] = {
    "": (0.0, 1.0), "low": (0.0, REGIME_SWITCH),
    "high": (float(np.nextafter(REGIME_SWITCH, 1.0)), 1.0)}

#: Doses of the scan of the tested drug over its range.
N_DOSES = 41

#: Adhesivity of substrates as factors on the substrate friction ``zeta_c`` (polylysine
#: adhesive, laminin less adherent); ``a`` and ``L/(2 l_c)`` follow it
#: (:func:`neurogel.treatments.scaled`).
SUBSTRATES: dict[str, float] = {"polylysine": 1.0, "laminin": 0.5, "strongly adhesive": 2.0}

_RANK = {State.COLLAPSE: 0, State.STATIC: 1, State.MOTILE: 2}


@dataclass(frozen=True)
class Outcome:
    """A neurite state with its length in um and velocity in um/h (Table I scales)."""

    label: str
    state: NeuriteState

    @property
    def length_um(self) -> float:
        """Static length in um (``inf`` when motile, 0 when collapsed)."""
        return self.state.length * PAPER_PHYSICAL.scales.length.magnitude

    @property
    def velocity_um_per_h(self) -> float:
        """Tip velocity in um/h (0 unless motile)."""
        return self.state.velocity * PAPER_PHYSICAL.scales.velocity.magnitude

    def summary(self) -> str:
        """E.g. ``"static, l = 0.25 um"`` or ``"motile, V = 10 um/h"``."""
        s = self.state.state
        if s is State.MOTILE:
            return f"motile, V = {self.velocity_um_per_h:.3g} um/h"
        if s is State.STATIC:
            return f"static, l = {self.length_um:.3g} um"
        return s.value


@dataclass(frozen=True)
class TrendResult:
    """Outcome of one trend check at one reference point on one route.

    ``outcomes`` are the starting state and the state at the top dose of the range;
    ``holds_for`` the dose intervals ``(lo, hi)`` where the claim holds (``lo == hi`` for a
    single dose; empty when it holds at none; ``None`` when no dose was tested), ``changes``
    the located state changes.
    """

    key: str
    claim: str
    reference: str
    tested: str
    doses: tuple[float, float]
    outcomes: tuple[Outcome, ...]
    verdict: str
    explanation: str
    holds_for: tuple[tuple[float, float], ...] | None = None
    changes: str = ""
    method: str = DEFAULT_ROUTE

    @property
    def reproduced(self) -> bool:
        """True when the verdict is ``reproduced``."""
        return self.verdict == REPRODUCED

    def to_dict(self) -> dict[str, object]:
        """JSON-ready mapping; ``holds_for_doses`` is a list of ``[lo, hi]`` number pairs
        (``null`` when no dose was tested)."""
        return {
            "key": self.key, "claim": self.claim, "reference": self.reference,
            "route": self.method, "method": self.method, "tested": self.tested,
            "doses": list(self.doses),
            "verdict": self.verdict, "explanation": self.explanation,
            "holds_for_doses": (None if self.holds_for is None
                                else [[lo, hi] for lo, hi in self.holds_for]),
            "state_changes": self.changes,
            "outcomes": [{"label": o.label, "state": o.state.state.value,
                          "length_um": o.length_um, "velocity_um_per_h": o.velocity_um_per_h}
                         for o in self.outcomes],
        }

    def report(self) -> str:
        """Multi-line human-readable report."""
        span = (f" over doses [{self.doses[0]:.3g}, {self.doses[1]:.3g}]"
                if math.isfinite(self.doses[0]) else "")
        lines = [f"[{self.verdict}] {self.key}: {self.claim}",
                 f"    reference: {self.reference} ({self.method}); tested: {self.tested}{span}"]
        lines += [f"    {o.label}: {o.summary()}" for o in self.outcomes]
        lines.append(f"    -> {self.explanation}")
        if self.holds_for is not None:
            lines.append(f"    claim holds for {self.tested} doses: "
                         f"{intervals_text(self.holds_for)}")
        if self.changes:
            lines.append(f"    state changes along the dose: {self.changes}")
        return "\n".join(lines)


def motile_reference(p: Dimensionless = PAPER_DEFAULTS, velocity_um_per_h: float = 10.0,
                     method: str = DEFAULT_ROUTE) -> Dimensionless:
    """``p`` with ``Qmu`` lowered so that the neurite moves at ``velocity_um_per_h``.

    ``method`` is the route whose velocity is matched: the full model by default, or the
    meta-model by name (the trends' motile reference, :func:`reference_points`).

    Examples
    --------
    >>> round(motile_reference(method="metamodel").Qmu, 4)
    -0.0158
    """
    if not (math.isfinite(velocity_um_per_h) and velocity_um_per_h > 0):
        raise ParameterError(f"velocity_um_per_h must be finite and > 0, got {velocity_um_per_h!r}")
    valid = with_approximations("neurite")
    if method not in valid:
        raise ParameterError(f"method given an invalid value: {method!r}; valid methods are "
                             f"{list(valid)}")
    target = velocity_um_per_h / PAPER_PHYSICAL.scales.velocity.magnitude

    def excess(qmu: float) -> float:
        st = neurite_state(p.replace(Qmu=qmu), method)
        if not math.isfinite(st.velocity):
            raise ArithmeticError(f"the {method} route failed at Qmu = {qmu!r}")
        return st.velocity - target

    hi = p.Q_gc
    lo = hi - 1.0
    while excess(lo) < 0:
        lo = hi - 2.0 * (hi - lo)
        if hi - lo > 1e6:
            raise ParameterError(f"no Qmu gives {velocity_um_per_h} um/h at these parameters")
    return p.replace(Qmu=brentq(excess, lo, hi, xtol=1e-14 if method == "metamodel" else 1e-9))


def reference_points() -> dict[str, Dimensionless]:
    """The two labelled reference points (module docstring), the same for every route.

    Examples
    --------
    >>> list(reference_points())
    ['paper defaults', 'motile reference']
    """
    return {"paper defaults": PAPER_DEFAULTS,
            "motile reference": motile_reference(method="metamodel")}


# ---------------------------------------------------------------------------- the claims
#: Starting states each kind of claim can change (rule 2 of the module docstring).
_TESTABLE = {
    "collapse_or_stall": {State.STATIC, State.MOTILE},
    "motile": {State.COLLAPSE, State.STATIC},
    "abolished": {State.MOTILE},
    "rescue": {State.COLLAPSE, State.STATIC},
    "slower": {State.MOTILE},
    "faster": {State.MOTILE},
    "attenuated": {State.MOTILE},
}


def _holds(kind: str, before: NeuriteState, after: NeuriteState) -> bool:
    """Whether the claimed change from ``before`` to ``after`` happened."""
    if after.state is State.FAILED:
        return False
    rb, ra = _RANK[before.state], _RANK[after.state]
    if kind == "collapse_or_stall":
        return after.state is State.COLLAPSE or (rb == 2 and ra == 1)
    if kind == "motile":
        return ra == 2
    if kind == "abolished":
        return ra < 2
    if kind == "rescue":
        return ra > rb
    if kind == "slower":
        return ra < 2 or after.velocity < before.velocity
    if kind == "faster":
        return ra == 2 and after.velocity > before.velocity
    raise ValueError(f"unknown check kind {kind!r}")  # pragma: no cover


def _describe(before: NeuriteState, after: NeuriteState) -> str:
    b, a = before.state.value, after.state.value
    if before.state is after.state is State.MOTILE:
        return f"motile -> motile, V x {after.velocity / before.velocity:.4g}"
    if before.state is after.state is State.STATIC:
        return f"static -> static, length x {after.length / before.length:.4g}"
    return f"{b} -> {a}"


@dataclass(frozen=True)
class _Check:
    """Specification of one trend check.

    ``tested`` is a drug, optionally with its regime (``"taxol high"``); ``before`` the
    pretreatment drugs (each at its full effect); ``co_treated`` drugs applied with the
    tested one at the same dose.
    """

    key: str
    claim: str
    tested: str
    kind: str  # a key of _TESTABLE
    before: tuple[str, ...] = ()
    substrate: str = "polylysine"
    compare_substrate: str = ""  # for "attenuated": the more adhesive substrate
    co_treated: tuple[str, ...] = ()


def _split(key: str) -> tuple[str, str]:
    """``"taxol high"`` -> ``("taxol", "high")``; ``"BDM"`` -> ``("BDM", "")``."""
    for regime in ("low", "high"):
        if key.endswith(" " + regime):
            return key.removesuffix(" " + regime), regime
    return key, ""


def _full_effect(key: str) -> Treatment:
    drug, regime = _split(key)
    return Treatment(drug, DOSE_RANGES[regime][1])


def _tested(check: _Check, dose: float) -> list[Treatment]:
    drug = _split(check.tested)[0]
    return [Treatment(d, dose) for d in (drug, *check.co_treated)]


def intervals_text(spans: tuple[tuple[float, float], ...]) -> str:
    """Text of dose intervals: ``[lo, hi]`` each, a single dose alone, ``none`` when empty.

    Examples
    --------
    >>> intervals_text(((0.35, 1.0), (0.1, 0.1))), intervals_text(())
    ('[0.35, 1], 0.1', 'none')
    """
    if not spans:
        return "none"
    return ", ".join(f"[{lo:.3g}, {hi:.3g}]" if hi > lo else f"{lo:.3g}" for lo, hi in spans)


def _intervals(doses: np.ndarray, ok: list[bool]) -> tuple[tuple[float, float], ...]:
    """The runs of consecutive doses where ``ok`` holds, as ``(first, last)`` doses."""
    spans: list[tuple[float, float]] = []
    start, prev = None, 0.0
    for d, flag in zip(doses, ok, strict=True):
        if flag and start is None:
            start = d
        if not flag and start is not None:
            spans.append((start, prev))
            start = None
        prev = d
    if start is not None:
        spans.append((start, prev))
    return tuple((float(lo), float(hi)) for lo, hi in spans)


def _scan(check: _Check, base: Dimensionless, method: str, n_doses: int
          ) -> tuple[np.ndarray, list[NeuriteState], str]:
    """States along the tested dose from the pretreated ``base``, and the located changes."""
    lo, hi = DOSE_RANGES[_split(check.tested)[1]]
    doses = np.linspace(lo, hi, n_doses)
    states = [neurite_state(apply_treatments(base, _tested(check, float(d))), method)
              for d in doses]
    drugs = [t.drug for t in _tested(check, hi)]
    found = state_changes(base, drugs, doses, [s.state for s in states], method)
    return doses, states, "; ".join(c.describe() for c in found)


#: Outcomes, verdict, explanation, dose intervals where the claim holds, located changes.
_Evaluation = tuple[tuple[Outcome, ...], str, str, tuple[tuple[float, float], ...] | None, str]


def _attenuated(check: _Check, ref: Dimensionless, base: Dimensionless, method: str,
                n_doses: int) -> _Evaluation:
    """The drop in velocity by the tested drug is smaller on the more adhesive substrate."""
    strong = scaled(ref, "zeta_c", SUBSTRATES[check.compare_substrate])
    doses, on_base, changes = _scan(check, base, method, n_doses)
    _, on_strong, _ = _scan(check, strong, method, n_doses)
    b0, s0 = neurite_state(base, method), neurite_state(strong, method)
    outs = (Outcome(f"untreated on {check.substrate}", b0),
            Outcome(f"{check.tested} on {check.substrate}", on_base[-1]),
            Outcome(f"untreated on {check.compare_substrate}", s0),
            Outcome(f"{check.tested} on {check.compare_substrate}", on_strong[-1]))
    if not (b0.state is s0.state is State.MOTILE):
        return (outs, NOT_TESTABLE, "needs a motile neurite on both substrates before the "
                f"drug: {b0.state.value} and {s0.state.value}", None, changes)
    ok = []
    for sb, ss in zip(on_base, on_strong, strict=True):
        drop_b = 1 - (sb.velocity if sb.state is State.MOTILE else 0.0) / b0.velocity
        drop_s = 1 - (ss.velocity if ss.state is State.MOTILE else 0.0) / s0.velocity
        ok.append(0 < drop_s < drop_b)
    top_b = 1 - on_base[-1].velocity / b0.velocity
    top_s = 1 - on_strong[-1].velocity / s0.velocity
    why = (f"at the top dose the velocity drops by {100 * top_b:.3g}% on {check.substrate}, "
           f"{100 * top_s:.3g}% on {check.compare_substrate}")
    return (outs, REPRODUCED if any(ok) else NOT_REPRODUCED, why, _intervals(doses, ok),
            changes)


def _evaluate(check: _Check, ref: Dimensionless, method: str, n_doses: int
              ) -> _Evaluation:
    """Outcomes, verdict, explanation, doses where the claim holds, located changes."""
    sub = f" on {check.substrate}" if check.substrate != "polylysine" else ""
    base = apply_treatments(scaled(ref, "zeta_c", SUBSTRATES[check.substrate]),
                            [_full_effect(k) for k in check.before])
    if check.kind == "attenuated":
        return _attenuated(check, ref, base, method, n_doses)
    before = neurite_state(base, method)
    pre = " + ".join(f"{k} (full effect)" for k in check.before) or "untreated"
    start = Outcome(pre + sub, before)
    if before.state is State.FAILED:
        return (start,), FAILED, "the starting state could not be computed", None, ""
    if before.state not in _TESTABLE[check.kind]:
        need = " or ".join(sorted(s.value for s in _TESTABLE[check.kind]))
        return ((start,), NOT_TESTABLE,
                f"starts {before.state.value}; the claim needs a {need} neurite", None, "")
    doses, states, changes = _scan(check, base, method, n_doses)
    ok = [_holds(check.kind, before, st) for st in states]
    top = Outcome(" + ".join([*check.before, check.tested, *check.co_treated])
                  + f" (dose {doses[-1]:.3g}){sub}", states[-1])
    failed = sum(st.state is State.FAILED for st in states)
    why = "at the top dose: " + _describe(before, states[-1])
    if failed:
        why += f"; {failed} of {len(states)} doses failed to solve"
    if not any(ok) and before.state is State.COLLAPSE and check.kind == "rescue":
        why += " (collapse needs Q_gc <= Q_mu, and Q_c enters neither Q_gc nor Q_mu)"
    return ((start, top), REPRODUCED if any(ok) else NOT_REPRODUCED, why,
            _intervals(doses, ok), changes)


#: The checks: Introduction bullets and Sec. IV.C of the paper.
TRENDS: tuple[_Check, ...] = (
    _Check("nocodazole", "nocodazole (microtubule depletion) -> collapse or stall",
           "nocodazole", "collapse_or_stall"),
    _Check("nocodazole+latrunculin", "nocodazole-induced collapse/stall rescued by latrunculin",
           "latrunculin", "rescue", before=("nocodazole",)),
    _Check("nocodazole+BDM", "nocodazole-induced collapse/stall rescued by BDM",
           "BDM", "rescue", before=("nocodazole",)),
    _Check("blebbistatin", "blebbistatin (contractility inhibition) initiates motility",
           "blebbistatin", "motile"),
    _Check("blebbistatin+nocodazole", "blebbistatin-induced motility abolished by nocodazole",
           "nocodazole", "abolished", before=("blebbistatin",)),
    _Check("blebbistatin+cytochalasin",
           "blebbistatin-induced motility abolished by (low) cytochalasin",
           "cytochalasin low", "abolished", before=("blebbistatin",)),
    _Check("cytochalasin low", "low cytochalasin (v_p down) slows the neurite",
           "cytochalasin low", "slower"),
    _Check("cytochalasin high", "high cytochalasin (v_p and Q_c down) speeds the neurite up",
           "cytochalasin high", "faster"),
    _Check("taxol high", "high taxol (eps down) slows elongation", "taxol high", "slower"),
    _Check("taxol low", "low taxol (Q_mu down) speeds elongation up", "taxol low", "faster"),
    _Check("epothilone B", "epothilone B (microtubule polymerisation) initiates growth",
           "epothilone B", "motile"),
    _Check("trypsin", "trypsin (adhesion loss, a down) -> collapse or stall",
           "trypsin", "collapse_or_stall"),
    _Check("blebbistatin on laminin",
           "blebbistatin lowers motility on less adherent laminin, where it also lowers "
           "adhesion (paper's speculation: blebbistatin with trypsin-like a loss, same dose)",
           "blebbistatin", "slower", substrate="laminin", co_treated=("trypsin",)),
    _Check("cytochalasin vs adhesion",
           "the slowing by low cytochalasin is attenuated on more adhesive substrates",
           "cytochalasin low", "attenuated", compare_substrate="strongly adhesive"),
)


def run_trend(check: _Check, reference: str, p: Dimensionless, method: str = DEFAULT_ROUTE,
              n_doses: int = N_DOSES) -> TrendResult:
    """Run one check at the reference point ``p`` named ``reference`` by the one rule."""
    get_route(method, "neurite")  # an unknown route fails here, before any work
    if not isinstance(n_doses, int) or n_doses < 2:
        raise ParameterError(f"n_doses must be an integer >= 2, got {n_doses!r}")
    outcomes, verdict, why, holds, changes = _evaluate(check, p, method, n_doses)
    return TrendResult(check.key, check.claim, reference, check.tested,
                       DOSE_RANGES[_split(check.tested)[1]], outcomes, verdict, why, holds,
                       changes, method)


def towing_trend(reference: str, p: Dimensionless, method: str = DEFAULT_ROUTE) -> TrendResult:
    """Growth under axial force (Introduction): retraction below ``F_mu``, elastic elongation
    to a longer static length as the force grows below ``F_s``, growth above it.

    The growth cone is lifted (:mod:`neurogel.neurite.towing`); with ``g = F_s - F_mu`` the
    forces are ``F_mu - g``, ``F_mu + g/4``, ``F_mu + 3g/4`` and ``F_s + g`` (d = 1 um).
    """
    from .towing import thresholds, tow

    get_route(method, "point")  # an unknown route fails here, before any work
    thr = thresholds(p, method)
    gap = thr.F_s_pN - thr.F_mu_pN
    forces = (thr.F_mu_pN - gap, thr.F_mu_pN + 0.25 * gap, thr.F_mu_pN + 0.75 * gap,
              thr.F_s_pN + gap)
    outs = []
    for F in forces:
        r = tow(p, F, method)
        outs.append(Outcome(f"tip force {F:.3g} pN", NeuriteState(
            r.state, r.length, r.velocity, p.Qmu, thr.Q_s, math.nan, r.Q, method)))
    states = [o.state.state for o in outs]
    ok = (states == [State.COLLAPSE, State.STATIC, State.STATIC, State.MOTILE]
          and outs[2].state.length > outs[1].state.length and outs[3].state.velocity > 0)
    why = (f"thresholds F_mu = {thr.F_mu_pN:.3g} pN, F_s = {thr.F_s_pN:.3g} pN; "
           + " / ".join(o.summary() for o in outs))
    return TrendResult("towing", "axial force: elastic elongation below a threshold, growth "
                       "at finite velocity above it", reference, "tip force",
                       (math.nan, math.nan), tuple(outs), REPRODUCED if ok else NOT_REPRODUCED,
                       why, method=method)


def run_trends(method: str = DEFAULT_ROUTE, references: dict[str, Dimensionless] | None = None,
               keys: Sequence[str] | None = None, n_doses: int = N_DOSES) -> list[TrendResult]:
    """Run every check (or those named in ``keys``) at every reference point on one route.

    The key ``"towing"`` is :func:`towing_trend`; the others are :data:`TRENDS`.

    Examples
    --------
    >>> r = run_trends(keys=["blebbistatin"], n_doses=5)
    >>> [(x.reference, x.verdict) for x in r]  # doctest: +NORMALIZE_WHITESPACE
    [('paper defaults', 'reproduced'), ('motile reference', 'not testable here')]
    """
    get_route(method, "neurite")  # an unknown route fails here, before any work
    refs = reference_points() if references is None else references
    known = {c.key: c for c in TRENDS}
    if keys is not None:
        unknown = [k for k in keys if k not in known and k != "towing"]
        if unknown:
            raise ParameterError(f"unknown trend(s) {unknown}; valid trends are "
                                 f"{['towing', *known]}")
    with_towing = keys is None or "towing" in keys
    checks = TRENDS if keys is None else tuple(known[k] for k in keys if k != "towing")
    out = []
    for name, p in refs.items():
        if with_towing:
            out.append(towing_trend(name, p, method))
        out += [run_trend(c, name, p, method, n_doses) for c in checks]
    return out


def verdict_counts(results: Sequence[TrendResult]) -> dict[str, int]:
    """How many results have each verdict of :data:`VERDICTS`."""
    return {v: sum(r.verdict == v for r in results) for v in VERDICTS}


@dataclass(frozen=True)
class ClaimComparison:
    """One claim at one reference point by both routes, and which one the paper follows."""

    key: str
    claim: str
    reference: str
    full: TrendResult
    metamodel: TrendResult

    @property
    def agree(self) -> bool:
        """True when both routes give the same verdict."""
        return self.full.verdict == self.metamodel.verdict

    @property
    def paper_follows(self) -> str:
        """The route whose verdict matches the paper's text, which states every trend as
        observed: ``"both"``, ``"full model"``, ``"meta-model"`` or ``"neither"``."""
        f, m = self.full.reproduced, self.metamodel.reproduced
        return {(True, True): "both", (True, False): "full model",
                (False, True): "meta-model", (False, False): "neither"}[(f, m)]


def compare_routes_on_claims(references: dict[str, Dimensionless] | None = None,
                             keys: Sequence[str] | None = None,
                             n_doses: int = N_DOSES) -> list[ClaimComparison]:
    """Every claim at every reference point on the full model and on the meta-model."""
    full = run_trends("full", references, keys, n_doses)
    meta = run_trends("metamodel", references, keys, n_doses)
    return [ClaimComparison(f.key, f.claim, f.reference, f, m)
            for f, m in zip(full, meta, strict=True)]
