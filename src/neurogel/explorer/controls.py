"""The explorer's controls: Table I parameters with units and ranges, the load, the doses.

Each control is described by a :class:`ControlSpec` that the page turns into a widget and the
model layer reads back.  Values are *displayed* in a convenient unit (``kPa s``, ``nm/s``,
``um`` ...) and converted to the SI unit of :data:`neurogel.physical.TABLE_I` by
:meth:`ControlSpec.to_si`.

The slider ranges are the measured ranges of Table I.  Where Table I gives a single value
(``eta``, ``v_p``, ``w``, ``diameter``) the slider spans half to twice that value, and the
microtubule stall stress ``sigma_mu`` (not measured, Sec. IV.B) spans +-90 Pa, the pushing
stress quoted there.  The sliders are soft bounds: a value typed outside them is passed to
the library, which either accepts it (with a warning when it leaves Table I) or rejects it
with a message naming the parameter and its allowed range.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..physical import TABLE_I
from ..treatments import DRUGS

__all__ = [
    "ControlSpec",
    "PHYSICAL_CONTROLS",
    "FORCE_CONTROL",
    "DOSE_CONTROLS",
    "LOAD_MODES",
    "GROWTH_CONE",
    "TIP_FORCE",
    "default_physical",
]

#: The two ways of loading the tip: the growth cone (Sec. IV.A) or an applied force (towing).
GROWTH_CONE = "growth cone"
TIP_FORCE = "tip force"
LOAD_MODES = (GROWTH_CONE, TIP_FORCE)


@dataclass(frozen=True)
class ControlSpec:
    """One numeric control.

    Parameters
    ----------
    name : str
        Key of the value (a field of :class:`~neurogel.physical.PhysicalParameters`, ``force``
        or a drug name).
    label : str
        Text shown next to the widget, with the unit.
    factor : float
        SI value per displayed unit (``1e3`` for kPa s shown for Pa s).
    start, end, value, step : float
        Slider range, default and step, in the displayed unit.
    note : str
        Where the range comes from.
    """

    name: str
    label: str
    factor: float
    start: float
    end: float
    value: float
    step: float
    note: str = "Table I range"

    def to_si(self, shown: float) -> float:
        """SI magnitude (unit of Table I) of a displayed value (to 15 significant digits, so
        that the typical values come back exactly)."""
        return float(f"{float(shown) * self.factor:.15g}")

    def from_si(self, si: float) -> float:
        """Displayed value of an SI magnitude."""
        return float(si) / self.factor


def _table(name: str, symbol: str, unit: str, factor: float, step: float) -> ControlSpec:
    e = TABLE_I[name]
    lo, hi, note = e.low, e.high, "Table I range"
    if lo == hi:
        lo, hi, note = e.typical / 2.0, e.typical * 2.0, "Table I gives one value; x1/2 to x2"
    shown = [float(f"{v / factor:.12g}") for v in (lo, hi, e.typical)]
    return ControlSpec(name, f"{symbol} {e.description} [{unit}]", factor, *shown, step, note)


#: Controls of the physical parameters of Table I, in the order shown.
PHYSICAL_CONTROLS: tuple[ControlSpec, ...] = (
    _table("eta", "η", "kPa·s", 1e3, 0.01),
    _table("E", "E", "Pa", 1.0, 1.0),
    _table("E_tau", "Eτ", "MPa·s", 1e6, 0.01),
    _table("zeta_c", "ζc", "10¹⁴ Pa·s/m²", 1e14, 0.01),
    _table("zeta_mu", "ζμ", "10¹⁵ Pa·s/m²", 1e15, 0.01),
    _table("chi_cbar", "χc̄", "Pa", 1.0, 0.5),
    _table("v_p", "vp", "nm/s", 1e-9, 0.1),
    _table("L", "L", "µm", 1e-6, 0.1),
    _table("w", "w", "1", 1.0, 0.001),
    ControlSpec("sigma_mu", "σμ microtubule stall stress (Qμ E) [Pa]", 1.0, -90.0, 90.0,
                TABLE_I["sigma_mu"].typical, 0.1, "not measured; ±90 Pa (Sec. IV.B)"),
    _table("diameter", "d", "µm", 1e-6, 0.01),
)

#: The towing force applied at the tip when the load mode is :data:`TIP_FORCE`, in pN.
FORCE_CONTROL = ControlSpec("force", "F applied tip force [pN]", 1.0, -20.0, 40.0, 10.0, 0.1,
                            "towing forces of the order of the stall forces")

#: One dose control per drug of :data:`neurogel.treatments.DRUGS`, doses in [0, 1].
DOSE_CONTROLS: tuple[ControlSpec, ...] = tuple(
    ControlSpec(name, f"{name} dose [fraction of maximal effect]", 1.0, 0.0, 1.0, 0.0, 0.01,
                drug.action)
    for name, drug in DRUGS.items()
)


def default_physical() -> dict[str, float]:
    """SI magnitudes of the default controls (the typical values of Table I)."""
    return {c.name: c.to_si(c.value) for c in PHYSICAL_CONTROLS}
