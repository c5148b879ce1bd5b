"""Phase diagram of the axoplasm with the contractile-instability region, in any plane.

Each point of a grid in two chosen groups is given

* the mechanical state of the axoplasm under the tip load ``Q`` (collapse for ``Q < Qmu``,
  static for ``Qmu < Q < Q_s``, motile above), with the stalling threshold ``Q_s`` of the
  ``c = c_bar`` meta-model (:func:`neurogel.analytic.metamodel.threshold`, ``route =
  "metamodel"``) or of the three-field model itself, the load of its zero-speed travelling
  wave (:func:`.waves.stalling_threshold`, ``route = "waves"``, a fraction of a second per
  distinct set of the other groups), and
* whether the homogeneous cortex is linearly unstable, ``Qc > Qc*`` (:mod:`.stability`),
  with the fastest growth rate and its wavelength.

With the meta-model both are closed forms or one-dimensional minimisations, so a diagram
costs milliseconds per point.  The planes may mix model groups (w, a, eps, Q, Qc, Qmu) and
motor groups (D, tau_c).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import xarray as xr

from ..analytic import metamodel
from ..parameters import Dimensionless, ParameterError
from ..results import STATE_CODES, State, classify, provenance
from ..sweep.grid import phase_grid
from .names import AXES, ROUTES
from .parameters import MotorParameters
from .stability import fastest_mode, threshold
from .waves import stalling_threshold

__all__ = ["AXES", "ROUTES", "phase_diagram", "axoplasm_state"]

#: Integer codes of the axoplasm state stored in the ``state`` variable.



def axoplasm_state(p: Dimensionless, Q_s: float | None = None) -> State:
    """State under ``p.Q`` from ``Qmu`` and the stalling threshold (meta-model by default).

    Examples
    --------
    >>> axoplasm_state(Dimensionless(Q=0.0)).value, axoplasm_state(Dimensionless(Q=1.0)).value
    ('collapse', 'motile')
    """
    return classify(p.Qmu, metamodel.threshold(p) if Q_s is None else Q_s, p.Q)


def _point(p: Dimensionless, m: MotorParameters, name: str, value: float
           ) -> tuple[Dimensionless, MotorParameters]:
    if name in ("D", "tau_c"):
        return p, m.replace(**{name: value})
    return p.replace(**{name: value}), m


def phase_diagram(
    params: Dimensionless, motors: MotorParameters, x: str, xs: Sequence[float],
    y: str, ys: Sequence[float], route: str = "metamodel",
) -> xr.Dataset:
    """Axoplasm state and cortex stability on the grid ``xs`` x ``ys`` of groups ``x``, ``y``.

    Parameters
    ----------
    params, motors : Dimensionless, MotorParameters
        The point whose other groups are kept.
    x, y : str
        Names of the two groups (one of :data:`AXES`, distinct).
    xs, ys : sequences of float
        Their values (validated as parameters).
    route : {"metamodel", "waves"}
        Source of the stalling threshold ``Q_s`` (see the module docstring).

    Returns
    -------
    xarray.Dataset
        On dims ``(y, x)``: ``state`` (codes of :data:`neurogel.results.STATE_CODES`, failed
        where the threshold could not be computed), ``Q_s``, ``Qc_star`` (instability
        threshold), ``unstable`` (bool), ``growth_rate`` and ``wavelength`` of the fastest mode
        (``nan`` where stable).

    Examples
    --------
    >>> ds = phase_diagram(Dimensionless(), MotorParameters(), "Qc", [0.3, 6.0], "Q", [0.0, 0.1])
    >>> ds.unstable.values.tolist()
    [[False, True], [False, True]]
    """
    for name in (x, y):
        if name not in AXES:
            raise ParameterError(f"axis {name!r} is not a group of the phase plane; valid "
                                 f"names are {list(AXES)}")
    if x == y:
        raise ParameterError(f"axes x and y must differ, both are {x!r}")
    if route not in ROUTES:
        raise ParameterError(f"parameter 'route' given {route!r}; valid routes are "
                             f"{list(ROUTES)}")
    cache: dict[tuple[Dimensionless, MotorParameters], tuple[float, float, float, float]] = {}

    def point(xv: float, yv: float) -> dict[str, float | int | bool]:
        p, m = _point(*_point(params, motors, y, yv), x, xv)
        key = (p.replace(Q=0.0), m)  # neither threshold depends on the tip load
        if key not in cache:
            qc = threshold(p, m).Qc
            k, s = fastest_mode(p, m) if p.Qc > qc else (math.nan, math.nan)
            qs = (metamodel.threshold(p) if route == "metamodel" else
                  stalling_threshold(p, m).Q_s)
            cache[key] = (qc, s, 2.0 * math.pi / k, qs)
        qc_star, rate, lam, q_s = cache[key]
        return {"state": STATE_CODES[axoplasm_state(p, q_s) if math.isfinite(q_s)
                                     else State.FAILED],
                "Q_s": q_s, "Qc_star": qc_star, "unstable": p.Qc > qc_star,
                "growth_rate": rate, "wavelength": lam}

    variables = {"state": (np.int8, STATE_CODES[State.FAILED]), "Q_s": (float, math.nan),
                 "Qc_star": (float, math.nan), "unstable": (bool, False),
                 "growth_rate": (float, math.nan), "wavelength": (float, math.nan)}
    attrs = provenance(method=f"{route} stalling threshold + linear stability of the cortex",
                       route=route,
                       x=x, y=y, state_codes=str({str(k): v for k, v in STATE_CODES.items()}),
                       **{f"param_{k}": v for k, v in params.to_dict().items()},
                       **{f"motor_{k}": v for k, v in motors.to_dict().items()})
    return phase_grid(point, (x, xs), (y, ys), variables, attrs)
