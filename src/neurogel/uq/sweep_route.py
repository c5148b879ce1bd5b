"""A sample of physical parameter sets run as a list-of-points sweep of :mod:`neurogel.sweep`.

The sweep engine evaluates the axoplasm at a given tip load.  A whole neurite (Sec. IV.A) is
the axoplasm at the load ``Q = Q_gc`` of its growth cone as far as its state and static length
go: collapse for ``Q_gc < Q_mu``, static with the length ``l_s(Q_gc)`` for
``Q_mu < Q_gc < Q_s``, motile beyond.  Each sampled set therefore becomes one point of a
:class:`~neurogel.sweep.Points` list with ``Q = Q_gc``, evaluated (resumably, on local
processes or Dask) by the sweep's ``metamodel`` method.  The motile velocity is then that of
the cone and axoplasm together, :func:`neurogel.analytic.neurite.coupled_velocity` with the
sweep's ``Q_s`` and the meta-model's linear law; this closing step is what limits the route to
the meta-model (a free-boundary velocity would need the coupled root of
:mod:`neurogel.neurite.whole`, which the chunked runner of :mod:`neurogel.uq.runner` uses).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..analytic import metamodel
from ..analytic.neurite import coupled_velocity
from ..parameters import Dimensionless, ParameterError
from ..results import STATE_NAMES, provenance
from .groups import dimensionless_columns
from .runner import fingerprint, sample_dataset
from .space import ParameterSpace

__all__ = ["run_sample_sweep"]

_MOTILE = STATE_NAMES.index("motile")
_STATIC = STATE_NAMES.index("static")


def _outputs(points: list[Dimensionless], sweep: xr.Dataset, g: dict[str, np.ndarray]
             ) -> dict[str, np.ndarray]:
    state = np.array([STATE_NAMES.index(str(s)) for s in sweep["state"].values], dtype=float)
    Q_s = sweep["Q_s"].values.astype(float)
    velocity = np.zeros(len(points))
    for k in np.flatnonzero(state == _MOTILE):
        p = points[k]
        velocity[k] = coupled_velocity(p, Q_s[k], metamodel.axoplasm_slope(p))[0]
    length = np.where(state == _STATIC, sweep["length"].values.astype(float), math.nan)
    Q_mu, Q_gc = sweep["Q_mu"].values.astype(float), sweep["Q_gc"].values.astype(float)
    return {
        "state": state,
        "velocity": velocity * g["velocity_scale"],
        "length": length * g["length_scale"],
        "Q_mu": Q_mu, "Q_s": Q_s, "Q_gc": Q_gc,
        "margin_s": Q_gc - Q_s, "margin_mu": Q_gc - Q_mu,
        "status": sweep["status"].values.astype(float),
    }


def run_sample_sweep(
    space: ParameterSpace, X: np.ndarray, route: str = "metamodel", *,
    store: str | Path | None = None, chunk_size: int = 256, workers: int | None = None,
    scheduler: str | None = None, attrs: dict[str, Any] | None = None,
) -> xr.Dataset:
    """Evaluate the sample ``X`` through :func:`neurogel.sweep.run_sweep`.

    Same arguments and returned dataset as :func:`neurogel.uq.runner.run_sample`; ``store``
    is the sweep's zarr store (a temporary one when omitted), resumed when it exists and
    refused when it holds another sweep; ``scheduler="local"`` runs a Dask LocalCluster of
    ``workers`` processes.
    """
    from ..sweep import Points, open_dataset, run_sweep

    if route != "metamodel":
        raise ParameterError(f"the sweep route closes the motile velocity with the "
                             f"meta-model's law: route must be 'metamodel', got {route!r}; "
                             "use executor 'chunks' for route 'full'")
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or X.shape[1] != space.dimension or X.shape[0] < 1:
        raise ParameterError(f"sample must have shape (n >= 1, {space.dimension}), got {X.shape}")
    g = dimensionless_columns(space, X)
    names = [n for n in Dimensionless.names() if n != "Q"]
    points = [Dimensionless(**{n: float(g[n][k]) for n in names}) for k in range(len(X))]
    columns = {n: tuple(g[n].tolist()) for n in names}
    columns["Q"] = tuple(p.Q_gc for p in points)
    sweep_points = Points(Dimensionless(), columns)
    dask = ({"dask_workers": workers or os.cpu_count() or 1} if scheduler == "local"
            else {"scheduler": scheduler})
    with tempfile.TemporaryDirectory(prefix="neurogel-uq-") as tmp:
        path = Path(store) if store is not None else Path(tmp) / "sample.zarr"
        run_sweep(sweep_points, "metamodel", path, workers=workers, chunk_points=chunk_size,
                  settings={"neurogel.uq": "whole neurite at the load Q = Q_gc"}, **dask)
        sweep = open_dataset(path).load()
    ds = sample_dataset(space, X, _outputs(points, sweep, g))
    ds.attrs.update(provenance(route=route, executor="sweep",
                               fingerprint=fingerprint(space, route, X),
                               sweep_store=str(store) if store is not None else "",
                               n_samples=int(X.shape[0]), space=json.dumps(space.to_dict()),
                               **(attrs or {})))
    return ds
