"""Table I of the paper and the map of Eq. non_dim from its physical values to the groups.

This module is the one owner of the package's default parameters: the dimensionless
defaults of :class:`neurogel.parameters.Dimensionless` are :func:`dimensionless_groups` of the
typical values below, and :class:`neurogel.physical.PhysicalParameters` takes the same
values with units.  A user who gives the Table I values therefore gets exactly what a user
who gives nothing gets.

Table I arithmetic gives ``vp = v_p sqrt(eta zeta_mu) / E = 0.149`` and a finite growth cone,
``L / (2 l_c) = 5.30``; the paper's text rounds the first to 0.14 and drops the second
(``tanh -> 1``).  That rounded point is kept, under its own name, as
:data:`neurogel.parameters.PAPER_TEXT` (docs/errata.md).

:func:`si_from_groups` is its inverse: a physical set with given groups, the viscosity
``eta``, the stiffness ``E``, the friction ``zeta_mu`` and the diameter taken from a base set
(Table I's by default).  The drugs of Table II go through both (:mod:`neurogel.treatments`).

The map is plain arithmetic on SI magnitudes (floats or numpy arrays alike) so that the
dimensionless layer needs no unit library; :mod:`neurogel.physical` converts quantities to
the units of the table and calls it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

__all__ = ["PLAUSIBLE", "SENSIBLE", "TABLE_I", "TableEntry", "dimensionless_groups",
           "si_from_groups", "depends_on", "table_i_typical"]


@dataclass(frozen=True)
class TableEntry:
    """One row of Table I: the typical value, the measured range and the (SI) unit."""

    symbol: str
    description: str
    unit: str
    typical: float
    low: float
    high: float


#: Table I of the paper.  zeta_c = 5e14 Pa s m^-2 reproduces the printed hydrodynamic length
#: l_c ~ 1.5 um and characteristic length 4.4e-1 um; E = 300 Pa the characteristic stress.
TABLE_I: dict[str, TableEntry] = {
    "eta": TableEntry("eta", "F-actin viscosity", "Pa*s", 1e3, 1e3, 1e3),
    "E": TableEntry("E", "elasticity of microtubules", "Pa", 300.0, 200.0, 400.0),
    "E_tau": TableEntry("E tau", "microtubule viscosity", "Pa*s", 1e6, 1e6, 5e6),
    "zeta_c": TableEntry("zeta_c", "cortex/substrate friction", "Pa*s/m**2", 5e14, 1e14, 1e15),
    "zeta_mu": TableEntry(
        "zeta_mu", "cortex/microtubule friction (10 zeta_c)", "Pa*s/m**2", 5e15, 1e15, 1e16
    ),
    "chi_cbar": TableEntry("chi c_bar", "contractility", "Pa", 90.0, 10.0, 100.0),
    "v_p": TableEntry("v_p", "F-actin polymerisation velocity", "m/s", 2e-8, 2e-8, 2e-8),
    "L": TableEntry("L", "growth-cone length", "m", 1.5e-5, 1e-5, 2e-5),
    "w": TableEntry("w", "cortex to axon width", "dimensionless", 0.1, 0.1, 0.1),
    "Q": TableEntry("Q", "applied tip stress", "Pa", 0.0, -math.inf, math.inf),
    "sigma_mu": TableEntry(
        "sigma_mu", "microtubule stall stress (Qmu E)", "Pa", 9.0, -math.inf, math.inf
    ),
    "diameter": TableEntry("d", "neurite diameter (for forces)", "m", 1e-6, 1e-6, 1e-6),
}


def _decades(name: str, n: int) -> tuple[float, float]:
    """Table I's measured range of ``name`` widened by ``n`` decades on either side (a
    non-negative parameter keeps 0 as its low end)."""
    entry = TABLE_I[name]
    low = 0.0 if name in ("chi_cbar", "v_p") else float(f"{entry.low / 10.0**n:.12g}")
    return low, float(f"{entry.high * 10.0**n:.12g}")


#: Tip force (pN, not a Table I entry): towing experiments pull with up to a few nN.
_FORCE_PLAUSIBLE_PN = 1e4
#: Tip force (pN) beyond physical sense: 0.1 mN would lift ten grams.
_FORCE_SENSIBLE_PN = 1e8
#: Stresses of Table I with no measured range (the tip stress Q, the stall stress
#: sigma_mu): ten times the stiffest E is plausible, a million times is not sensible.
_STRESS = TABLE_I["E"].high

#: Plausible range of each parameter, in the units of :data:`TABLE_I` (force in pN): Table
#: I's measured range widened by one decade on either side.  A value given outside it is
#: used, with a :class:`~neurogel.parameters.PlausibilityWarning`.
PLAUSIBLE: dict[str, tuple[float, float]] = {
    **{name: _decades(name, 1) for name in
       ("eta", "E", "E_tau", "zeta_c", "zeta_mu", "chi_cbar", "v_p", "L", "diameter")},
    "w": (0.0, 1.0),
    "Q": (-10.0 * _STRESS, 10.0 * _STRESS),
    "sigma_mu": (-10.0 * _STRESS, 10.0 * _STRESS),
    "force": (-_FORCE_PLAUSIBLE_PN, _FORCE_PLAUSIBLE_PN),
}

#: Range of physical sense of each parameter (same units): six decades beyond Table I's
#: range (the viscosity of water, 1e-3 Pa s, is the low end of eta), lengths at most a
#: metre.  A value given outside it is refused (``E = 1e-300 Pa``, ``L = 1 parsec``).
SENSIBLE: dict[str, tuple[float, float]] = {
    **{name: _decades(name, 6) for name in
       ("eta", "E", "E_tau", "zeta_c", "zeta_mu", "chi_cbar", "v_p")},
    "L": (_decades("L", 6)[0], 1.0),
    "diameter": (_decades("diameter", 6)[0], 1.0),
    "w": (0.0, 1.0),
    "Q": (-1e6 * _STRESS, 1e6 * _STRESS),
    "sigma_mu": (-1e6 * _STRESS, 1e6 * _STRESS),
    "force": (-_FORCE_SENSIBLE_PN, _FORCE_SENSIBLE_PN),
}


def table_i_typical() -> dict[str, float]:
    """The typical values of Table I, by name, in the units of the table (SI)."""
    return {name: entry.typical for name, entry in TABLE_I.items()}


def dimensionless_groups(si: dict[str, Any]) -> dict[str, Any]:
    """The groups of Eq. non_dim from physical values in SI units (floats or arrays).

    Stresses are scaled by ``E``, lengths by ``sqrt(eta/zeta_mu)`` and velocities by
    ``E/sqrt(eta zeta_mu)``; the growth cone's ``L`` by twice the hydrodynamic length
    ``l_c = sqrt(eta/zeta_c)``.

    Parameters
    ----------
    si : dict
        ``eta, E, E_tau, zeta_c, zeta_mu, chi_cbar, v_p, L, w, Q, sigma_mu`` in the units of
        :data:`TABLE_I` (further keys are ignored).

    Returns
    -------
    dict
        ``w, a, eps, Q, Qc, Qmu, vp, gc_length_ratio``.

    Examples
    --------
    >>> g = dimensionless_groups(table_i_typical())
    >>> g["a"], g["eps"], g["Qc"], g["Qmu"]
    (0.1, 0.001, 0.3, 0.03)
    >>> round(g["vp"], 4), round(g["gc_length_ratio"], 3)
    (0.1491, 5.303)
    """
    E, eta, zeta_c, zeta_mu = si["E"], si["eta"], si["zeta_c"], si["zeta_mu"]
    return {
        "w": si["w"],
        "a": zeta_c / zeta_mu,
        "eps": eta / si["E_tau"],
        "Q": si["Q"] / E,
        "Qc": si["chi_cbar"] / E,
        "Qmu": si["sigma_mu"] / E,
        "vp": si["v_p"] * (eta * zeta_mu) ** 0.5 / E,
        "gc_length_ratio": si["L"] / (2.0 * (eta / zeta_c) ** 0.5),
    }



def si_from_groups(groups: dict[str, Any], base: dict[str, Any] | None = None
                   ) -> dict[str, Any]:
    """A physical set (SI magnitudes) whose :func:`dimensionless_groups` are ``groups``.

    The inverse of Eq. non_dim with ``eta``, ``E``, ``zeta_mu`` and ``diameter`` taken from
    ``base`` (Table I's typical values by default): ``zeta_c = a zeta_mu``,
    ``E_tau = eta/eps``, ``chi_cbar = Qc E``, ``sigma_mu = Qmu E``, ``Q_Pa = Q E``,
    ``v_p = vp E/sqrt(eta zeta_mu)`` and ``L = 2 gc_length_ratio sqrt(eta/zeta_c)`` (``inf``
    for the limit ``L >> 2 l_c``, ``gc_length_ratio = inf``).

    Parameters
    ----------
    groups : dict
        ``w, a, eps, Q, Qc, Qmu, vp, gc_length_ratio``.
    base : dict, optional
        SI magnitudes holding at least ``eta, E, zeta_mu, diameter``.

    Examples
    --------
    >>> g = dimensionless_groups(table_i_typical())
    >>> si = si_from_groups(g)
    >>> round(si["zeta_c"], 3), round(si["L"] * 1e6, 12)
    (500000000000000.0, 15.0)
    >>> si_from_groups({**g, "gc_length_ratio": math.inf})["L"]
    inf
    """
    b = base if base is not None else table_i_typical()
    eta, E, zeta_mu = b["eta"], b["E"], b["zeta_mu"]
    zeta_c = groups["a"] * zeta_mu
    return {
        "eta": eta, "E": E, "E_tau": eta / groups["eps"], "zeta_c": zeta_c,
        "zeta_mu": zeta_mu, "chi_cbar": groups["Qc"] * E,
        "v_p": groups["vp"] * E / math.sqrt(eta * zeta_mu),
        "L": 2.0 * groups["gc_length_ratio"] * math.sqrt(eta / zeta_c), "w": groups["w"],
        "Q": groups["Q"] * E, "sigma_mu": groups["Qmu"] * E, "diameter": b["diameter"],
    }


def depends_on(parameter: str) -> tuple[str, ...]:
    """The groups of :func:`dimensionless_groups` that change with the physical ``parameter``,
    found by the map itself: at the typical values plus one (so that none is zero), the
    groups that move when ``parameter`` doubles.

    Examples
    --------
    >>> depends_on("zeta_c"), depends_on("E")
    (('a', 'gc_length_ratio'), ('Q', 'Qc', 'Qmu', 'vp'))
    """
    if parameter not in TABLE_I:
        raise KeyError(f"unknown physical parameter {parameter!r}; valid names are "
                       f"{list(TABLE_I)}")
    si = {k: v + 1.0 for k, v in table_i_typical().items()}
    before = dimensionless_groups(si)
    after = dimensionless_groups({**si, parameter: 2.0 * si[parameter]})
    return tuple(k for k in before if after[k] != before[k])
