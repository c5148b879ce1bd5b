"""The experimental trends of the paper (Introduction bullets, Sec. IV.C) as executable checks.

Each check applies the treatments of Table II (:mod:`neurogel.treatments`) at the doses of the
single table :data:`DOSES` to a reference point, computes the whole-neurite state before and
after (:func:`neurogel.neurite.whole.neurite_state`), and says whether the predicted change is
the one the paper reports.  A verdict is one of

``reproduced``      the predicted change is the reported one;
``not reproduced``  it is not;
``vacuous``         the claim is about a velocity change but the neurite is static before and
                    after (e.g. "slows" from a static baseline), so the model says nothing.
``negligible``      the velocity changes in the claimed direction but by less than
                    :data:`NEGLIGIBLE` (1 %) with the state unchanged.

Two reference points are used, and every result names its own:

``paper defaults``   the package's defaults, Table I of the paper
                     (:data:`neurogel.parameters.PAPER_DEFAULTS`: a=0.1, eps=1e-3, w=0.1,
                     vp=0.149, L/(2 l_c)=5.30, Qc=0.3, Qmu=0.03).  The meta-model finds it
                     *static* (Q_mu < Q_gc < Q_s), not motile at ~10 um/h as the text claims
                     (docs/errata.md);
``motile reference`` the same point with ``Qmu`` lowered until the meta-model neurite moves at
                     10 um/h (Qmu ~ -0.016, :func:`motile_reference`): the velocity the paper
                     used to choose Qmu.

Every check also reports the doses of its tested drug, on a grid of 21 doses in [0, 1],
for which the claim holds (:attr:`TrendResult.holds_for`).  Substrates of different adhesivity
are modelled by multiplying ``a`` by the factors of :data:`SUBSTRATES`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..analytic.neurite import NeuriteState
from ..parameters import PAPER_DEFAULTS, Dimensionless, ParameterError
from ..physical import PAPER_PHYSICAL
from ..results import State
from ..routes import get_route
from ..treatments import Treatment, apply_treatments
from .whole import neurite_state

__all__ = [
    "DOSES",
    "NEGLIGIBLE",
    "SUBSTRATES",
    "Outcome",
    "TrendResult",
    "TRENDS",
    "motile_reference",
    "reference_points",
    "run_trend",
    "run_trends",
    "towing_trend",
]

#: The one dose table used by every check (fraction of each drug's maximal effect).
DOSES: dict[str, float] = {
    "blebbistatin": 0.5,
    "BDM": 0.5,
    "latrunculin": 0.5,
    "nocodazole": 0.5,
    "nocodazole low": 0.25,
    "epothilone B": 0.5,
    "trypsin": 0.5,
    "cytochalasin low": 0.4,
    "cytochalasin high": 1.0,
    "taxol low": 0.4,
    "taxol high": 1.0,
}

#: Adhesivity of substrates as factors on ``a`` (polylysine adhesive, laminin less adherent).
SUBSTRATES: dict[str, float] = {"polylysine": 1.0, "laminin": 0.5, "strongly adhesive": 2.0}

#: Relative velocity change below which a claimed speed-up or slow-down is called negligible.
NEGLIGIBLE = 0.01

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
    """Outcome of one trend check at one reference point."""

    key: str
    claim: str
    reference: str
    tested: str
    dose: float
    outcomes: tuple[Outcome, ...]
    verdict: str
    explanation: str
    holds_for: str = ""

    @property
    def reproduced(self) -> bool:
        """True when the verdict is ``reproduced``."""
        return self.verdict == "reproduced"

    def to_dict(self) -> dict[str, object]:
        """JSON-ready mapping."""
        return {
            "key": self.key, "claim": self.claim, "reference": self.reference,
            "tested": self.tested, "dose": self.dose, "verdict": self.verdict,
            "explanation": self.explanation, "holds_for_doses": self.holds_for,
            "outcomes": [{"label": o.label, "state": o.state.state.value,
                          "length_um": o.length_um, "velocity_um_per_h": o.velocity_um_per_h}
                         for o in self.outcomes],
        }

    def report(self) -> str:
        """Multi-line human-readable report."""
        lines = [f"[{self.verdict}] {self.key}: {self.claim}",
                 f"    reference: {self.reference}; tested: {self.tested}"
                 + (f" at dose {self.dose:g}" if math.isfinite(self.dose) else "")]
        lines += [f"    {o.label}: {o.summary()}" for o in self.outcomes]
        lines.append(f"    -> {self.explanation}")
        if self.holds_for:
            lines.append(f"    claim holds for {self.tested} doses: {self.holds_for}")
        return "\n".join(lines)


def motile_reference(p: Dimensionless = PAPER_DEFAULTS, velocity_um_per_h: float = 10.0,
                     method: str = "metamodel") -> Dimensionless:
    """``p`` with ``Qmu`` lowered so that the neurite moves at ``velocity_um_per_h``.

    ``method`` is the route whose velocity is matched (``"metamodel"`` or ``"full"``).

    Examples
    --------
    >>> round(motile_reference().Qmu, 4)
    -0.0158
    """
    if not (math.isfinite(velocity_um_per_h) and velocity_um_per_h > 0):
        raise ParameterError(f"velocity_um_per_h must be finite and > 0, got {velocity_um_per_h!r}")
    if method not in ("metamodel", "full"):
        raise ParameterError(f"method given an invalid value: {method!r}; valid methods are "
                             "['metamodel', 'full']")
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


def reference_points(method: str = "metamodel") -> dict[str, Dimensionless]:
    """The two labelled reference points (module docstring); for ``method="full"`` the motile
    reference moves at 10 um/h in the full model."""
    if method == "metamodel":
        return {"paper defaults": PAPER_DEFAULTS,
                "motile reference (10 um/h)": motile_reference()}
    return {"paper defaults": PAPER_DEFAULTS,
            f"motile reference (10 um/h, {method} model)": motile_reference(method=method)}


# ---------------------------------------------------------------------------- predicates
def _faster(before: NeuriteState, after: NeuriteState) -> bool:
    rb, ra = _RANK.get(before.state, -1), _RANK.get(after.state, -1)
    return ra > rb or (ra == rb == 2 and after.velocity > before.velocity)


def _slower(before: NeuriteState, after: NeuriteState) -> bool:
    rb, ra = _RANK.get(before.state, -1), _RANK.get(after.state, -1)
    return rb == 2 and (ra < 2 or after.velocity < before.velocity)


def _both_static(before: NeuriteState, after: NeuriteState) -> bool:
    return before.state is State.STATIC and after.state is State.STATIC


def _collapse_or_stall(before: NeuriteState, after: NeuriteState) -> bool:
    if after.state is State.COLLAPSE:
        return before.state is not State.COLLAPSE
    if after.state is State.STATIC:
        return before.state is State.MOTILE or after.length < before.length
    return False


def _describe(before: NeuriteState, after: NeuriteState) -> str:
    b, a = before.state.value, after.state.value
    if before.state is after.state is State.MOTILE:
        return f"motile -> motile, V x {after.velocity / before.velocity:.4g}"
    if before.state is after.state is State.STATIC:
        return f"static -> static, length x {after.length / before.length:.4g}"
    return f"{b} -> {a}"


@dataclass(frozen=True)
class _Check:
    """Specification of one trend check."""

    key: str
    claim: str
    tested: str  # key into DOSES
    kind: str  # collapse_or_stall | motile | faster | slower | abolished | rescue | attenuated
    before: tuple[str, ...] = ()  # DOSES keys applied to form the baseline
    substrate: str = "polylysine"
    compare_substrate: str = ""  # for "attenuated": the more adhesive substrate
    co_treated: tuple[str, ...] = ()  # applied with the tested drug, at its dose


def _treatment(key: str, doses: dict[str, float]) -> Treatment:
    drug = key.removesuffix(" low").removesuffix(" high")
    return Treatment(drug, doses[key])


def _state(p: Dimensionless, keys: tuple[str, ...], doses: dict[str, float],
           method: str) -> NeuriteState:
    return neurite_state(apply_treatments(p, [_treatment(k, doses) for k in keys]), method)


def _evaluate(check: _Check, ref: Dimensionless, doses: dict[str, float], method: str
              ) -> tuple[tuple[Outcome, ...], str, str]:
    base = ref.replace(a=ref.a * SUBSTRATES[check.substrate])
    sub = f" on {check.substrate}" if check.substrate != "polylysine" else ""
    pre_label = " + ".join(check.before) or "untreated"
    before = _state(base, check.before, doses, method)
    treated_keys = check.before + (check.tested,) + check.co_treated
    coupled = {**doses, **{k: doses[check.tested] for k in check.co_treated}}
    after = _state(base, treated_keys, coupled, method)
    outcomes = [Outcome(pre_label + sub, before), Outcome(" + ".join(treated_keys) + sub, after)]
    change = _describe(before, after)
    if check.kind == "attenuated":
        strong = ref.replace(a=ref.a * SUBSTRATES[check.compare_substrate])
        sb, sa = _state(strong, (), doses, method), _state(strong, (check.tested,), doses, method)
        outcomes += [Outcome(f"untreated on {check.compare_substrate}", sb),
                     Outcome(f"{check.tested} on {check.compare_substrate}", sa)]
        if not (before.state is after.state is sb.state is sa.state is State.MOTILE):
            return tuple(outcomes), "vacuous", "needs motile neurites on both substrates"
        drop, drop_strong = 1 - after.velocity / before.velocity, 1 - sa.velocity / sb.velocity
        ok = 0 < drop_strong < drop
        return (tuple(outcomes), "reproduced" if ok else "not reproduced",
                f"velocity drop {100 * drop:.3g}% on {check.substrate}, "
                f"{100 * drop_strong:.3g}% on {check.compare_substrate}")
    if any(s.state is State.FAILED for s in (before, after)):
        return tuple(outcomes), "not reproduced", "a solve failed: " + change
    if check.kind == "collapse_or_stall":
        ok = _collapse_or_stall(before, after)
    elif check.kind == "motile":
        ok = after.state is State.MOTILE and _faster(before, after)
    elif check.kind == "faster":
        if _both_static(before, after):
            return tuple(outcomes), "vacuous", change + " (static before and after)"
        ok = _faster(before, after)
    elif check.kind == "slower":
        if before.state is not State.MOTILE:
            return tuple(outcomes), "vacuous", change + " (not motile before: cannot slow)"
        ok = _slower(before, after)
    elif check.kind == "abolished":
        if before.state is not State.MOTILE:
            return tuple(outcomes), "not reproduced", change + " (no motility to abolish)"
        ok = after.state is not State.MOTILE
    elif check.kind == "rescue":
        if before.state is State.MOTILE:
            return tuple(outcomes), "vacuous", change + " (nothing to rescue: motile before)"
        ok = _RANK[after.state] > _RANK[before.state]
        if not ok and before.state is State.COLLAPSE:
            change += " (collapse needs Q_gc <= Q_mu, and Q_c does not enter Q_gc or Q_mu)"
    else:  # pragma: no cover - the table below holds the only kinds
        raise ValueError(f"unknown check kind {check.kind!r}")
    if (ok and check.kind in ("faster", "slower") and before.state is after.state
            and abs(after.velocity / before.velocity - 1.0) < NEGLIGIBLE):
        return tuple(outcomes), "negligible", change + " (below 1 %)"
    return tuple(outcomes), "reproduced" if ok else "not reproduced", change


#: The checks: Introduction bullets and Sec. IV.C of the paper.
TRENDS: tuple[_Check, ...] = (
    _Check("nocodazole", "nocodazole (microtubule depletion) -> collapse or stall",
           "nocodazole", "collapse_or_stall"),
    _Check("nocodazole+latrunculin", "nocodazole-induced collapse/stall rescued by latrunculin",
           "latrunculin", "rescue", before=("nocodazole",)),
    _Check("nocodazole+BDM", "nocodazole-induced collapse/stall rescued by BDM",
           "BDM", "rescue", before=("nocodazole",)),
    _Check("nocodazole low+latrunculin",
           "nocodazole-induced stall (lower dose) rescued by latrunculin",
           "latrunculin", "rescue", before=("nocodazole low",)),
    _Check("nocodazole low+BDM", "nocodazole-induced stall (lower dose) rescued by BDM",
           "BDM", "rescue", before=("nocodazole low",)),
    _Check("blebbistatin", "blebbistatin (contractility inhibition) -> motility",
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
    _Check("epothilone B", "epothilone B (microtubule polymerisation) -> growth",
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


def _intervals(doses: np.ndarray, ok: list[bool]) -> str:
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
    if not spans:
        return "none"
    return ", ".join(f"[{lo:.2f}, {hi:.2f}]" if hi > lo else f"{lo:.2f}" for lo, hi in spans)


def run_trend(check: _Check, reference: str, p: Dimensionless, method: str = "metamodel",
              scan: bool = True) -> TrendResult:
    """Run one check at the reference point ``p`` named ``reference``.

    With ``scan`` the tested dose is also varied over 21 doses in [0, 1].
    """
    get_route(method, "neurite")  # an unknown route fails here, before any work
    outcomes, verdict, why = _evaluate(check, p, DOSES, method)
    holds = ""
    if scan:
        grid = np.linspace(0.0, 1.0, 21)
        flags = [_evaluate(check, p, {**DOSES, check.tested: float(d)}, method)[1]
                 == "reproduced" for d in grid]
        holds = _intervals(grid, flags)
    return TrendResult(check.key, check.claim, reference, check.tested, DOSES[check.tested],
                       outcomes, verdict, why, holds)


def towing_trend(reference: str, p: Dimensionless, method: str = "metamodel") -> TrendResult:
    """Growth under axial force (Introduction): retraction below ``F_mu``, elastic elongation
    to a longer static length as the force grows below ``F_s``, growth above it.

    The growth cone is lifted (:mod:`neurogel.neurite.towing`); with ``g = F_s - F_mu`` the
    forces are ``F_mu - g``, ``F_mu + g/4``, ``F_mu + 3g/4`` and ``F_s + g`` (d = 1 um).
    """
    from .towing import thresholds, tow

    route = "metamodel" if method == "metamodel" else "full"
    thr = thresholds(p, route)
    gap = thr.F_s_pN - thr.F_mu_pN
    forces = (thr.F_mu_pN - gap, thr.F_mu_pN + 0.25 * gap, thr.F_mu_pN + 0.75 * gap,
              thr.F_s_pN + gap)
    outs = []
    for F in forces:
        r = tow(p, F, route)
        outs.append(Outcome(f"tip force {F:.3g} pN", NeuriteState(
            r.state, r.length, r.velocity, p.Qmu, thr.Q_s, math.nan, r.Q, route)))
    states = [o.state.state for o in outs]
    ok = (states == [State.COLLAPSE, State.STATIC, State.STATIC, State.MOTILE]
          and outs[2].state.length > outs[1].state.length and outs[3].state.velocity > 0)
    why = (f"thresholds F_mu = {thr.F_mu_pN:.3g} pN, F_s = {thr.F_s_pN:.3g} pN; "
           + " / ".join(o.summary() for o in outs))
    return TrendResult("towing", "axial force: elastic elongation below a threshold, growth "
                       "at finite velocity above it", reference, "tip force", math.nan,
                       tuple(outs), "reproduced" if ok else "not reproduced", why)


def run_trends(method: str = "metamodel", scan: bool = True,
               references: dict[str, Dimensionless] | None = None,
               keys: list[str] | None = None) -> list[TrendResult]:
    """Run every check (or those named in ``keys``) at every reference point.

    The key ``"towing"`` is :func:`towing_trend`; the others are :data:`TRENDS`.

    Examples
    --------
    >>> r = run_trends(scan=False, keys=["blebbistatin"])
    >>> [(x.reference, x.verdict) for x in r]  # doctest: +NORMALIZE_WHITESPACE
    [('paper defaults', 'reproduced'), ('motile reference (10 um/h)', 'reproduced')]
    """
    refs = reference_points(method) if references is None else references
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
        out += [run_trend(c, name, p, method, scan) for c in checks]
    return out
