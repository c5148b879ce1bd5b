"""Evaluation of a sample through the sweep engine and store: resumable, local or on Dask.

The sample ``X`` of a :class:`~neurogel.uq.space.ParameterSpace` becomes a
:class:`~neurogel.uq.sample.Sample`, the list of points of a sweep, and
:func:`neurogel.sweep.run_sweep` evaluates it block by block with the
:class:`WholeNeurite` evaluator: one call of the vectorised
:func:`neurogel.uq.model.evaluate_sample` per block of ``chunk_size`` consecutive samples,
in this process, on local worker processes or on a Dask cluster.  The blocks stream into the
sweep's zarr store, which carries the sweep's fingerprint (the space, the sample's values,
the route): re-running with the same store resumes it, a store of another sample or route
is refused (:class:`~neurogel.sweep.store.StoreError`).  Without a store the sweep keeps its
store in memory.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..limits import CHUNK_POINTS
from ..parameters import ParameterError
from ..results import provenance
from ..routes import DEFAULT_ROUTE
from ..sweep.engine import Progress
from ..sweep.store import SweepStore, Variable
from .model import OUTPUTS, check_route, evaluate_sample
from .sample import Sample
from .space import ParameterSpace

__all__ = ["WholeNeurite", "evaluate"]

#: Fill value of the state codes of points not yet computed.
_NO_STATE = -1


def _variables() -> dict[str, Variable]:
    out: dict[str, Variable] = {}
    for name, attrs in OUTPUTS.items():
        attrs = dict(attrs, role="output")
        if name == "state":  # zarr attributes are JSON: the flag codes as a list of numbers
            attrs["flag_values"] = attrs["flag_values"].tolist()
            out[name] = ("i1", _NO_STATE, attrs)
        else:
            out[name] = ("f8", math.nan, attrs)
    out["wall_time"] = ("f8", math.nan, {"long_name": "wall time of the point (its share of "
                                                      "its block's)", "units": "s"})
    return out


#: Stored variables of a sample: the outputs of :data:`neurogel.uq.model.OUTPUTS` and the
#: wall time.
VARIABLES: dict[str, Variable] = _variables()


@dataclass(frozen=True)
class WholeNeurite:
    """Block evaluator of a sample: the whole-neurite outputs of ``route`` at every point.

    Examples
    --------
    >>> from neurogel.results import STATE_NAMES
    >>> space = ParameterSpace.table_i(["E"])
    >>> out = WholeNeurite("metamodel").evaluate(Sample.of(space, np.array([[300.0]])))
    >>> STATE_NAMES[int(out["state"][0])]
    'static'
    """

    route: str = DEFAULT_ROUTE

    @property
    def name(self) -> str:
        """``neurogel.uq.<route>``, the store's method."""
        return f"neurogel.uq.{self.route}"

    @property
    def variables(self) -> Mapping[str, Variable]:
        """The outputs and the wall time (:data:`VARIABLES`)."""
        return VARIABLES

    def settings(self) -> dict[str, Any]:
        """The route."""
        return {"route": self.route}

    def evaluate(self, block: Sample) -> dict[str, np.ndarray]:
        """Outputs at every sample of ``block``, in one vectorised call."""
        t0 = time.perf_counter()
        out = evaluate_sample(block.space, block.values, self.route)
        out["state"] = out["state"].astype(np.int8)
        out["wall_time"] = np.full(block.size, (time.perf_counter() - t0) / block.size)
        return out


def _dataset(store: SweepStore, sample: Sample) -> xr.Dataset:
    """The evaluated sample: inputs and outputs as variables over ``sample``."""
    ds = store.open_dataset(lazy=False)
    inputs = [r.name for r in sample.space.ranges]
    ds = ds.reset_coords(inputs).drop_vars(["done", "wall_time"])[[*inputs, *OUTPUTS]]
    for var in ds.variables.values():
        var.encoding = {}  # the store's chunking and codecs are not the dataset's
    return ds


def evaluate(
    space: ParameterSpace, X: np.ndarray, route: str = DEFAULT_ROUTE, *,
    store: str | Path | None = None, chunk_size: int = CHUNK_POINTS, workers: int | None = None,
    scheduler: str | None = None, attrs: dict[str, Any] | None = None,
    progress: Progress | None = None,
) -> xr.Dataset:
    """Evaluate every point of ``X`` through the sweep engine; return the dataset.

    Parameters
    ----------
    space : ParameterSpace
        The space that ``X`` samples.
    X : ndarray, shape (n, d)
        Parameter values, Table I units, columns in the order of ``space.names``.
    route : str
        A route of :mod:`neurogel.routes` with a whole-neurite evaluator
        (:func:`neurogel.uq.model.check_route`); by default the full model.
    store : path, optional
        The sweep's zarr store: created, or resumed when it holds this sample and route
        (refused when it holds another); kept in memory when omitted.
    chunk_size : int
        Samples per block (the unit of work, of evaluation and of resumption).
    workers : int, optional
        Local worker processes (default: one per core; 1 evaluates in this process).
    scheduler : str, optional
        Dask scheduler address, or ``"local"`` for a Dask LocalCluster of ``workers``.
    attrs : dict, optional
        Extra attributes of the returned dataset.
    progress : Progress, optional
        Observer of the sweep (:class:`neurogel.sweep.engine.Progress`).

    Returns
    -------
    xarray.Dataset
        Dimension ``sample``: the inputs (Table I units) and the outputs of
        :data:`~neurogel.uq.model.OUTPUTS`; attributes: provenance, the ``route``, the space
        and the store's ``fingerprint``.

    Raises
    ------
    ParameterError
        For an invalid route, sample shape, ``chunk_size`` or ``workers``, before any work.
    StoreError
        For a store that holds another sweep, or is foreign or corrupt.
    """
    from ..sweep import run_sweep

    check_route(route)
    sample = Sample.of(space, X)
    for name, v in (("chunk_size", chunk_size), ("workers", 1 if workers is None else workers)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ParameterError(f"{name} must be an integer >= 1, got {v!r}")
    where = ({"dask_workers": workers or os.cpu_count() or 1} if scheduler == "local"
             else {"scheduler": scheduler})
    summary = run_sweep(sample, WholeNeurite(route), store, workers=workers,
                        chunks=sample.default_chunks(chunk_size), progress=progress, **where)
    assert summary.store is not None  # run_sweep always returns the store it wrote
    ds = _dataset(summary.store, sample)
    ds.attrs = provenance(route=route, fingerprint=ds.attrs["sweep_fingerprint"],
                          sweep_store=str(store or ""), n_samples=sample.size,
                          space=sample.space_json, **(attrs or {}))
    return ds
