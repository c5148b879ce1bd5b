"""Writing uq datasets: netCDF (``.nc``, h5netcdf) or zarr (``.zarr``), chosen by the suffix."""

from __future__ import annotations

import warnings
from pathlib import Path

import xarray as xr

from ..parameters import ParameterError

__all__ = ["save_dataset"]


def save_dataset(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` to ``path`` (``.nc`` or ``.zarr``, replacing an existing file or store).

    Boolean variables are stored as int8 (netCDF has no boolean type), fixed-width strings
    as variable-length ones (the string type of the zarr v3 specification).
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".nc", ".zarr"):
        raise ParameterError(f"output {str(path)!r} must end in .nc or .zarr, got {suffix!r}")
    out = ds.copy()
    for name, var in out.variables.items():
        if var.dtype == bool:
            out[name] = var.astype("int8")
        elif var.dtype.kind == "U":
            out[name] = var.astype(object)
    path.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".nc":
        out.to_netcdf(path, engine="h5netcdf")
    else:
        with warnings.catch_warnings():  # consolidated: plain xr.open_zarr reads it silently
            warnings.filterwarnings("ignore", message="Consolidated metadata is currently not")
            out.to_zarr(path, mode="w", consolidated=True)
    return path
