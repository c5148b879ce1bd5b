"""Every file the commands write follows CF the same way: the ``Conventions`` attribute, one
UDUNITS spelling per unit across files (neurogel.cf.unit_spelling) and flag values as
numbers (neurogel.cf.flag_attributes)."""

from __future__ import annotations

import numpy as np
import pint
import pytest
import xarray as xr
from typer.testing import CliRunner

from neurogel.cf import CONVENTIONS, flag_attributes, state_flags, unit_spelling
from neurogel.cli.main import app
from neurogel.results import STATE_CODES

runner = CliRunner()

PROTOCOL = """
name = "wash-in"
duration = "2 h"
[run]
save_every = "0.5 h"
n_cells = 16
[[events]]
drug = "blebbistatin"
dose = 1.0
at = "1 h"
"""


def _write_every_file(tmp_path) -> dict[str, xr.Dataset]:
    (tmp_path / "p.toml").write_text(PROTOCOL)
    commands = {
        "simulate.nc": ["simulate", "--Q", "0.1", "--n-cells", "16"],
        "protocol.nc": ["protocol", str(tmp_path / "p.toml")],
        "dose_response.nc": ["treat", "--drug", "taxol", "--dose-response", "--n-doses", "5",
                             "--route", "metamodel"],
        "uq.nc": ["uq", "--n", "16", "--route", "metamodel", "--workers", "1"],
        "sobol.nc": ["sensitivity", "--n", "4", "--vary", "E", "--route", "metamodel",
                     "--workers", "1"],
    }
    for name, args in commands.items():
        result = runner.invoke(app, [*args, "--out", str(tmp_path / name)])
        assert result.exit_code == 0, (name, result.output)
    stores = {"sweep.zarr": ["sweep", "--route", "eps0", "--grid", "Q=0.04,0.05", "--workers",
                             "1", "--quiet"],
              "uq_sample.zarr": ["uq", "--n", "8", "--route", "metamodel", "--workers", "1"]}
    for name, args in stores.items():
        result = runner.invoke(app, [*args, "--store", str(tmp_path / name)])
        assert result.exit_code == 0, (name, result.output)
    files = {n: xr.open_dataset(tmp_path / n, engine="h5netcdf", decode_cf=False)
             for n in commands}
    files.update({n: xr.open_zarr(tmp_path / n, decode_cf=False) for n in stores})
    return files


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    out = _write_every_file(tmp_path_factory.mktemp("files"))
    yield out
    for ds in out.values():
        ds.close()


def test_every_file_names_its_conventions(files):
    assert {n: ds.attrs.get("Conventions") for n, ds in files.items()} == dict.fromkeys(
        files, CONVENTIONS)


def test_one_spelling_per_unit_across_the_files(files):
    """Two spellings of one unit (same dimension and scale, e.g. ``um/h`` and ``um h-1``)
    never occur, and every spelling is the one of cf.unit_spelling."""
    ureg = pint.UnitRegistry()
    spellings: dict[tuple, set[str]] = {}
    for name, ds in files.items():
        for var in ds.variables.values():
            unit = var.attrs.get("units")
            if not isinstance(unit, str):
                continue
            assert unit == unit_spelling(unit), (name, var.name, unit)
            q = ureg.Quantity(1.0, "dimensionless" if unit == "1" else unit).to_base_units()
            key = (round(float(q.magnitude), 12), str(q.dimensionality))
            spellings.setdefault(key, set()).add(unit)
    assert {k: v for k, v in spellings.items() if len(v) > 1} == {}
    assert {"um", "um/h", "h", "1"} <= set().union(*spellings.values())


def test_flag_values_are_numbers_with_one_meaning_each(files):
    flagged = 0
    for name, ds in files.items():
        for var in ds.variables.values():
            if "flag_values" not in var.attrs:
                continue
            values = np.asarray(var.attrs["flag_values"])
            assert values.dtype.kind in "iu", (name, var.name, values)
            assert values.size == len(var.attrs["flag_meanings"].split())
            flagged += 1
    assert flagged >= 4   # protocol, dose-response and uq sample state; sensitivity's valid
    for name in ("protocol.nc", "dose_response.nc", "uq_sample.zarr"):
        state = files[name]["state"].attrs
        assert np.asarray(state["flag_values"]).tolist() == list(STATE_CODES.values())
        assert state["flag_meanings"].split() == [s.value for s in STATE_CODES]


def test_the_one_builder_of_flags_and_spellings():
    f = state_flags()
    assert f["flag_values"].dtype == np.int8 and f["units"] == "1"
    assert dict(zip(f["flag_meanings"].split(), f["flag_values"].tolist(), strict=True)) == {
        s.value: c for s, c in STATE_CODES.items()}
    with pytest.raises(ValueError):
        flag_attributes([0, 1], ["one meaning"])
    assert [unit_spelling(u) for u in ("um h-1", "um.h-1", "h-1", "m s-1", "Pa s", "um/h")] == [
        "um/h", "um/h", "1/h", "m/s", "Pa s", "um/h"]
