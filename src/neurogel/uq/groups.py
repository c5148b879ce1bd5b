"""Vectorised map of many physical parameter sets to the dimensionless groups (Eq. non_dim).

:meth:`neurogel.physical.PhysicalParameters.to_dimensionless` maps one set through pint, at a
few milliseconds a set; a sample of ten thousand sets would spend most of its time there.
This module applies the same map, :func:`neurogel.table_i.dimensionless_groups`, to whole
columns of SI magnitudes (Table I units are SI), and adds the scales ``E / sqrt(eta zeta_mu)``
(velocity), ``sqrt(eta / zeta_mu)`` (length) and ``E pi d^2 / 4`` (the force of a unit load,
:meth:`neurogel.physical.Scales.force`).  The tests check it against the pint map at random
points.
"""

from __future__ import annotations

import numpy as np

from ..physical import PhysicalParameters
from ..table_i import dimensionless_groups
from .space import ParameterSpace

__all__ = ["physical_columns", "dimensionless_columns", "M_PER_S_TO_UM_PER_H", "M_TO_UM",
           "N_TO_PN"]

M_PER_S_TO_UM_PER_H = 3.6e9
M_TO_UM = 1e6
N_TO_PN = 1e12


def physical_columns(space: ParameterSpace, X: np.ndarray) -> dict[str, np.ndarray]:
    """Every physical parameter as a column of ``len(X)`` SI magnitudes (base where fixed)."""
    X = np.asarray(X, dtype=float)
    n = X.shape[0]
    cols = {name: np.full(n, float(getattr(space.base, name).magnitude))
            for name in PhysicalParameters.names()}
    for j, name in enumerate(space.names):
        cols[name] = X[:, j].copy()
    if space.tie_zeta_mu and "zeta_c" in space.names and "zeta_mu" not in space.names:
        ratio = space.base.zeta_mu.magnitude / space.base.zeta_c.magnitude
        cols["zeta_mu"] = ratio * cols["zeta_c"]
    return cols


def dimensionless_columns(space: ParameterSpace, X: np.ndarray) -> dict[str, np.ndarray]:
    """Groups ``w, a, eps, Q, Qc, Qmu, vp, gc_length_ratio`` and the scales, as columns.

    The scales are ``velocity_scale`` (um/h), ``length_scale`` (um) and ``force_scale``
    (pN per unit load).

    Examples
    --------
    >>> space = ParameterSpace.table_i(["E"])
    >>> g = dimensionless_columns(space, np.array([[300.0]]))
    >>> round(float(g["Qc"][0]), 6), round(float(g["velocity_scale"][0]), 1)
    (0.3, 483.0)
    """
    c = physical_columns(space, X)
    E, eta, zeta_mu = c["E"], c["eta"], c["zeta_mu"]
    velocity = E / np.sqrt(eta * zeta_mu)
    return {
        **dimensionless_groups(c),
        "velocity_scale": velocity * M_PER_S_TO_UM_PER_H,
        "length_scale": np.sqrt(eta / zeta_mu) * M_TO_UM,
        "force_scale": E * np.pi * c["diameter"] ** 2 / 4.0 * N_TO_PN,
    }
