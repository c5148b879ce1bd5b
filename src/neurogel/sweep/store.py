"""The zarr store of a sweep: an xarray Dataset written block by block, resumable.

Layout (zarr format 3, readable with ``xarray.open_zarr(path)``): the coordinates of the
sweep's grid (one index coordinate per swept group, or ``point`` plus one coordinate per
listed group), and the data variables of its evaluator (:data:`VARIABLES` for the per-point
methods) and the ``done`` flags over the sweep's dimensions, chunked exactly as the engine's
blocks.  A block is written variable by variable and its ``done`` flags last; zarr writes
every chunk file atomically (temporary file and rename), so a sweep killed at any moment
leaves finished blocks complete and unfinished ones marked not done, and
:meth:`SweepStore.pending` lists exactly what is still to compute.

The store's attributes hold the provenance (:func:`neurogel.results.provenance`), the sweep's
canonical description (``sweep_spec``, JSON) and its SHA-256 ``sweep_fingerprint``.
:func:`open_store` refuses, with :class:`StoreError`, a store made with other parameters or
settings, a foreign zarr store, and a corrupt one; it never mixes results.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._version import __version__
from ..cf import CONVENTIONS
from ..limits import CHUNK_POINTS
from ..results import provenance
from .grid import Region, SweepGrid

__all__ = ["CHUNK_POINTS", "DONE", "FORMAT", "VARIABLES", "StoreError", "SweepStore", "Variable",
           "fingerprint", "open_store", "sweep_spec"]

#: Format tag written into every sweep store.
FORMAT = "neurogel-sweep/1"

#: A stored variable: (dtype, fill value, attributes); dtype ``str`` for text.
Variable = tuple[Any, Any, dict[str, Any]]

#: Data variables of a sweep of the per-point methods: name -> :data:`Variable`.
VARIABLES: dict[str, Variable] = {
    "state": (str, "", {"long_name": "state of the axoplasm",
                        "values": "collapse static motile undecided failed"}),
    "length": ("f8", np.nan, {"long_name": "static length l in units of sqrt(eta/zeta_mu) "
                              "(0 collapse, inf motile)", "units": "1"}),
    "velocity": ("f8", np.nan, {"long_name": "steady tip velocity V in units of "
                                "E/sqrt(eta zeta_mu)", "units": "1"}),
    "Q_mu": ("f8", np.nan, {"long_name": "microtubule stall load Q_mu", "units": "1"}),
    "Q_s": ("f8", np.nan, {"long_name": "stalling threshold Q_s", "units": "1"}),
    "Q_gc": ("f8", np.nan, {"long_name": "growth-cone stall load Q_gc", "units": "1"}),
    "status": ("i1", 0, {"long_name": "solver status (neurogel.results.Status)",
                         "units": "1"}),
    "message": (str, "", {"long_name": "solver message"}),
    "wall_time": ("f8", np.nan, {"long_name": "wall time of the point", "units": "s"}),
}

#: The flags, in every store, of the points computed and stored.
DONE: Variable = (bool, False, {"long_name": "point computed and stored"})



class StoreError(ValueError):
    """A store that cannot be used for this sweep: foreign, corrupt, or made differently."""


def sweep_spec(grid: SweepGrid, method: str, settings: dict[str, Any] | None = None
               ) -> dict[str, Any]:
    """Canonical description of a sweep: what it covers, how, and with which code version."""
    return {"format": FORMAT, "grid": grid.to_dict(), "method": method,
            "settings": dict(sorted((settings or {}).items())),
            "neurogel_version": __version__}


def fingerprint(spec: dict[str, Any]) -> str:
    """SHA-256 of the canonical JSON of ``spec``.

    Examples
    --------
    >>> len(fingerprint({"method": "eps0"}))
    64
    """
    text = json.dumps(spec, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _differences(old: dict[str, Any], new: dict[str, Any]) -> list[str]:
    out = []
    for key in sorted(set(old) | set(new)):
        if old.get(key) != new.get(key):
            if key == "grid":
                out.append(f"grid (store: {_short(old.get(key))}; now: {_short(new.get(key))})")
            else:
                out.append(f"{key} (store: {old.get(key)!r}; now: {new.get(key)!r})")
    return out


def _short(grid: Any) -> str:
    if not isinstance(grid, dict):
        return repr(grid)
    base = grid.get("base")
    if grid.get("kind") == "grid":
        axes = ", ".join(f"{ax['name']}[{len(ax['values'])}]" for ax in grid.get("axes", []))
        return f"axes {axes}, base {base}"
    if grid.get("kind") == "points":
        return f"points {sorted(grid.get('columns', {}))}, base {base}"
    return json.dumps(grid, sort_keys=True)[:200]


@dataclass
class SweepStore:
    """An open sweep store: its path, block shape, variables, attributes and arrays.

    The arrays are those of the zarr group at ``path`` (opened for writing), or, for a
    store in memory (``path`` None), numpy arrays of the same layout, beside the grid's
    coordinates (``coords``; empty for a zarr store, which holds them itself).
    """

    path: Path | None
    chunks: tuple[int, ...]
    spec: dict[str, Any]
    variables: dict[str, Variable]
    attrs: dict[str, Any]
    coords: dict[str, Any]
    arrays: dict[str, Any]

    def done_mask(self) -> np.ndarray:
        """Boolean array of the points already computed (one byte per point)."""
        return np.asarray(self.arrays["done"][...], dtype=bool)

    def pending(self, grid: SweepGrid) -> list[Region]:
        """Regions of the blocks that have at least one point not yet done."""
        done = self.done_mask()
        return [r for r in grid.blocks(self.chunks)
                if not done[tuple(slice(a, b) for a, b in r)].all()]

    def write(self, region: Region, arrays: dict[str, np.ndarray]) -> None:
        """Store a finished block: every data variable, then its ``done`` flags."""
        sl = tuple(slice(a, b) for a, b in region)
        for name, (dtype, _, _) in self.variables.items():
            values = arrays[name]
            if dtype is str:
                values = np.asarray(values, dtype=object)
            self.arrays[name][sl] = values
        self.arrays["done"][sl] = np.ones(tuple(b - a for a, b in region), dtype=bool)

    def open_dataset(self, lazy: bool = True) -> Any:
        """The store as an :class:`xarray.Dataset` (see :func:`open_dataset`)."""
        if self.path is not None:
            return open_dataset(self.path, lazy)
        import xarray as xr

        dims = tuple(self.attrs["sweep_dims"])
        return xr.Dataset(
            {name: (dims, self.arrays[name], attrs) for name, (_, _, attrs)
             in {**self.variables, "done": DONE}.items()},
            coords={name: (dim, values, *attrs) for name, (dim, values, *attrs)
                    in self.coords.items()}, attrs=self.attrs)


def open_dataset(path: str | Path, lazy: bool = True) -> Any:
    """Open a sweep store with xarray: lazily (dask-backed, nothing loaded), or with
    ``lazy=False`` read into memory at once (no dask: faster for a small store)."""
    import xarray as xr

    if lazy:
        return xr.open_zarr(Path(path))
    return xr.open_zarr(Path(path), chunks=None).load()


def open_store(path: str | Path | None, grid: SweepGrid, method: str,
               settings: dict[str, Any] | None = None, chunks: tuple[int, ...] | None = None,
               variables: dict[str, Variable] | None = None) -> SweepStore:
    """Create the store of a sweep, or reopen it to resume.

    Parameters
    ----------
    path : str or Path or None
        Directory of the zarr store; None keeps the store in memory (nothing to resume).
    grid : SweepGrid
        What the sweep covers.
    method : str
        Name of the sweep method (of its evaluator).
    settings : dict, optional
        Any further setting that changes the results (part of the fingerprint).
    chunks : tuple of int, optional
        Block shape for a new store (default ``grid.default_chunks(CHUNK_POINTS)``); an
        existing store keeps its own.
    variables : dict, optional
        The evaluator's variables (default :data:`VARIABLES`); the store adds ``done``.

    Raises
    ------
    StoreError
        If ``path`` exists and is not a zarr store, not a sweep store, is corrupt, or was
        made for another sweep (the message lists what differs).
    """
    spec = sweep_spec(grid, method, settings)
    variables = VARIABLES if variables is None else dict(variables)
    if path is not None and Path(path).exists():
        link = _first_link(Path(path))
        if link is not None:
            raise StoreError(f"store {str(path)!r} holds the symbolic link {str(link)!r}; "
                             "links are never followed: a store is written only in itself")
        return _reopen(Path(path), grid, spec, variables)
    chunks = tuple(chunks) if chunks is not None else grid.default_chunks(CHUNK_POINTS)
    if len(chunks) != len(grid.shape) or min(chunks) < 1:
        raise StoreError(f"chunks must be {len(grid.shape)} positive integers, got {chunks}")
    if path is None:
        return _in_memory(grid, spec, chunks, variables)
    _create(Path(path), grid, spec, chunks, variables)
    return _reopen(Path(path), grid, spec, variables)


def _first_link(folder: Path) -> Path | None:
    """The first symbolic link found inside ``folder`` (never followed), or None."""
    with os.scandir(folder) as entries:
        for entry in entries:
            if entry.is_symlink():
                return Path(entry.path)
            if entry.is_dir(follow_symlinks=False):
                found = _first_link(Path(entry.path))
                if found is not None:
                    return found
    return None


def _attributes(grid: SweepGrid, spec: dict[str, Any], chunks: tuple[int, ...]
                ) -> dict[str, Any]:
    """The store's attributes: provenance, format, fingerprint, description and layout."""
    return provenance(Conventions=CONVENTIONS, method=spec["method"],
                      neurogel_sweep_format=FORMAT,
                      sweep_fingerprint=fingerprint(spec),
                      sweep_spec=json.dumps(spec, sort_keys=True), sweep_chunks=list(chunks),
                      sweep_dims=list(grid.dims))


def _in_memory(grid: SweepGrid, spec: dict[str, Any], chunks: tuple[int, ...],
               variables: dict[str, Variable]) -> SweepStore:
    """A store of numpy arrays with the layout of a zarr one."""
    arrays = {name: np.full(grid.shape, fill, dtype=object if dtype is str else dtype)
              for name, (dtype, fill, _) in {**variables, "done": DONE}.items()}
    return SweepStore(None, chunks, spec, variables, _attributes(grid, spec, chunks),
                      grid.coords(), arrays)


def _create(path: Path, grid: SweepGrid, spec: dict[str, Any],
            chunks: tuple[int, ...], variables: dict[str, Variable]) -> None:
    """Build the store in a temporary directory and rename it into place (atomic)."""
    import zarr

    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    if tmp.exists():
        shutil.rmtree(tmp)
    try:
        _fill(zarr.open_group(tmp, mode="w-", zarr_format=3), grid, spec, chunks, variables)
        with warnings.catch_warnings():  # the metadata never change after this: xr.open_zarr
            warnings.filterwarnings("ignore", message="Consolidated metadata is currently not")
            zarr.consolidate_metadata(tmp)  # reads the consolidated copy without a warning
        os.replace(tmp, path)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _fill(group: Any, grid: SweepGrid, spec: dict[str, Any], chunks: tuple[int, ...],
          variables: dict[str, Variable]) -> None:
    """Write the attributes, coordinates and empty data variables of a new store."""
    group.attrs.update(_attributes(grid, spec, chunks))
    coords = grid.coords()
    for name, (dim, values, *attrs) in coords.items():
        arr = group.create_array(name, shape=values.shape, dtype=values.dtype,
                                 chunks=values.shape,
                                 dimension_names=dim if isinstance(dim, tuple) else (dim,),
                                 attributes=attrs[0] if attrs else {})
        arr[...] = values
    extra = " ".join(n for n in coords if n not in grid.dims)
    for name, (dtype, fill, attrs) in {**variables, "done": DONE}.items():
        attributes = dict(attrs, coordinates=extra) if extra else dict(attrs)
        group.create_array(name, shape=grid.shape, dtype=dtype, chunks=chunks,
                           fill_value=fill, dimension_names=grid.dims, attributes=attributes)


def _reopen(path: Path, grid: SweepGrid, spec: dict[str, Any],
            variables: dict[str, Variable]) -> SweepStore:
    import zarr

    try:
        group = zarr.open_group(path, mode="r+", use_consolidated=False)  # the true metadata
        attrs = dict(group.attrs)
    except Exception as exc:  # zarr raises several types for unreadable metadata
        raise StoreError(f"{str(path)!r} is not a readable zarr store ({type(exc).__name__}: "
                         f"{exc}); refusing to use it") from None
    if attrs.get("neurogel_sweep_format") != FORMAT:
        raise StoreError(f"{str(path)!r} is not a neurogel sweep store (format "
                         f"{attrs.get('neurogel_sweep_format')!r}, expected {FORMAT!r}); "
                         "refusing to write into it")
    if attrs.get("sweep_fingerprint") != fingerprint(spec):
        try:
            old = json.loads(attrs.get("sweep_spec", "{}"))
        except json.JSONDecodeError:
            old = {}
        diff = "; ".join(_differences(old, spec)) or "its fingerprint"
        raise StoreError(f"store {str(path)!r} was made with other parameters or settings, "
                         f"differing in: {diff}. Refusing to mix results: use another --store "
                         "or remove this one.")
    try:
        chunks = tuple(int(c) for c in attrs["sweep_chunks"])
        arrays = {name: group[name] for name in (*variables, "done")}
        for name, arr in arrays.items():
            if tuple(arr.shape) != grid.shape or tuple(arr.chunks) != chunks:
                raise StoreError(f"variable {name!r} has shape {arr.shape} and chunks "
                                 f"{arr.chunks}, expected {grid.shape} and {chunks}")
        store = SweepStore(path, chunks, spec, variables, attrs, {}, arrays)
        store.done_mask()
    except StoreError as exc:
        raise StoreError(f"store {str(path)!r} is corrupt: {exc}") from None
    except Exception as exc:
        raise StoreError(f"store {str(path)!r} is corrupt ({type(exc).__name__}: {exc}); "
                         "remove it and run the sweep again") from None
    return store
