"""The CF conventions of every netCDF and zarr file neurogel writes, and the one writer.

:func:`conform` gives a dataset the form the CF conventions (version :data:`CONVENTIONS`) ask
for: ``units`` (UDUNITS strings, ``"1"`` for a dimensionless number) and ``long_name`` on
every variable and coordinate, booleans as ``int8`` flags with ``flag_values`` and
``flag_meanings``, global attributes that netCDF can store (booleans as 0/1, no ``None``) and
the ``Conventions`` attribute.  :func:`write_dataset` writes the result to netCDF (``.nc``,
h5netcdf) or zarr (``.zarr``, consolidated metadata), which plain ``xarray.open_dataset`` /
``xarray.open_zarr`` read without warnings.

CF gives units to variables only.  A global attribute that holds a dimensional value names
its unit in its name (:func:`unit_attributes`): ``<name>_dimensionless`` is the value in the
scales of Eq. (15), always written, and in a file in physical units ``<name>_<unit>`` is the
same value in :data:`neurogel.units.DISPLAY_UNITS`, the unit spelled for a name (``um``,
``h``, ``um_per_h``, ``Pa``; a rate ``per_h``): ``length_um = 128.5`` beside
``length_dimensionless = 287.4``.  The attribute ``units_system`` says which kind of file it
is, and a physical file carries the scales it used (``length_scale_um``, ...).
"""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from .parameters import ParameterError
from .results import STATE_CODES
from .units import DISPLAY_UNITS

if TYPE_CHECKING:
    from .physical import Scales

__all__ = ["CONVENTIONS", "attribute_name", "conform", "flag_attributes", "split_mixed_units",
           "state_flags", "unit_attributes", "unit_spelling", "write_dataset"]

#: The version of the CF conventions the files follow.
CONVENTIONS = "CF-1.10"


#: Kinds of dimensional values: those of :data:`neurogel.units.DISPLAY_UNITS` and a rate
#: (per time, in 1/h).
RATE = "rate"


def _unit(kind: str) -> str:
    return "1/h" if kind == RATE else DISPLAY_UNITS[kind]


def flag_attributes(values: Any, meanings: Any) -> dict[str, Any]:
    """CF attributes of a flag variable: ``flag_values`` an ``int8`` array (numbers, never a
    string) and ``flag_meanings`` the blank-separated words, one per value.

    Examples
    --------
    >>> out = flag_attributes([0, 1], ["false", "true"])
    >>> out["flag_values"].tolist(), out["flag_meanings"], out["units"]
    ([0, 1], 'false true', '1')
    """
    codes = np.asarray(list(values), dtype=np.int8)
    words = [str(m) for m in meanings]
    if codes.size != len(words) or any(not w or " " in w for w in words):
        raise ValueError(f"one single-word meaning per flag value: {codes.tolist()} {words}")
    return {"units": "1", "flag_values": codes, "flag_meanings": " ".join(words)}


def state_flags() -> dict[str, Any]:
    """CF flag attributes of a state variable stored as the codes of
    :data:`neurogel.results.STATE_CODES` (collapse 0, static 1, motile 2, ...).

    Examples
    --------
    >>> f = state_flags()
    >>> f["flag_values"].tolist()[:3], f["flag_meanings"].split()[:3]
    ([0, 1, 2], ['collapse', 'static', 'motile'])
    """
    ordered = sorted(STATE_CODES.items(), key=lambda kv: kv[1])
    return flag_attributes([c for _, c in ordered], [s.value for s, _ in ordered])


def unit_spelling(unit: str) -> str:
    """The one UDUNITS spelling of ``unit`` in neurogel's files: a negative power written as
    a quotient (``um h-1`` and ``um.h-1`` are ``um/h``, ``h-1`` is ``1/h``), the spelling of
    :data:`neurogel.units.DISPLAY_UNITS`; any other unit is returned as it is.

    Examples
    --------
    >>> unit_spelling("um h-1"), unit_spelling("h-1"), unit_spelling("Pa")
    ('um/h', '1/h', 'Pa')
    """
    factors = unit.replace(".", " ").split()
    if not factors or not any(f.endswith("-1") for f in factors):
        return unit
    up = [f for f in factors if not f.endswith("-1")]
    down = [f[:-2] for f in factors if f.endswith("-1")]
    return "/".join([" ".join(up) or "1", *down])


def attribute_name(name: str, unit: str) -> str:
    """The global attribute (or JSON key) of ``name`` in ``unit`` (``"1"``: in the scales
    of Eq. (15)); products and powers are spelled with ``_`` and digits.

    Examples
    --------
    >>> attribute_name("velocity", "um/h"), attribute_name("length", "1")
    ('velocity_um_per_h', 'length_dimensionless')
    >>> attribute_name("rate", "1/h"), attribute_name("zeta_c", "Pa*s/m**2")
    ('rate_per_h', 'zeta_c_Pa_s_per_m2')
    """
    if unit in ("1", "dimensionless"):
        return f"{name}_dimensionless"
    unit = unit.replace("**", "").replace("^", "").replace("*", "_")
    if unit.startswith("1/"):
        return f"{name}_per_{unit[2:]}"
    return f"{name}_{unit.replace('/', '_per_')}"


def unit_attributes(values: dict[str, tuple[str, Any]], scales: Scales | None
                    ) -> dict[str, Any]:
    """Global attributes of dimensional values ``name -> (kind, dimensionless value)``.

    Each value is written as ``<name>_dimensionless`` and, with ``scales`` (a file in
    physical units), as ``<name>_<unit>`` (:func:`attribute_name`) too; ``units_system``
    names the kind of file and a physical one gets the scales themselves.  A value that is
    not a number (``"auto"``) is written as it is under both names.

    Examples
    --------
    >>> from neurogel.parameters import PAPER_DEFAULTS
    >>> from neurogel.physical import Scales
    >>> out = unit_attributes({"length": ("length", 2.0)}, Scales.at(PAPER_DEFAULTS))
    >>> out["length_dimensionless"], round(out["length_um"], 4), out["units_system"]
    (2.0, 0.8944, 'physical')
    >>> unit_attributes({"t_end": ("time", 5.0)}, None)
    {'units_system': 'dimensionless', 't_end_dimensionless': 5.0}
    """
    out: dict[str, Any] = {"units_system": "dimensionless" if scales is None else "physical"}
    if scales is not None:
        for kind in ("length", "time", "velocity", "stress"):
            out[attribute_name(f"{kind}_scale", DISPLAY_UNITS[kind])] = scales.value(kind, 1.0)
    for name, (kind, value) in values.items():
        out[attribute_name(name, "1")] = value
        if scales is not None:
            number = isinstance(value, int | float | np.number) and not isinstance(value, bool)
            physical = value
            if number:
                physical = (float(value) / scales.value("time", 1.0) if kind == RATE
                            else scales.value(kind, float(value)))
            out[attribute_name(name, _unit(kind))] = physical
    return out


def split_mixed_units(ds: xr.Dataset) -> xr.Dataset:
    """One variable per label where the unit changes along a dimension.

    A dimension ``d`` with a text coordinate ``d_unit`` (one unit per label, e.g. the fitted
    parameters ``parameter`` with ``parameter_unit``) makes every numeric variable along
    ``d`` that has no ``units`` of its own into one variable ``<name>_<label>`` per label,
    with that label's unit: CF gives a variable a single unit.

    Examples
    --------
    >>> ds = xr.Dataset({"value": ("parameter", [90.0, 7.0])},
    ...                 coords={"parameter": ["chi_cbar", "L"],
    ...                         "parameter_unit": ("parameter", ["Pa", "um"])})
    >>> out = split_mixed_units(ds)
    >>> out.value_chi_cbar.attrs["units"], float(out.value_L), "value" in out
    ('Pa', 7.0, False)
    """
    out = ds.copy()
    for dim in list(ds.dims):
        unit_name = f"{dim}_unit"
        if unit_name not in ds.coords or ds.coords[unit_name].dims != (dim,):
            continue
        labels = [str(v) for v in ds.coords[dim].values] if dim in ds.coords \
            else [str(i) for i in range(ds.sizes[dim])]
        units = [str(u) for u in ds.coords[unit_name].values]
        for name in list(ds.data_vars):
            var = ds[name]
            if dim not in var.dims or var.dtype.kind not in "iufc" or "units" in var.attrs:
                continue
            for i, (label, unit) in enumerate(zip(labels, units, strict=True)):
                attrs = {**var.attrs, "units": unit,
                         "long_name": f"{var.attrs.get('long_name', name)}: {label}"}
                out[f"{name}_{label}"] = var.isel({dim: i}, drop=True).assign_attrs(attrs)
            out = out.drop_vars(name)
    return out


def conform(ds: xr.Dataset) -> xr.Dataset:
    """A copy of ``ds`` in CF form; an error names a numeric variable without ``units``.

    A variable without ``long_name`` gets its name with spaces; text variables need no units;
    units are spelled one way (:func:`unit_spelling`).

    Examples
    --------
    >>> ds = xr.Dataset({"ok": ("x", np.array([True, False]), {"units": "1"})})
    >>> out = conform(ds)
    >>> str(out.ok.dtype), out.ok.attrs["flag_meanings"], out.attrs["Conventions"]
    ('int8', 'false true', 'CF-1.10')
    """
    out = split_mixed_units(ds)
    for name in list(out.variables):
        attrs = dict(out.variables[name].attrs)
        if out.variables[name].dtype == bool:
            out[name] = out.variables[name].astype("int8")
            attrs.update(flag_attributes([0, 1], ["false", "true"]))
        elif out.variables[name].dtype.kind == "U":  # variable-length strings (zarr v3 type)
            out[name] = out.variables[name].astype(object)
        var = out.variables[name]
        if var.dtype.kind in "iufc" and "units" not in attrs:
            raise ParameterError(f"variable {name!r} has no 'units' attribute")
        if isinstance(attrs.get("units"), str):
            attrs["units"] = unit_spelling(attrs["units"])
        attrs.setdefault("long_name", str(name).replace("_", " "))
        var.attrs = {k: _attribute(v) for k, v in attrs.items() if v is not None}
    out.attrs = {k: _attribute(v) for k, v in ds.attrs.items() if v is not None}
    out.attrs["Conventions"] = CONVENTIONS
    return out


def _attribute(value: Any) -> Any:
    """An attribute value netCDF stores: booleans as 0/1 (int8)."""
    if isinstance(value, bool | np.bool_):
        return np.int8(bool(value))
    return value


def write_dataset(ds: xr.Dataset, path: str | Path) -> Path:
    """Write ``ds`` in CF form (:func:`conform`) to ``.nc`` (netCDF 4 through h5netcdf) or
    ``.zarr`` (consolidated metadata), chosen by the suffix; returns the path.

    zarr's notice that consolidated metadata is not yet part of its format 3 specification is
    silenced here, where it would only be noise.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".nc", ".zarr"):
        raise ParameterError(f"output {str(path)!r} must end in .nc or .zarr, got {suffix!r}")
    out = conform(ds)
    path.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".nc":
        out.to_netcdf(path, engine="h5netcdf")
    else:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="Consolidated metadata is currently not")
            out.to_zarr(path, mode="w", consolidated=True)
    return path
