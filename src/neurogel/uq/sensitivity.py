"""Global sensitivity: Sobol' indices of the velocity and of the state boundaries.

The first-order index ``S1_i`` is the share of the output variance explained by parameter
``i`` alone, the total index ``ST_i`` the share in which it takes part at all (Saltelli's
estimators, computed by SALib on a Saltelli/Sobol' design of ``N (d + 2)`` points, with
bootstrap confidence intervals).  The outputs studied by default are the tip velocity (um/h;
zero when the neurite is not motile) and the two margins ``Q_gc - Q_s`` and ``Q_gc - Q_mu``
whose signs decide between motile, static and collapse (Sec. IV.A).

:func:`sobol_unit` works for any model of the unit cube (it is checked on the Ishigami
function, whose indices are known); :func:`sobol_indices` applies it to a
:class:`~neurogel.uq.space.ParameterSpace` through the sweep engine
(:func:`neurogel.uq.execute.evaluate`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import xarray as xr
from SALib.analyze import sobol as sobol_analyze
from SALib.sample import sobol as sobol_sample

from ..limits import CHUNK_POINTS
from ..parameters import ParameterError
from ..results import provenance
from ..routes import DEFAULT_ROUTE
from .execute import evaluate
from .model import OUTPUTS
from .space import ParameterSpace

__all__ = ["DEFAULT_OUTPUTS", "sobol_unit", "sobol_indices", "ranking"]

#: Outputs analysed by default.
DEFAULT_OUTPUTS = ("velocity", "margin_s", "margin_mu")
_ANALYSABLE = ("velocity", "Q_mu", "Q_s", "Q_gc", "margin_s", "margin_mu")
_INDICES = ("S1", "S1_conf", "ST", "ST_conf")


def _squared(unit: str) -> str:
    """The UDUNITS string of the square of ``unit`` (the unit of a variance); an output that
    is not one of :data:`~neurogel.uq.model.OUTPUTS` is taken as dimensionless."""
    return "1" if unit == "1" else f"({unit})^2"


def _check_base_size(n: int) -> int:
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 2 or n & (n - 1):
        raise ParameterError(f"base sample size N must be a power of 2 >= 2, got {n!r}")
    return int(n)


def sobol_unit(
    model: Callable[[np.ndarray], dict[str, np.ndarray]], names: Sequence[str], n: int, *,
    outputs: Sequence[str], seed: int = 0, level: float = 0.95, num_resamples: int = 200,
) -> xr.Dataset:
    """Sobol' indices of ``model`` over the unit cube ``[0, 1]^d``.

    Parameters
    ----------
    model : callable
        Maps unit points, shape ``(m, d)``, to a dict of output arrays of length ``m``.
    names : sequence of str
        The ``d`` input names.
    n : int
        Base sample size N, a power of 2; the model is evaluated at ``N (d + 2)`` points.
    outputs : sequence of str
        Keys of the model's dict to analyse.
    seed : int
        Seeds both the scrambled Sobol' design and the bootstrap.
    level : float
        Confidence level of the ``*_conf`` half-widths.
    num_resamples : int
        Bootstrap resamples.

    Returns
    -------
    xarray.Dataset
        ``S1``, ``S1_conf``, ``ST``, ``ST_conf`` on dims ``(output, parameter)``, and
        ``variance`` and ``valid`` on ``output``.  An output that is constant or not finite
        on the design has NaN indices, ``valid = False`` and the reason in attribute
        ``messages``.
    """
    n = _check_base_size(n)
    if not 0.0 < level < 1.0:
        raise ParameterError(f"confidence level must lie in (0, 1), got {level!r}")
    if not outputs:
        raise ParameterError("at least one output must be analysed")
    d = len(names)
    problem = {"num_vars": d, "names": list(names), "bounds": [[0.0, 1.0]] * d}
    U = sobol_sample.sample(problem, n, calc_second_order=False, seed=seed)
    Y = model(U)
    values = np.full((len(outputs), len(_INDICES), d), np.nan)
    variance = np.full(len(outputs), np.nan)
    valid = np.zeros(len(outputs), dtype=bool)
    messages = []
    for i, name in enumerate(outputs):
        y = np.asarray(Y[name], dtype=float)
        if not np.all(np.isfinite(y)):
            messages.append(f"{name}: {int(np.sum(~np.isfinite(y)))} non-finite evaluations")
            continue
        variance[i] = float(np.var(y))
        if not variance[i] > 1e-300:
            messages.append(f"{name}: constant over the space, indices undefined")
            continue
        si = sobol_analyze.analyze(problem, y, calc_second_order=False,
                                   num_resamples=num_resamples, conf_level=level, seed=seed)
        values[i] = [si[k] for k in _INDICES]
        valid[i] = True
    data = {k: (("output", "parameter"), values[:, j, :],
                {"units": "1", "long_name": f"Sobol' index {k}"}) for j, k in enumerate(_INDICES)}
    data["variance"] = ("output", variance, {"long_name": "variance of the output"})
    data["valid"] = ("output", valid, {"long_name": "indices defined for the output"})
    attrs = provenance(method="Saltelli/Sobol' (SALib)", N=n, n_evaluations=int(U.shape[0]),
                       seed=int(seed), level=float(level), num_resamples=int(num_resamples),
                       messages="; ".join(messages))
    variance_units = [_squared(OUTPUTS.get(o, {}).get("units", "1")) for o in outputs]
    coords = {"output": list(outputs), "parameter": list(names),
              "output_unit": ("output", variance_units,
                              {"long_name": "unit of the variance of the output"})}
    return xr.Dataset(data, coords=coords, attrs=attrs)


def sobol_indices(
    space: ParameterSpace, n: int, *, outputs: Sequence[str] = DEFAULT_OUTPUTS, seed: int = 0,
    route: str = DEFAULT_ROUTE, level: float = 0.95, num_resamples: int = 200,
    store: str | Path | None = None, chunk_size: int = CHUNK_POINTS,
    workers: int | None = None, scheduler: str | None = None,
) -> xr.Dataset:
    """Sobol' indices of the whole-neurite outputs over ``space``.

    ``outputs`` are names of :data:`neurogel.uq.model.OUTPUTS` (``velocity``, ``Q_s``,
    ``margin_s``, ...); the design is evaluated by ``route`` (by default the full model)
    through :func:`neurogel.uq.execute.evaluate` (resumable in ``store``).  See
    :func:`sobol_unit` for the returned dataset; its attributes add the space and the
    ``route``.

    Examples
    --------
    >>> ds = sobol_indices(ParameterSpace.table_i(["E", "chi_cbar"]), 64, outputs=["margin_mu"])
    >>> ds.attrs["route"]
    'full'
    >>> float(ds.ST.sel(output="margin_mu", parameter="chi_cbar"))  # chi_cbar cannot enter
    0.0
    """
    bad = [o for o in outputs if o not in _ANALYSABLE]
    if bad:
        raise ParameterError(f"cannot analyse output(s) {bad}; valid outputs are "
                             f"{list(_ANALYSABLE)}")

    def model(U: np.ndarray) -> dict[str, np.ndarray]:
        ds = evaluate(space, space.from_unit(U), route, store=store, chunk_size=chunk_size,
                      workers=workers, scheduler=scheduler)
        return {o: ds[o].values for o in outputs}

    out = sobol_unit(model, space.names, n, outputs=outputs, seed=seed, level=level,
                     num_resamples=num_resamples)
    for o in outputs:
        out.attrs[f"units_{o}"] = OUTPUTS[o]["units"]
    out.attrs.update(route=route, space=json.dumps(space.to_dict()))
    return out


def ranking(indices: xr.Dataset, output: str, by: str = "ST") -> list[tuple[str, float]]:
    """Parameters ordered by decreasing index ``by`` for ``output``: the deciding ones first."""
    if by not in _INDICES:
        raise ParameterError(f"index given an invalid value: {by!r}; valid are {list(_INDICES)}")
    row = indices[by].sel(output=output)
    pairs = [(str(p), float(v)) for p, v in zip(row.parameter.values, row.values, strict=True)]
    return sorted(pairs, key=lambda t: -t[1] if math.isfinite(t[1]) else math.inf)
