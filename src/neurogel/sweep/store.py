"""The zarr store of a sweep: an xarray Dataset written block by block, resumable.

Layout (zarr format 3, readable with ``xarray.open_zarr(path)``): the coordinates of the
sweep's grid (one index coordinate per swept group, or ``point`` plus one coordinate per
listed group), and the data variables of its evaluator (:data:`VARIABLES` for the per-point
methods) and the ``done`` flags over the sweep's dimensions, chunked exactly as the engine's
blocks.  A block is written variable by variable and its ``done`` flags last; zarr writes
every chunk file atomically (temporary file and rename), so a sweep killed at any moment
leaves finished blocks complete and unfinished ones marked not done, and
:meth:`SweepStore.pending` lists exactly what is still to compute.  Every chunk of a written
block is stored, fill values included, so a block with a point marked done has a chunk file
in every data variable; :func:`open_store` and :func:`open_dataset` (through
:func:`check_store`) check that, and every array against the store's manifest
``sweep_arrays`` (dtype, shape, chunks and role of each array), and refuse a damaged store
naming the array; ``open_store(..., repair=True)`` recreates what is missing and marks the
lost blocks not done, for the sweep to compute again.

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
           "check_store", "fingerprint", "open_store", "sweep_spec"]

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
        """Store a finished block: every data variable, then its ``done`` flags (a write
        that fails leaves the block not done)."""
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
    ``lazy=False`` read into memory at once (no dask: faster for a small store).

    Raises
    ------
    StoreError
        A damaged store (:func:`check_store`), before anything is read.
    """
    import xarray as xr

    check_store(path)
    if lazy:
        return xr.open_zarr(Path(path))
    return xr.open_zarr(Path(path), chunks=None).load()


def open_store(path: str | Path | None, grid: SweepGrid, method: str,
               settings: dict[str, Any] | None = None, chunks: tuple[int, ...] | None = None,
               variables: dict[str, Variable] | None = None, repair: bool = False
               ) -> SweepStore:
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
    repair : bool, optional
        Repair a damaged store instead of refusing it: recreate its missing or inconsistent
        arrays and mark not done the blocks whose data are lost, which the sweep then
        computes again.

    Raises
    ------
    StoreError
        If ``path`` exists and is not a zarr store, not a sweep store, is corrupt, or was
        made for another sweep (the message lists what differs); or, without ``repair``,
        if an array is missing or inconsistent with the store's manifest, or a block marked
        done lacks a chunk file of its data (the message names the array).
    """
    spec = sweep_spec(grid, method, settings)
    variables = VARIABLES if variables is None else dict(variables)
    if path is not None and Path(path).exists():
        link = _first_link(Path(path))
        if link is not None:
            raise StoreError(f"store {str(path)!r} holds the symbolic link {str(link)!r}; "
                             "links are never followed: a store is written only in itself")
        return _reopen(Path(path), grid, spec, variables, repair)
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
    """A store of numpy arrays with the layout (and attributes) of a zarr one."""
    arrays = {name: np.full(grid.shape, fill, dtype=object if dtype is str else dtype)
              for name, (dtype, fill, _) in {**variables, "done": DONE}.items()}
    attrs = dict(_attributes(grid, spec, chunks),
                 sweep_arrays=_manifest(grid, spec, chunks, variables))
    return SweepStore(None, chunks, spec, variables, attrs, grid.coords(), arrays)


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
    """Write the attributes, coordinates and empty data variables of a new store, and its
    manifest (``sweep_arrays``: the dtype, shape and chunks of every array)."""
    group.attrs.update(_attributes(grid, spec, chunks))
    coords = grid.coords()
    for name in coords:
        _create_coordinate(group, name, coords[name])
    for name, variable in {**variables, "done": DONE}.items():
        _create_variable(group, name, variable, grid, chunks)
    group.attrs["sweep_arrays"] = {
        name: {"dtype": str(arr.dtype), "shape": list(arr.shape), "chunks": list(arr.chunks),
               "role": "coordinate" if name in coords else "done" if name == "done" else "data"}
        for name, arr in sorted(group.arrays())}


def _create_coordinate(group: Any, name: str, coord: tuple[Any, ...]) -> None:
    """Write one coordinate of :meth:`SweepGrid.coords` (one chunk, values at once)."""
    dim, values, *attrs = coord
    arr = group.create_array(name, shape=values.shape, dtype=values.dtype,
                             chunks=values.shape, overwrite=True,
                             dimension_names=dim if isinstance(dim, tuple) else (dim,),
                             attributes=attrs[0] if attrs else {})
    arr[...] = values


def _create_variable(group: Any, name: str, variable: Variable, grid: SweepGrid,
                     chunks: tuple[int, ...]) -> None:
    """Create one data variable (or ``done``) over the grid, filled with its fill value."""
    dtype, fill, attrs = variable
    extra = " ".join(n for n in grid.coords() if n not in grid.dims)
    attributes = dict(attrs, coordinates=extra) if extra else dict(attrs)
    group.create_array(name, shape=grid.shape, dtype=dtype, chunks=chunks, overwrite=True,
                       fill_value=fill, dimension_names=grid.dims, attributes=attributes)


def _open_sweep_group(path: Path, mode: str, refusals: tuple[str, str] = ("", "")
                      ) -> tuple[Any, dict[str, Any]]:
    """The zarr group of a sweep store and its attributes, read from its true (not the
    consolidated) metadata; a store zarr cannot read, or of another format, is refused
    (``refusals`` end the two messages)."""
    import zarr

    try:
        group = zarr.open_group(path, mode=mode, use_consolidated=False)
        attrs = dict(group.attrs)
    except Exception as exc:  # zarr raises several types for unreadable metadata
        raise StoreError(f"{str(path)!r} is not a readable zarr store ({type(exc).__name__}: "
                         f"{exc}){refusals[0]}") from None
    if attrs.get("neurogel_sweep_format") != FORMAT:
        raise StoreError(f"{str(path)!r} is not a neurogel sweep store (format "
                         f"{attrs.get('neurogel_sweep_format')!r}, expected {FORMAT!r})"
                         f"{refusals[1]}")
    return group, attrs


def _reopen(path: Path, grid: SweepGrid, spec: dict[str, Any],
            variables: dict[str, Variable], repair: bool = False) -> SweepStore:
    group, attrs = _open_sweep_group(path, "r+", ("; refusing to use it",
                                                  "; refusing to write into it"))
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
        manifest = _manifest(grid, spec, chunks, variables)
        damage = _damage(path, group, manifest, tuple(variables))
        if damage and not repair:
            raise StoreError(_damage_message(path, damage))
        if damage or attrs.get("sweep_arrays") != manifest:
            group.attrs["sweep_arrays"] = manifest
            _repair(path, group, grid, chunks, variables, damage)
            attrs = dict(group.attrs)
        arrays = {name: group[name].with_config({"write_empty_chunks": True})
                  for name in (*variables, "done")}
        store = SweepStore(path, chunks, spec, variables, attrs, {}, arrays)
        store.done_mask()
    except StoreError:
        raise
    except Exception as exc:
        raise StoreError(f"store {str(path)!r} is corrupt ({type(exc).__name__}: {exc}); "
                         "remove it and run the sweep again") from None
    return store


#: What is wrong in a store: array -> (what, blocks whose points are lost); the blocks are
#: chunk indices, or None for the whole array.
Damage = dict[str, tuple[str, list[tuple[int, ...]] | None]]


def _manifest(grid: SweepGrid, spec: dict[str, Any], chunks: tuple[int, ...],
              variables: dict[str, Variable]) -> dict[str, Any]:
    """The ``sweep_arrays`` manifest a store of this sweep has (built in memory)."""
    import zarr

    group = zarr.open_group(zarr.storage.MemoryStore(), mode="w", zarr_format=3)
    _fill(group, grid, spec, chunks, variables)
    return dict(group.attrs["sweep_arrays"])


def _damage(path: Path, group: Any, manifest: dict[str, Any], data: tuple[str, ...]
            ) -> Damage:
    """Check every array of ``manifest`` (present, with its dtype, shape and chunks) and,
    for each data variable among ``data``, the chunk file of every block with a point
    marked done (missing: that block's data are lost)."""
    found: Damage = {}
    present = dict(group.arrays())
    for name, want in manifest.items():
        arr = present.get(name)
        if arr is None:
            found[name] = ("is missing", None)
            continue
        have = {"dtype": str(arr.dtype), "shape": list(arr.shape), "chunks": list(arr.chunks)}
        wrong = [k for k in have if have[k] != want.get(k)]
        if wrong:
            what = "; ".join(f"{k} {have[k]} (expected {want.get(k)})" for k in wrong)
            found[name] = (f"has {what}", None)
    if "done" in found:
        return found
    done = np.asarray(present["done"][...], dtype=bool)
    chunks = tuple(present["done"].chunks)
    counts = (-(-n // c) for n, c in zip(done.shape, chunks, strict=True))
    blocks = [idx for idx in np.ndindex(*counts) if done[_block(idx, chunks)].any()]
    for name in data:
        if name in found:
            continue
        files = _chunk_files(path / name)
        lost = [idx for idx in blocks
                if present[name].metadata.encode_chunk_key(idx) not in files]
        if lost:
            found[name] = (f"lacks the chunk files of {len(lost)} of the {len(blocks)} "
                           "blocks marked done", lost)
    return found


def _block(index: tuple[int, ...], chunks: tuple[int, ...]) -> tuple[slice, ...]:
    """The slices of the block (chunk) at ``index``."""
    return tuple(slice(i * c, (i + 1) * c) for i, c in zip(index, chunks, strict=True))


def _chunk_files(folder: Path) -> set[str]:
    """Keys (``c/0/1``) of the chunk files written under an array's folder."""
    root = folder / "c"
    out: set[str] = set()
    for top, _, names in os.walk(root):
        rel = Path(top).relative_to(folder).as_posix()
        out.update(f"{rel}/{n}" for n in names)
    return out


def _damage_message(path: Path, damage: Damage) -> str:
    what = "; ".join(f"array {name!r} {text}" for name, (text, _) in sorted(damage.items()))
    return (f"store {str(path)!r} is damaged: {what}. Run the same neurogel sweep with "
            "--repair to recreate what is missing and recompute the lost points, or remove "
            "the store")


def _repair(path: Path, group: Any, grid: SweepGrid, chunks: tuple[int, ...],
            variables: dict[str, Variable], damage: Damage) -> None:
    """Recreate the missing or inconsistent arrays (coordinates with their values, data
    variables with their fill value) and mark not done the blocks whose data are lost
    (every block for a recreated data variable); then consolidate the metadata again."""
    import zarr

    coords = grid.coords()
    lost: set[tuple[int, ...]] = set()
    whole = False
    for name, (_, blocks) in damage.items():
        if name in coords:
            _create_coordinate(group, name, coords[name])
        elif blocks is None:
            _create_variable(group, name, {**variables, "done": DONE}[name], grid, chunks)
            whole = True
        else:
            lost.update(blocks)
    done = group["done"].with_config({"write_empty_chunks": True})
    if whole:
        done[...] = False
    for idx in sorted(lost):
        done[_block(idx, chunks)] = False
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Consolidated metadata is currently not")
        zarr.consolidate_metadata(path)


def check_store(path: str | Path) -> None:
    """Refuse, with :class:`StoreError` naming the array and what is wrong, a sweep store
    whose arrays are missing or inconsistent with its manifest (``sweep_arrays``), or
    whose blocks marked done lack a chunk file of their data."""
    path = Path(path)
    group, attrs = _open_sweep_group(path, "r")
    manifest = attrs.get("sweep_arrays")
    if not isinstance(manifest, dict) or "done" not in manifest:
        raise StoreError(f"store {str(path)!r} has no manifest of its arrays (sweep_arrays); "
                         "run the same neurogel sweep with --repair to write it")
    data = tuple(n for n, m in manifest.items() if m.get("role") == "data")
    damage = _damage(path, group, manifest, data)
    if damage:
        raise StoreError(_damage_message(path, damage))
