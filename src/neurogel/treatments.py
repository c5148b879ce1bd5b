"""Drug treatments of Table II as named, composable transforms of the dimensionless groups.

Each drug of Table II acts on one or more of ``Qc``, ``vp``, ``Qmu``, ``eps`` and ``a`` in the
direction the table states.  A *dose* is a number in ``[0, 1]``: the fraction of the drug's
maximal effect that is applied (0: untreated, 1: the maximal effect documented below).  Every
effect acts on a window ``[lo, hi]`` of doses and grows linearly with the dose inside it:
``f = clip((dose - lo)/(hi - lo), 0, 1)``.  Three kinds of change exist:

``scale``  ``value * (1 - size f)``            (a fractional reduction, ``0 < size < 1``);
``decade`` ``value * 10**(-size f)``           (a reduction by ``size`` decades);
``shift``  ``value + size f``                  (an additive change of a load).

Between no drug and its full effect a fractional reduction is interpolated *linearly* (the
dose is the fraction of the targeted activity that is inhibited: half the dose, half the
myosin, actin polymerisation or adhesion lost), a change over decades *geometrically* (the
microtubule rate ``eps`` spans two decades, so equal dose steps are equal factors) and a load
shift linearly (a load is additive).

Maximal effects (dose = 1)
--------------------------
=============  =========================================  ==========================
drug           Table II                                   maximal effect
=============  =========================================  ==========================
blebbistatin   inhibits myosin II: Qc down                Qc x 0.1
BDM            inhibits myosin II: Qc down                Qc x 0.1
cytochalasin   low: vp down; high: also Qc down           vp x 0.5 over doses [0, 0.5];
                                                          Qc x 0.1 over doses [0.5, 1]
latrunculin    destroys the actin meshwork: vp, Qc down   vp x 0.5, Qc x 0.1
nocodazole     depolymerises microtubules: Qmu up         Qmu + 0.05
epothilone B   polymerises microtubules: Qmu down         Qmu - 0.05
taxol          low: Qmu down; high: eps down              Qmu - 0.03 over [0, 0.5] (low
                                                          only); eps / 100 over [0.5, 1]
trypsin        detaches the neurite: a down               a x 0.1
=============  =========================================  ==========================

The two concentration-dependent drugs switch regime at ``dose = 0.5``
(:data:`REGIME_SWITCH`): a dose at or below it is the *low* concentration of the paper, a dose
above it the *high* one.  Cytochalasin at high concentration keeps its (saturated) v_p effect
and adds the loss of contractility; taxol at high concentration blocks the microtubule
dynamics (eps down by up to two decades) *instead of* lowering Qmu (the paper: the low
concentration "primarily lowers Q_mu", the high one is "a decrease of eps").

The load shifts are of the order of the paper's ``Qmu = 0.03``; the fractional changes are
strong inhibitions (low cytochalasin halves ``vp``, far enough to reach the collapse of the
default neurite, which sets in once ``vp`` falls below about 0.095: the growth cone's stall
load ``Q_gc = sqrt(a) vp tanh(L/(2 l_c))`` then drops below ``Q_mu``).  These sizes are
choices of this package, not values of the paper, which gives directions only.

Examples
--------
>>> from neurogel.parameters import Dimensionless
>>> round(treat(Dimensionless(), "blebbistatin", 0.5).Qc, 6)
0.165
>>> p = apply_treatments(Dimensionless(), [Treatment("nocodazole", 0.2),
...                                         Treatment("BDM", 1.0)])
>>> round(p.Qmu, 6), round(p.Qc, 6)
(0.04, 0.03)
>>> try:
...     Treatment("aspirin", 0.5)
... except ParameterError as exc:
...     print(str(exc)[:52])
unknown drug 'aspirin'; valid drugs are ['BDM', 'ble
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from .parameters import Dimensionless, ParameterError, check_finite

__all__ = [
    "Effect",
    "Drug",
    "DRUGS",
    "REGIME_SWITCH",
    "Treatment",
    "apply_treatments",
    "treat",
    "drug_names",
    "describe_drug",
]

#: Dose separating the low and the high concentration of cytochalasin and taxol.
REGIME_SWITCH = 0.5

_KINDS = ("scale", "decade", "shift")
_TARGETS = ("Qc", "vp", "Qmu", "eps", "a")


@dataclass(frozen=True)
class Effect:
    """Change of one parameter by a drug, linear in the dose over a window of doses.

    Parameters
    ----------
    parameter : str
        One of ``Qc, vp, Qmu, eps, a``.
    kind : str
        ``"scale"`` (multiply by ``1 - size f``), ``"decade"`` (multiply by ``10**(-size f)``)
        or ``"shift"`` (add ``size f``).
    size : float
        The maximal change (reached at the top of the window).
    window : tuple of float
        Doses ``(lo, hi)``, ``0 <= lo < hi <= 1``, over which the effect grows from 0 to full.
    only : str
        ``"low"`` or ``"high"``: the effect acts only in that concentration regime
        (:data:`REGIME_SWITCH`); ``""`` (default) at every dose.
    """

    parameter: str
    kind: str
    size: float
    window: tuple[float, float] = (0.0, 1.0)
    only: str = ""

    def __post_init__(self) -> None:
        if self.parameter not in _TARGETS:
            raise ParameterError(f"effect parameter {self.parameter!r} must be one of {_TARGETS}")
        if self.kind not in _KINDS:
            raise ParameterError(f"effect kind {self.kind!r} must be one of {_KINDS}")
        if self.kind == "scale" and not 0.0 < self.size < 1.0:
            raise ParameterError(f"a 'scale' effect needs 0 < size < 1, got {self.size!r}")
        lo, hi = self.window
        if not 0.0 <= lo < hi <= 1.0:
            raise ParameterError(f"effect window {self.window!r} must satisfy 0 <= lo < hi <= 1")
        if self.only not in ("", "low", "high"):
            raise ParameterError(f"effect regime {self.only!r} must be '', 'low' or 'high'")

    def fraction(self, dose: float) -> float:
        """Fraction of the maximal effect at ``dose``: ``clip((dose - lo)/(hi - lo), 0, 1)``."""
        if self.only and self.only != ("low" if dose <= REGIME_SWITCH else "high"):
            return 0.0
        lo, hi = self.window
        return min(max((dose - lo) / (hi - lo), 0.0), 1.0)

    def apply(self, value: float, dose: float) -> float:
        """The parameter after the treatment (value before: ``value``)."""
        f = self.fraction(dose)
        if self.kind == "scale":
            return value * (1.0 - self.size * f)
        if self.kind == "decade":
            return value * 10.0 ** (-self.size * f)
        return value + self.size * f

    @property
    def direction(self) -> int:
        """+1 when the effect raises the parameter, -1 when it lowers it (for positive values)."""
        if self.kind == "shift":
            return 1 if self.size > 0 else -1
        return -1 if self.size > 0 else 1

    def describe(self) -> str:
        """One-line description, e.g. ``"Qc x (1 - 0.9 f), f over doses [0, 1]"``."""
        lo, hi = self.window
        law = {"scale": f"{self.parameter} x (1 - {self.size:g} f)",
               "decade": f"{self.parameter} x 10^(-{self.size:g} f)",
               "shift": f"{self.parameter} {'+' if self.size >= 0 else '-'} {abs(self.size):g} f"}
        tail = f", {self.only} concentration only" if self.only else ""
        return f"{law[self.kind]}, f rising over doses [{lo:g}, {hi:g}]{tail}"


@dataclass(frozen=True)
class Drug:
    """A drug of Table II: its biological action and its effects on the parameters."""

    name: str
    action: str
    effects: tuple[Effect, ...]
    regimes: bool = False

    def regime(self, dose: float) -> str:
        """``"low"`` or ``"high"`` concentration for drugs that switch regime, else ``""``."""
        if not self.regimes:
            return ""
        return "low" if dose <= REGIME_SWITCH else "high"

    def apply(self, p: Dimensionless, dose: float) -> Dimensionless:
        """Apply all effects at ``dose`` (validated by :class:`Treatment`)."""
        changes: dict[str, float] = {}
        for effect in self.effects:
            current = changes.get(effect.parameter, getattr(p, effect.parameter))
            changes[effect.parameter] = effect.apply(current, dose)
        return p.replace(**changes)


def _drugs() -> dict[str, Drug]:
    low, high = (0.0, REGIME_SWITCH), (REGIME_SWITCH, 1.0)
    table = [
        Drug("blebbistatin", "inhibits myosin II contractility", (Effect("Qc", "scale", 0.9),)),
        Drug("BDM", "inhibits myosin II contractility", (Effect("Qc", "scale", 0.9),)),
        Drug("cytochalasin", "inhibits actin polymerisation (high: destroys the F-actin mesh)",
             (Effect("vp", "scale", 0.5, low), Effect("Qc", "scale", 0.9, high)), regimes=True),
        Drug("latrunculin", "destroys the actin meshwork",
             (Effect("vp", "scale", 0.5), Effect("Qc", "scale", 0.9))),
        Drug("nocodazole", "depolymerises microtubules", (Effect("Qmu", "shift", 0.05),)),
        Drug("epothilone B", "polymerises microtubules", (Effect("Qmu", "shift", -0.05),)),
        Drug("taxol", "stabilises microtubules (low: lowers k_d of microtubules)",
             (Effect("Qmu", "shift", -0.03, low, only="low"), Effect("eps", "decade", 2.0, high)),
             regimes=True),
        Drug("trypsin", "detaches the neurite from the substrate", (Effect("a", "scale", 0.9),)),
    ]
    return {d.name: d for d in table}


#: Registry of the drugs of Table II, by name.
DRUGS: dict[str, Drug] = _drugs()


def drug_names() -> list[str]:
    """Sorted names of the registered drugs (case-insensitive order)."""
    return sorted(DRUGS, key=str.lower)


def _lookup(name: str) -> str:
    if not isinstance(name, str):
        raise ParameterError(f"drug name must be a string, got {name!r}")
    if name in DRUGS:
        return name
    folded = {k.lower(): k for k in DRUGS}
    key = name.strip().lower().replace("_", " ").replace("-", " ")
    if key in folded:
        return folded[key]
    if key == "epothilone":
        return "epothilone B"
    raise ParameterError(f"unknown drug {name!r}; valid drugs are {drug_names()}")


@dataclass(frozen=True)
class Treatment:
    """One drug at one dose.

    Parameters
    ----------
    drug : str
        A name of :data:`DRUGS` (case-insensitive; ``"epothilone"`` means epothilone B).
    dose : float
        Fraction of the drug's maximal effect, in ``[0, 1]``.
    """

    drug: str
    dose: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "drug", _lookup(self.drug))
        dose = check_finite("dose", self.dose)
        if not 0.0 <= dose <= 1.0:
            raise ParameterError(
                f"dose of {self.drug!r} given an invalid value: {self.dose!r}; allowed range is "
                "[0, 1] (fraction of the maximal effect)"
            )
        object.__setattr__(self, "dose", dose)

    @property
    def regime(self) -> str:
        """``"low"``/``"high"`` for concentration-dependent drugs, else ``""``."""
        return DRUGS[self.drug].regime(self.dose)

    def apply(self, p: Dimensionless) -> Dimensionless:
        """The parameters after this treatment."""
        return DRUGS[self.drug].apply(p, self.dose)

    def label(self) -> str:
        """Short label such as ``"cytochalasin 0.8 (high)"``."""
        tail = f" ({self.regime})" if self.regime else ""
        return f"{self.drug} {self.dose:g}{tail}"


def apply_treatments(
    p: Dimensionless, treatments: Iterable[Treatment | tuple[str, float]]
) -> Dimensionless:
    """Apply treatments in sequence (each acts on the parameters left by the previous one).

    Tuples ``(drug, dose)`` are accepted and validated as :class:`Treatment`.  All treatments
    are validated before any is applied.
    """
    if isinstance(treatments, Treatment):
        treatments = [treatments]
    items = [t if isinstance(t, Treatment) else Treatment(*t) for t in treatments]
    for t in items:
        p = t.apply(p)
    return p


def treat(p: Dimensionless, drug: str, dose: float) -> Dimensionless:
    """Apply one drug at one dose: ``treat(p, "blebbistatin", 0.5)``."""
    return Treatment(drug, dose).apply(p)


def describe_drug(name: str) -> str:
    """Multi-line description of a drug's action and effects."""
    d = DRUGS[_lookup(name)]
    lines = [f"{d.name}: {d.action}"]
    lines += [f"  {e.describe()}" for e in d.effects]
    if d.regimes:
        lines.append(f"  low concentration: dose <= {REGIME_SWITCH:g}; high: dose > "
                     f"{REGIME_SWITCH:g}")
    return "\n".join(lines)

