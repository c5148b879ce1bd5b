"""Dimensionless groups of the motor equation (Eq. mot_bal) and their physical origin.

With the scalings of Eq. non_dim (lengths by ``sqrt(eta/zeta_mu)``, times by ``eta/E``,
stresses by ``E``, velocities by ``E/sqrt(eta zeta_mu)``) and motor concentrations by
``c_bar``, Eq. mot_bal becomes

    c_t + (c v)' - D c'' = (1 - c) / tau_c,        c'(0) = 0,  c(l) = c_tip,

with three new groups:

``D``      ``D_phys zeta_mu / E``: the motor diffusivity over the poroelastic diffusivity
           ``E / zeta_mu`` of the microtubule network (the inverse of a Peclet number built
           on the cortical flow ``E / sqrt(eta zeta_mu)`` and the length
           ``sqrt(eta/zeta_mu)``);
``tau_c``  ``tau_c,phys E / eta``: the motor attachment cycle time over the viscous time;
``c_tip``  ``c0 / c_bar``: the motor concentration in the T-domain over its bulk value.

``D = inf`` or ``tau_c = 0`` (with ``c_tip = 1``) is the homogeneous model ``c = c_bar`` that
the paper studies (Eq. Model_final_sim_nd).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from typing import Any

from ..parameters import ParameterError, check_finite
from ..physical import PhysicalParameters
from ..units import Quantity

__all__ = ["MotorParameters", "motor_groups"]


@dataclass(frozen=True)
class MotorParameters:
    """Groups of the motor balance, Eq. mot_bal, in the scalings of Eq. non_dim.

    Parameters
    ----------
    D : float
        Motor diffusivity ``D zeta_mu / E``, > 0; ``inf`` freezes ``c = c_tip = 1``.
    tau_c : float
        Motor turnover time ``tau_c E / eta``, >= 0; ``0`` freezes ``c = c_tip = 1``.
    c_tip : float
        Tip concentration ``c0 / c_bar``, >= 0 (must be 1 when ``c`` is frozen).

    Examples
    --------
    >>> MotorParameters(D=0.1, tau_c=1.0).homogeneous
    False
    >>> MotorParameters(D=math.inf).homogeneous
    True
    >>> MotorParameters(D=-1.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    neurogel.parameters.ParameterError: parameter 'D' given an invalid value: -1.0; ...
    """

    D: float = 0.1
    tau_c: float = 1.0
    c_tip: float = 1.0

    def __post_init__(self) -> None:
        D = math.inf if _is_inf(self.D) else check_finite("D", self.D)
        tau_c = check_finite("tau_c", self.tau_c)
        c_tip = check_finite("c_tip", self.c_tip)
        if not D > 0.0:
            raise ParameterError(
                f"parameter 'D' given an invalid value: {self.D!r}; allowed range is (0, inf]")
        if tau_c < 0.0:
            raise ParameterError(
                f"parameter 'tau_c' given an invalid value: {self.tau_c!r}; "
                "allowed range is [0, inf)")
        if c_tip < 0.0:
            raise ParameterError(
                f"parameter 'c_tip' given an invalid value: {self.c_tip!r}; "
                "allowed range is [0, inf)")
        if (D == math.inf or tau_c == 0.0) and c_tip != 1.0:
            raise ParameterError(
                f"parameter 'c_tip' given {self.c_tip!r} with D = inf or tau_c = 0, where "
                "c = c_bar everywhere; allowed value is 1")
        object.__setattr__(self, "D", D)
        object.__setattr__(self, "tau_c", tau_c)
        object.__setattr__(self, "c_tip", c_tip)

    @property
    def homogeneous(self) -> bool:
        """True when the motors are frozen at ``c = c_bar`` (Eq. Model_final_sim_nd)."""
        return self.D == math.inf or self.tau_c == 0.0

    @property
    def turnover_rate(self) -> float:
        """``1 / tau_c`` (``inf`` for ``tau_c = 0``)."""
        return math.inf if self.tau_c == 0.0 else 1.0 / self.tau_c

    def to_dict(self) -> dict[str, float]:
        """Plain mapping of the groups."""
        return asdict(self)

    def replace(self, **changes: float) -> MotorParameters:
        """Copy with some groups changed (validated again)."""
        unknown = sorted(set(changes) - {"D", "tau_c", "c_tip"})
        if unknown:
            raise ParameterError(
                f"unknown parameter name(s) {unknown}; valid names are ['D', 'tau_c', 'c_tip']")
        return replace(self, **changes)


def _is_inf(raw: Any) -> bool:
    try:
        return not isinstance(raw, bool) and float(raw) == math.inf
    except (TypeError, ValueError):
        return False


def motor_groups(
    D: Quantity, tau_c: Quantity, c0_over_cbar: float = 1.0,
    physical: PhysicalParameters | None = None,
) -> MotorParameters:
    """Non-dimensionalise the motor diffusivity and cycle time with the scales of Eq. non_dim.

    Parameters
    ----------
    D : pint.Quantity
        Motor diffusivity (area per time).
    tau_c : pint.Quantity
        Attachment/detachment cycle time.
    c0_over_cbar : float
        ``c0 / c_bar``, the T-domain concentration over the equilibrium one.
    physical : PhysicalParameters, optional
        Supplies ``eta``, ``E`` and ``zeta_mu`` (Table I defaults otherwise).

    Examples
    --------
    >>> from neurogel.units import Quantity
    >>> m = motor_groups(Quantity(0.06, "um**2/s"), Quantity(10.0, "s"))
    >>> round(m.D, 3), round(m.tau_c, 3)
    (1.0, 3.0)
    """
    ph = physical or PhysicalParameters()
    try:
        d = float((D * ph.zeta_mu / ph.E).to("dimensionless").magnitude)
        t = float((tau_c * ph.E / ph.eta).to("dimensionless").magnitude)
    except Exception as exc:  # pint raises DimensionalityError or AttributeError on plain floats
        raise ParameterError(
            f"D must be an area per time and tau_c a time (pint quantities): {exc}") from None
    return MotorParameters(D=d, tau_c=t, c_tip=c0_over_cbar)
