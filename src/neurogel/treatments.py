"""Drug treatments of Table II as named, composable transforms of the physical parameters.

Each drug of Table II acts on the *physical* parameters of Table I (a contractility, a
polymerisation velocity, a friction, ...); every dimensionless group then follows through the
one map of Eq. (15), :func:`neurogel.table_i.dimensionless_groups`, so that a drug moves all
the groups that depend on what it changes.  Trypsin, which lowers the adhesion ``zeta_c``,
lowers ``a = zeta_c/zeta_mu`` and, with it, ``L/(2 l_c) = (L/2) sqrt(zeta_c/eta)``, the
growth-cone length in hydrodynamic lengths ``l_c = sqrt(eta/zeta_c)``.

A drug acts on a :class:`~neurogel.physical.PhysicalParameters` set directly.  On
:class:`~neurogel.parameters.Dimensionless` groups it acts on the physical set those groups
stand for, :func:`neurogel.table_i.si_from_groups` (eta, E, zeta_mu and the diameter of Table
I, the other parameters from the groups), and maps the treated set back by Eq. (15).  The
treated groups do not depend on that choice of eta, E and zeta_mu: every effect multiplies a
parameter or shifts a stress by a multiple of the stress scale ``E``.  The groups that none of
the changed parameters enters keep their values exactly.

A *dose* is a number in ``[0, 1]``: the fraction of the drug's maximal effect that is applied
(0: untreated, 1: the maximal effect documented below).  Every effect acts on a window
``[lo, hi]`` of doses and grows linearly with the dose inside it:
``f = clip((dose - lo)/(hi - lo), 0, 1)``.  Three kinds of change exist:

``scale``  ``value * (1 - size f)``            (a fractional reduction, ``0 < size < 1``);
``decade`` ``value * 10**(size f)``            (a change by ``size`` decades, signed);
``shift``  ``value + size E f``                (a stress shifted by ``size`` stress scales).

Between no drug and its full effect a fractional reduction is interpolated *linearly* (the
dose is the fraction of the targeted activity that is inhibited: half the dose, half the
myosin, actin polymerisation or adhesion lost), a change over decades *geometrically* (the
microtubule viscosity ``E tau`` spans two decades, so equal dose steps are equal factors) and
a stress shift linearly.  The microtubule stall stress ``sigma_mu = E Q_mu`` with
``Q_mu = -log(rho_bar/rho_0)`` (Sec. II.D): a drug that changes the microtubules'
depolymerisation rate ``k_d`` shifts the logarithm of the density ratio, hence ``sigma_mu`` by
a multiple of ``E``.

Maximal effects (dose = 1), and the groups that follow (Eq. (15))
-----------------------------------------------------------------
=============  ==================================  ==================================
drug           Table II                            maximal effect (groups moved)
=============  ==================================  ==================================
blebbistatin   inhibits myosin II: Qc down         chi_cbar x 0.1 (Qc)
BDM            inhibits myosin II: Qc down         chi_cbar x 0.1 (Qc)
cytochalasin   low: vp down; high: also Qc down    v_p x 0.5 over doses [0, 0.5] (vp);
                                                   chi_cbar x 0.1 over [0.5, 1] (Qc)
latrunculin    destroys the actin meshwork         v_p x 0.5, chi_cbar x 0.1 (vp, Qc)
nocodazole     depolymerises microtubules          sigma_mu + 0.05 E (Qmu + 0.05)
epothilone B   polymerises microtubules            sigma_mu - 0.05 E (Qmu - 0.05)
taxol          low: Qmu down; high: eps down       sigma_mu - 0.03 E over [0, 0.5], low
                                                   only (Qmu); E_tau x 100 over [0.5, 1]
                                                   (eps / 100)
trypsin        detaches the neurite: a down        zeta_c x 0.1 (a x 0.1, L/(2 l_c) x
                                                   sqrt(0.1))
=============  ==================================  ==================================

The two concentration-dependent drugs switch regime at ``dose = 0.5``
(:data:`REGIME_SWITCH`): a dose at or below it is the *low* concentration of the paper, a dose
above it the *high* one.  Cytochalasin at high concentration keeps its (saturated) v_p effect
and adds the loss of contractility; taxol at high concentration blocks the microtubule
dynamics (``eps = eta/(E tau)`` down by up to two decades, the turnover time ``tau`` up)
*instead of* lowering Qmu (the paper: the low concentration "primarily lowers Q_mu", the high
one is "a decrease of eps").

The stress shifts are of the order of the paper's ``Qmu = 0.03``; the fractional changes are
strong inhibitions (low cytochalasin halves ``v_p``, far enough to reach the collapse of the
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
>>> q = treat(Dimensionless(), "trypsin", 1.0)
>>> round(q.a, 12), round(q.gc_length_ratio / Dimensionless().gc_length_ratio, 12)
(0.01, 0.316227766017)
>>> try:
...     Treatment("aspirin", 0.5)
... except ParameterError as exc:
...     print(str(exc)[:52])
unknown drug 'aspirin'; valid drugs are ['BDM', 'ble
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import TypeVar

from .parameters import Dimensionless, ParameterError, check_finite
from .physical import PhysicalParameters
from .table_i import TABLE_I, depends_on, dimensionless_groups, si_from_groups

__all__ = [
    "Effect",
    "Drug",
    "DRUGS",
    "REGIME_SWITCH",
    "TARGETS",
    "TREATED_GROUPS",
    "Treatment",
    "apply_treatments",
    "treat",
    "scaled",
    "through_physical",
    "drug_names",
    "describe_drug",
]

#: Dose separating the low and the high concentration of cytochalasin and taxol.
REGIME_SWITCH = 0.5

_KINDS = ("scale", "decade", "shift")
#: Physical parameters of Table I a drug may act on: the material parameters (not the applied
#: tip stress ``Q``, not the diameter, which enters the forces only).
TARGETS = tuple(name for name in TABLE_I if name not in ("Q", "diameter"))
#: Stresses, the parameters a ``shift`` (in stress scales ``E``) may act on.
_STRESSES = ("chi_cbar", "sigma_mu")

#: A parameter set a drug acts on: groups, or a physical set.
P = TypeVar("P", Dimensionless, PhysicalParameters)


def through_physical(p: P, change: Callable[[dict[str, float]], dict[str, float]]) -> P:
    """``p`` after ``change``, a map of the physical set (SI magnitudes of :data:`TABLE_I`).

    A :class:`PhysicalParameters` set is changed directly.  Groups are changed through the
    physical set they stand for (:func:`neurogel.table_i.si_from_groups`) and mapped back by
    Eq. (15) (:func:`neurogel.table_i.dimensionless_groups`): every group that depends on a
    changed parameter follows; the others keep their values exactly.

    Examples
    --------
    >>> q = through_physical(Dimensionless(), lambda si: {**si, "zeta_c": 4 * si["zeta_c"]})
    >>> round(q.a, 12), round(q.gc_length_ratio / Dimensionless().gc_length_ratio, 12)
    (0.4, 2.0)
    """
    if isinstance(p, PhysicalParameters):
        si = p.si()
        after = change(dict(si))
        return PhysicalParameters.from_si({k: v for k, v in after.items() if v != si[k]},
                                          base=p)
    si = si_from_groups(p.to_dict())
    before, after = dimensionless_groups(si), dimensionless_groups(change(dict(si)))
    return p.replace(**{k: v for k, v in after.items() if v != before[k]})


def scaled(p: P, parameter: str, factor: float) -> P:
    """``p`` with the physical ``parameter`` multiplied by ``factor``, every group following
    (:func:`through_physical`): ``scaled(p, "zeta_c", 0.5)`` is a less adhesive substrate.

    Examples
    --------
    >>> round(scaled(Dimensionless(), "zeta_c", 0.5).a, 12)
    0.05
    """
    if parameter not in TARGETS:
        raise ParameterError(f"parameter {parameter!r} must be one of {TARGETS}")
    factor = check_finite("factor", factor)
    return through_physical(p, lambda si: {**si, parameter: si[parameter] * factor})


@dataclass(frozen=True)
class Effect:
    """Change of one physical parameter by a drug, linear in the dose over a window of doses.

    Parameters
    ----------
    parameter : str
        A physical parameter of Table I (:data:`TARGETS`), e.g. ``chi_cbar`` or ``zeta_c``.
    kind : str
        ``"scale"`` (multiply by ``1 - size f``), ``"decade"`` (multiply by ``10**(size f)``)
        or ``"shift"`` (add ``size E f``; stresses only).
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
        if self.parameter not in TARGETS:
            raise ParameterError(f"effect parameter {self.parameter!r} must be a physical "
                                 f"parameter of Table I, one of {TARGETS}")
        if self.kind not in _KINDS:
            raise ParameterError(f"effect kind {self.kind!r} must be one of {_KINDS}")
        if self.kind == "scale" and not 0.0 < self.size < 1.0:
            raise ParameterError(f"a 'scale' effect needs 0 < size < 1, got {self.size!r}")
        if self.kind == "shift" and self.parameter not in _STRESSES:
            raise ParameterError(f"a 'shift' effect acts on a stress {_STRESSES}, got "
                                 f"{self.parameter!r}")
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

    def apply(self, si: dict[str, float], dose: float) -> float:
        """The parameter after the treatment, from the physical set ``si`` (SI magnitudes)."""
        value, f = si[self.parameter], self.fraction(dose)
        if self.kind == "scale":
            return value * (1.0 - self.size * f)
        if self.kind == "decade":
            return value * 10.0 ** (self.size * f)
        return value + self.size * f * si["E"]

    @property
    def direction(self) -> int:
        """+1 when the effect raises the parameter, -1 when it lowers it (for positive values)."""
        if self.kind == "scale":
            return -1
        return 1 if self.size > 0 else -1

    @property
    def groups(self) -> tuple[str, ...]:
        """The dimensionless groups that follow the parameter (Eq. (15))."""
        return depends_on(self.parameter)

    def describe(self) -> str:
        """One-line description, e.g.
        ``"zeta_c x (1 - 0.9 f), f rising over doses [0, 1]; moves a, gc_length_ratio"``."""
        lo, hi = self.window
        law = {"scale": f"{self.parameter} x (1 - {self.size:g} f)",
               "decade": f"{self.parameter} x 10^({self.size:g} f)",
               "shift": f"{self.parameter} {'+' if self.size >= 0 else '-'} "
                        f"{abs(self.size):g} E f"}
        tail = f", {self.only} concentration only" if self.only else ""
        return (f"{law[self.kind]}, f rising over doses [{lo:g}, {hi:g}]{tail}; moves "
                f"{', '.join(self.groups)}")


@dataclass(frozen=True)
class Drug:
    """A drug of Table II: its biological action and its effects on the physical parameters."""

    name: str
    action: str
    effects: tuple[Effect, ...]
    regimes: bool = False

    def regime(self, dose: float) -> str:
        """``"low"`` or ``"high"`` concentration for drugs that switch regime, else ``""``."""
        if not self.regimes:
            return ""
        return "low" if dose <= REGIME_SWITCH else "high"

    def apply_si(self, si: dict[str, float], dose: float) -> dict[str, float]:
        """The physical set ``si`` (SI magnitudes) after all effects at ``dose``, in order."""
        out = dict(si)
        for effect in self.effects:
            out[effect.parameter] = effect.apply(out, dose)
        return out

    def apply(self, p: P, dose: float) -> P:
        """Apply all effects at ``dose`` (validated by :class:`Treatment`) to the physical set
        of ``p``, every group following (:func:`through_physical`)."""
        return through_physical(p, lambda si: self.apply_si(si, dose))


def _drugs() -> dict[str, Drug]:
    low, high = (0.0, REGIME_SWITCH), (REGIME_SWITCH, 1.0)
    table = [
        Drug("blebbistatin", "inhibits myosin II contractility",
             (Effect("chi_cbar", "scale", 0.9),)),
        Drug("BDM", "inhibits myosin II contractility", (Effect("chi_cbar", "scale", 0.9),)),
        Drug("cytochalasin", "inhibits actin polymerisation (high: destroys the F-actin mesh)",
             (Effect("v_p", "scale", 0.5, low), Effect("chi_cbar", "scale", 0.9, high)),
             regimes=True),
        Drug("latrunculin", "destroys the actin meshwork",
             (Effect("v_p", "scale", 0.5), Effect("chi_cbar", "scale", 0.9))),
        Drug("nocodazole", "depolymerises microtubules", (Effect("sigma_mu", "shift", 0.05),)),
        Drug("epothilone B", "polymerises microtubules",
             (Effect("sigma_mu", "shift", -0.05),)),
        Drug("taxol", "stabilises microtubules (low: lowers k_d of microtubules)",
             (Effect("sigma_mu", "shift", -0.03, low, only="low"),
              Effect("E_tau", "decade", 2.0, high)),
             regimes=True),
        Drug("trypsin", "detaches the neurite from the substrate",
             (Effect("zeta_c", "scale", 0.9),)),
    ]
    return {d.name: d for d in table}


#: Registry of the drugs of Table II, by name.
DRUGS: dict[str, Drug] = _drugs()

#: The groups some drug of :data:`DRUGS` moves, in the order of Eq. (15)'s map.
TREATED_GROUPS: tuple[str, ...] = tuple(
    g for g in Dimensionless.names()
    if any(g in e.groups for d in DRUGS.values() for e in d.effects))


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

    def apply(self, p: P) -> P:
        """The parameters (groups or a physical set) after this treatment."""
        return DRUGS[self.drug].apply(p, self.dose)

    def label(self) -> str:
        """Short label such as ``"cytochalasin 0.8 (high)"``."""
        tail = f" ({self.regime})" if self.regime else ""
        return f"{self.drug} {self.dose:g}{tail}"


def apply_treatments(p: P, treatments: Iterable[Treatment | tuple[str, float]]) -> P:
    """Apply treatments in sequence (each acts on the parameters left by the previous one) to
    groups or to a physical set; the result is of the kind of ``p``.

    Tuples ``(drug, dose)`` are accepted and validated as :class:`Treatment`.  All treatments
    are validated before any is applied.
    """
    if isinstance(treatments, Treatment):
        treatments = [treatments]
    items = [t if isinstance(t, Treatment) else Treatment(*t) for t in treatments]
    for t in items:
        p = t.apply(p)
    return p


def treat(p: P, drug: str, dose: float) -> P:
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

