"""Evaluation of a list of sampled points in chunks, locally or on Dask, into a resumable store.

The sample is an array ``X`` of shape ``(n, d)`` over a :class:`~neurogel.uq.space.
ParameterSpace`.  It is cut into chunks of consecutive points; each chunk is evaluated by
:func:`neurogel.uq.model.evaluate_sample` in worker processes (one per core by default), on a Dask
cluster (``scheduler`` given: an address or ``"local"``), or in this process, and the chunks
are appended in order to a zarr store along the ``sample`` dimension, the attribute
``n_done`` counting the samples whose append has finished.  Rerunning with the same store
continues after the last complete chunk (cutting back a chunk half appended by a killed run);
a store made from another space, route or sample is refused rather than mixed.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from collections.abc import Callable, Iterator
from concurrent.futures import ProcessPoolExecutor
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..parameters import ParameterError
from ..results import provenance
from .model import OUTPUTS, STATE_NAMES, check_route, evaluate_sample
from .space import ParameterSpace

__all__ = ["evaluate_chunk", "run_sample", "sample_dataset", "fingerprint"]

log = logging.getLogger(__name__)


def fingerprint(space: ParameterSpace, route: str, X: np.ndarray) -> str:
    """SHA-256 of the space description, the route and the sample values."""
    h = hashlib.sha256(json.dumps({"space": space.to_dict(), "route": route},
                                  sort_keys=True).encode())
    h.update(np.ascontiguousarray(X, dtype=np.float64).tobytes())
    return h.hexdigest()


def evaluate_chunk(space_dict: dict[str, Any], X: np.ndarray, route: str) -> dict[str, np.ndarray]:
    """Outputs at the points ``X`` of the space described by ``space_dict`` (picklable)."""
    return evaluate_sample(ParameterSpace.from_dict(space_dict), X, route)


def sample_dataset(
    space: ParameterSpace, X: np.ndarray, outputs: dict[str, np.ndarray], start: int = 0
) -> xr.Dataset:
    """Dataset of inputs (one variable per parameter, Table I units) and outputs."""
    n = X.shape[0]
    data: dict[str, Any] = {}
    for j, r in enumerate(space.ranges):
        data[r.name] = ("sample", X[:, j], {"units": r.unit, "role": "input",
                                            "distribution": r.distribution})
    for name, values in outputs.items():
        attrs = dict(OUTPUTS[name], role="output")
        if name == "state":
            attrs["flag_values"] = list(range(len(STATE_NAMES)))
            data[name] = ("sample", values.astype(np.int8), attrs)
        else:
            data[name] = ("sample", values, attrs)
    return xr.Dataset(data, coords={"sample": np.arange(start, start + n)})


@contextmanager
def _mapper(workers: int, scheduler: str | None) -> Iterator[Callable[..., Iterator[Any]]]:
    """An order-preserving ``map(func, *iterables)``: Dask, a process pool, or builtin map."""
    if scheduler is not None:
        from distributed import Client, LocalCluster

        if scheduler == "local":
            cluster = LocalCluster(n_workers=max(workers, 1), threads_per_worker=1,
                                   processes=True, dashboard_address=None)
            client = Client(cluster)
        else:
            cluster, client = None, Client(scheduler)
        try:
            def dask_map(func: Callable[..., Any], *its: Any) -> Iterator[Any]:
                for fut in client.map(func, *its, pure=False):
                    yield fut.result()

            yield dask_map
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    elif workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            yield pool.map
    else:
        yield map


def _open_existing(store: Path, fp: str) -> int:
    """Number of samples completely stored; refuse a store of another sample.

    A chunk is counted once its append has returned (attribute ``n_done``); arrays longer
    than that, left by a run killed during an append, are cut back to ``n_done``.
    """
    import zarr

    try:
        group = zarr.open_group(store, mode="r+")
        attrs = dict(group.attrs)
    except Exception as exc:  # zarr raises several types for unreadable metadata
        raise ParameterError(f"{str(store)!r} is not a readable zarr store ({exc})") from None
    if attrs.get("fingerprint") != fp:
        raise ParameterError(
            f"store {str(store)!r} holds another sample (different space, route, size or "
            "seed); choose a new store or delete it"
        )
    done = int(attrs.get("n_done", 0))
    for _, arr in group.arrays():
        if arr.shape[0] > done:
            arr.resize((done,))
    return done


def _mark_done(store: Path, n_done: int) -> None:
    import zarr

    zarr.open_group(store, mode="r+").attrs["n_done"] = int(n_done)


def run_sample(
    space: ParameterSpace, X: np.ndarray, route: str = "metamodel", *,
    store: str | Path | None = None, chunk_size: int = 256, workers: int | None = None,
    scheduler: str | None = None, attrs: dict[str, Any] | None = None,
) -> xr.Dataset:
    """Evaluate every point of ``X`` and return the dataset (also written to ``store``).

    Parameters
    ----------
    space : ParameterSpace
        The space that ``X`` samples.
    X : ndarray, shape (n, d)
        Parameter values, columns in the order of ``space.names``.
    route : {"metamodel", "full"}
        Whole-neurite route (:mod:`neurogel.uq.model`).
    store : path, optional
        Zarr store; an existing store of the same sample is resumed.
    chunk_size : int
        Points per chunk (the unit of work and of resumption).
    workers : int, optional
        Local worker processes (default: one per core; 1 evaluates in this process).
    scheduler : str, optional
        Dask scheduler address, or ``"local"`` for a local Dask cluster of ``workers``.
    attrs : dict, optional
        Extra attributes stored on the dataset.

    Returns
    -------
    xarray.Dataset
        Dimension ``sample``; inputs, outputs and provenance attributes (``fingerprint``,
        ``route``, the space).
    """
    check_route(route)
    X = np.asarray(X, dtype=float)
    if X.ndim != 2 or X.shape[1] != space.dimension or X.shape[0] < 1:
        raise ParameterError(f"sample must have shape (n >= 1, {space.dimension}), got {X.shape}")
    workers = (os.cpu_count() or 1) if workers is None else workers
    for name, v in (("chunk_size", chunk_size), ("workers", workers)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise ParameterError(f"{name} must be an integer >= 1, got {v!r}")
    fp = fingerprint(space, route, X)
    meta = provenance(route=route, fingerprint=fp, space=json.dumps(space.to_dict()),
                      n_samples=int(X.shape[0]), **(attrs or {}))
    n = X.shape[0]
    done = 0
    if store is not None:
        store = Path(store)
        if store.exists():
            done = _open_existing(store, fp)
            log.info("resuming %s after %d of %d samples", store, done, n)
    starts = list(range(done, n, chunk_size))
    chunks = [X[s:s + chunk_size] for s in starts]
    parts: list[xr.Dataset] = []
    with _mapper(workers, scheduler) as mapper:
        results = mapper(evaluate_chunk, [space.to_dict()] * len(chunks), chunks,
                         [route] * len(chunks))
        for s, Xc, out in zip(starts, chunks, results, strict=True):
            part = sample_dataset(space, Xc, out, start=s)
            if store is not None:
                part.attrs.update(meta, n_done=s)  # appending rewrites the attributes
                if s == 0:
                    part.to_zarr(store, mode="w", consolidated=False)
                else:
                    part.to_zarr(store, append_dim="sample", consolidated=False)
                _mark_done(store, s + len(Xc))
            else:
                parts.append(part)
    if store is not None:
        return xr.open_zarr(store, consolidated=False).load()
    ds = xr.concat(parts, dim="sample")
    ds.attrs.update(meta)
    return ds
