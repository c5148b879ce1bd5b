"""Choice of the executor that evaluates a sample: the sweep engine or the chunked runner.

``sweep``
    :func:`neurogel.uq.sweep_route.run_sample_sweep`: the sample as a list-of-points sweep of
    :mod:`neurogel.sweep` (meta-model route only).
``chunks``
    :func:`neurogel.uq.runner.run_sample`: chunks of points solved by the whole-neurite
    model of the route (meta-model or full), appended to a zarr store.
``auto``
    ``sweep`` for the meta-model, ``chunks`` for the full route.

Both resume an interrupted run from their store and return the same dataset.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from ..parameters import ParameterError
from .runner import run_sample
from .space import ParameterSpace
from .sweep_route import run_sample_sweep

__all__ = ["EXECUTORS", "evaluate"]

#: Executors of a sample.
EXECUTORS = ("auto", "sweep", "chunks")


def evaluate(space: ParameterSpace, X: np.ndarray, route: str = "metamodel", *,
             executor: str = "auto", **options: Any) -> xr.Dataset:
    """Evaluate the sample ``X`` of ``space``; ``options`` go to the executor (``store``,
    ``chunk_size``, ``workers``, ``scheduler``, ``attrs``)."""
    if executor not in EXECUTORS:
        raise ParameterError(f"executor given an invalid value: {executor!r}; valid executors "
                             f"are {list(EXECUTORS)}")
    if executor == "sweep" or (executor == "auto" and route == "metamodel"):
        return run_sample_sweep(space, X, route, **options)
    return run_sample(space, X, route, **options)
