"""Physical parameters of Table I with units, and their map to the dimensionless groups.

The scalings are those of Eq. non_dim: stresses by ``E``, lengths by ``sqrt(eta/zeta_mu)``,
times by ``eta/E``, densities by ``rho_bar``; velocities therefore by ``E/sqrt(eta zeta_mu)``.
The groups follow as ``a = zeta_c/zeta_mu``, ``eps = eta/(E tau)``, ``Qc = chi c_bar / E``,
``Qmu = sigma_mu / E`` (the microtubule stall stress), ``vp = v_p sqrt(eta zeta_mu)/E`` and
``gc_length_ratio = L / (2 l_c)`` with ``l_c = sqrt(eta/zeta_c)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any

import pint

from .parameters import Dimensionless, ParameterError, _read_mapping, _write_mapping, check_names
from .table_i import TABLE_I, TableEntry, dimensionless_groups
from .units import Quantity, ureg

__all__ = ["PhysicalParameters", "Scales", "TABLE_I", "TableEntry", "PAPER_PHYSICAL"]


_POSITIVE = {"eta", "E", "E_tau", "zeta_c", "zeta_mu", "L", "diameter"}
_NON_NEGATIVE = {"chi_cbar", "v_p"}


def _as_quantity(name: str, value: Any) -> pint.Quantity:
    unit = TABLE_I[name].unit
    if isinstance(value, str):
        try:
            value = Quantity(value)
        except (pint.errors.PintError, ValueError, TypeError) as exc:
            raise ParameterError(f"parameter {name!r}: cannot read {value!r} ({exc})") from None
    if isinstance(value, pint.Quantity):
        try:
            q = value.to(unit)
        except pint.errors.DimensionalityError:
            raise ParameterError(
                f"parameter {name!r} given {value} with wrong units; expected units of {unit}"
            ) from None
    else:
        if isinstance(value, bool):
            raise ParameterError(f"parameter {name!r} must be a number, got {value!r}")
        try:
            q = Quantity(float(value), unit)
        except (TypeError, ValueError):
            raise ParameterError(f"parameter {name!r} must be a number, got {value!r}") from None
    m = float(q.magnitude)
    if not math.isfinite(m):
        raise ParameterError(f"parameter {name!r} must be finite, got {value!r}")
    if name in _POSITIVE and m <= 0:
        raise ParameterError(f"parameter {name!r} must be > 0 {unit}, got {q}")
    if name in _NON_NEGATIVE and m < 0:
        raise ParameterError(f"parameter {name!r} must be >= 0 {unit}, got {q}")
    if name == "w" and not 0.0 < m < 1.0:
        raise ParameterError(
            f"parameter 'w' given an invalid value: {m!r}; allowed range is (0, 1)")
    return q


@dataclass(frozen=True)
class PhysicalParameters:
    """Dimensional parameters of the neurite (Table I), as pint quantities.

    Plain numbers are read in the unit of Table I (SI); quantities or strings such as
    ``"300 Pa"`` are converted, and a wrong dimensionality raises :class:`ParameterError`.

    Examples
    --------
    >>> p = PhysicalParameters()
    >>> round(p.to_dimensionless().a, 12), round(p.to_dimensionless().eps, 12)
    (0.1, 0.001)
    >>> try:
    ...     PhysicalParameters(E="3 m")
    ... except ParameterError as exc:
    ...     print(exc)
    parameter 'E' given 3 m with wrong units; expected units of Pa
    """

    eta: Any = TABLE_I["eta"].typical
    E: Any = TABLE_I["E"].typical
    E_tau: Any = TABLE_I["E_tau"].typical
    zeta_c: Any = TABLE_I["zeta_c"].typical
    zeta_mu: Any = TABLE_I["zeta_mu"].typical
    chi_cbar: Any = TABLE_I["chi_cbar"].typical
    v_p: Any = TABLE_I["v_p"].typical
    L: Any = TABLE_I["L"].typical
    w: Any = TABLE_I["w"].typical
    Q: Any = TABLE_I["Q"].typical
    sigma_mu: Any = TABLE_I["sigma_mu"].typical
    diameter: Any = TABLE_I["diameter"].typical

    def __post_init__(self) -> None:
        for f in fields(self):
            object.__setattr__(self, f.name, _as_quantity(f.name, getattr(self, f.name)))

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """Names of the parameters, in declaration order."""
        return tuple(f.name for f in fields(cls))

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PhysicalParameters:
        """Build from a mapping of names to numbers (Table I units), strings or quantities."""
        check_names(data, cls.names(), "physical parameter")
        return cls(**data)

    @classmethod
    def from_file(cls, path: str | Path) -> PhysicalParameters:
        """Read a TOML/JSON file with a ``[physical]`` table (values as numbers or strings)."""
        data = _read_mapping(Path(path))
        return cls.from_dict(data.get("physical", data))

    def to_dict(self) -> dict[str, str]:
        """Mapping of names to strings with units, e.g. ``{"E": "300.0 Pa", ...}``."""
        return {f.name: f"{getattr(self, f.name).magnitude!r} {TABLE_I[f.name].unit}"
                for f in fields(self)}

    def to_file(self, path: str | Path) -> None:
        """Write a TOML or JSON file with a ``[physical]`` table."""
        _write_mapping(Path(path), {"physical": self.to_dict()})

    def replace(self, **changes: Any) -> PhysicalParameters:
        """Return a validated copy with some parameters changed."""
        check_names(changes, self.names(), "physical parameter")
        return replace(self, **changes)

    def outside_table_range(self) -> dict[str, str]:
        """Parameters outside the measured ranges of Table I, with a message each."""
        out = {}
        for name, entry in TABLE_I.items():
            m = getattr(self, name).magnitude
            if not entry.low <= m <= entry.high:
                out[name] = (f"{m:g} {entry.unit} outside Table I range "
                             f"[{entry.low:g}, {entry.high:g}]")
        return out

    @property
    def scales(self) -> Scales:
        """Characteristic scales of Eq. non_dim."""
        return Scales(self.eta, self.E, self.zeta_mu, self.zeta_c, self.diameter)

    def to_dimensionless(self) -> Dimensionless:
        """Map to the groups (w, a, eps, Q, Qc, Qmu, vp, L/(2 l_c)) of Eq. non_dim.

        The magnitudes in the units of :data:`TABLE_I` go through
        :func:`neurogel.table_i.dimensionless_groups`, the same map that gives the defaults of
        :class:`~neurogel.parameters.Dimensionless`: Table I values give exactly those.
        """
        si = {name: float(getattr(self, name).to(TABLE_I[name].unit).magnitude)
              for name in self.names()}
        return Dimensionless(**dimensionless_groups(si))

    @classmethod
    def from_dimensionless(
        cls, groups: Dimensionless, base: PhysicalParameters | None = None
    ) -> PhysicalParameters:
        """Invert :meth:`to_dimensionless`, keeping eta, E, zeta_mu and diameter of ``base``."""
        base = base or cls()
        s = base.scales
        zeta_c = groups.a * base.zeta_mu
        l_c = (base.eta / zeta_c) ** 0.5
        L = 2 * groups.gc_length_ratio * l_c if math.isfinite(groups.gc_length_ratio) else base.L
        return cls(
            eta=base.eta,
            E=base.E,
            E_tau=base.eta / groups.eps,
            zeta_c=zeta_c,
            zeta_mu=base.zeta_mu,
            chi_cbar=groups.Qc * base.E,
            v_p=groups.vp * s.velocity,
            L=L,
            w=groups.w,
            Q=groups.Q * base.E,
            sigma_mu=groups.Qmu * base.E,
            diameter=base.diameter,
        )


@dataclass(frozen=True)
class Scales:
    """Characteristic scales of Eq. non_dim, with conversions of results to physical units.

    Examples
    --------
    >>> s = PhysicalParameters().scales
    >>> round(s.velocity.to("um/h").magnitude, 1)
    483.0
    >>> round(s.force(0.03).to("pN").magnitude, 2)
    7.07
    """

    eta: pint.Quantity
    E: pint.Quantity
    zeta_mu: pint.Quantity
    zeta_c: pint.Quantity
    diameter: pint.Quantity

    @property
    def length(self) -> pint.Quantity:
        """sqrt(eta / zeta_mu), in um."""
        return ((self.eta / self.zeta_mu) ** 0.5).to("um")

    @property
    def hydrodynamic_length(self) -> pint.Quantity:
        """l_c = sqrt(eta / zeta_c), in um."""
        return ((self.eta / self.zeta_c) ** 0.5).to("um")

    @property
    def time(self) -> pint.Quantity:
        """eta / E, in s."""
        return (self.eta / self.E).to("s")

    @property
    def velocity(self) -> pint.Quantity:
        """E / sqrt(eta zeta_mu), in um/h."""
        return (self.E / (self.eta * self.zeta_mu) ** 0.5).to("um/h")

    @property
    def stress(self) -> pint.Quantity:
        """E, in Pa."""
        return self.E.to("Pa")

    @property
    def area(self) -> pint.Quantity:
        """Cross-section pi d^2 / 4 that turns a tip stress into a force."""
        return (math.pi * self.diameter**2 / 4).to("um**2")

    def force(self, load: float) -> pint.Quantity:
        """Tip force in pN of a dimensionless load ``load`` (stress ``load E`` times area)."""
        return (load * self.E * self.area).to("pN")

    def load_from_force(self, force: pint.Quantity | float) -> float:
        """Dimensionless load of a tip force (a quantity, or a number read in pN)."""
        if not isinstance(force, pint.Quantity):
            force = Quantity(float(force), "pN")
        try:
            return float((force / (self.E * self.area)).to("dimensionless").magnitude)
        except pint.errors.DimensionalityError:
            raise ParameterError(
                f"force given {force} with wrong units; expected a force") from None

    def to_physical(self, kind: str, value: float) -> pint.Quantity:
        """Convert a dimensionless ``value`` of ``kind`` (length/time/velocity/stress/force)."""
        if kind == "force":
            return self.force(value)
        try:
            scale = {"length": self.length, "time": self.time, "velocity": self.velocity,
                     "stress": self.stress}[kind]
        except KeyError:
            raise ParameterError(
                f"unknown kind {kind!r}; valid kinds are length, time, velocity, stress, force"
            ) from None
        return value * scale


#: Physical defaults of Table I; ``PAPER_PHYSICAL.to_dimensionless()`` is
#: :data:`neurogel.parameters.PAPER_DEFAULTS` (a=0.1, eps=1e-3, Qc=0.3, Qmu=0.03, vp=0.149,
#: w=0.1, L/(2 l_c)=5.30).
PAPER_PHYSICAL = PhysicalParameters()

__all__ += ["ureg"]
