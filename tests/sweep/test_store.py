"""The zarr store: layout, fingerprint refusal, foreign and corrupt stores."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
import zarr

from neurogel.parameters import Dimensionless
from neurogel.sweep.engine import BlockTask, evaluate_block
from neurogel.sweep.grid import Grid, Points, parse_axis
from neurogel.sweep.store import FORMAT, StoreError, open_dataset, open_store


def make_grid(**base) -> Grid:
    return Grid(Dimensionless(Qmu=0.0, **base),
                (parse_axis("Q=-0.01:0.05:7"), parse_axis("eps=1e-3:10:3:log")))


def test_new_store_layout_and_provenance(tmp_path):
    g = make_grid()
    st = open_store(tmp_path / "s.zarr", g, "metamodel", chunks=(7, 1))
    assert st.chunks == (7, 1) and len(st.pending(g)) == 3 and not st.done_mask().any()
    ds = open_dataset(st.path)
    assert ds["state"].dims == ("Q", "eps") and ds["eps"].attrs["scale"] == "log"
    np.testing.assert_array_equal(ds["Q"].values, np.array(g.axes[0].values))
    assert ds.attrs["neurogel_sweep_format"] == FORMAT and ds.attrs["method"] == "metamodel"
    spec = json.loads(ds.attrs["sweep_spec"])
    assert spec["grid"]["base"]["a"] == 0.1 and "Q" not in spec["grid"]["base"]
    assert not list(tmp_path.glob(".*tmp*")), "the temporary build directory must be gone"


def test_written_block_reads_back_and_is_done(tmp_path):
    g = make_grid()
    st = open_store(tmp_path / "s.zarr", g, "metamodel", chunks=(7, 1))
    region = ((0, 7), (1, 2))
    _, arrays = evaluate_block(BlockTask(region, g.block(region), "metamodel"))
    st.write(region, arrays)
    assert [r for r in st.pending(g)] == [((0, 7), (0, 1)), ((0, 7), (2, 3))]
    ds = open_dataset(st.path).load()
    np.testing.assert_array_equal(ds["state"].values[:, 1].astype(object), arrays["state"][:, 0])
    assert ds["done"].values[:, 1].all() and not ds["done"].values[:, 0].any()
    assert np.isnan(ds["length"].values[:, 0]).all()


def test_points_store(tmp_path):
    pts = Points(Dimensionless(), {"Q": (0.0, 0.04, 0.1), "eps": (1e-3, 1.0, 10.0)})
    st = open_store(tmp_path / "p.zarr", pts, "eps0", chunks=(2,))
    ds = open_dataset(st.path)
    assert ds["state"].dims == ("point",) and set(ds.coords) == {"point", "Q", "eps"}
    assert len(st.pending(pts)) == 2


@pytest.mark.parametrize("change, fragment", [
    (dict(method="eps0"), "method"),
    (dict(base=dict(a=0.2)), "grid"),
    (dict(settings={"rtol": 1e-6}), "settings"),
])
def test_store_of_another_sweep_is_refused(tmp_path, change, fragment):
    path = tmp_path / "s.zarr"
    open_store(path, make_grid(), "metamodel")
    g = make_grid(**change.get("base", {}))
    with pytest.raises(StoreError, match=f"other parameters or settings.*{fragment}"):
        open_store(path, g, change.get("method", "metamodel"), change.get("settings"))


def test_other_axis_values_are_refused(tmp_path):
    path = tmp_path / "s.zarr"
    open_store(path, make_grid(), "metamodel")
    g = Grid(Dimensionless(Qmu=0.0), (parse_axis("Q=-0.01:0.05:8"),
                                      parse_axis("eps=1e-3:10:3:log")))
    with pytest.raises(StoreError, match=r"Q\[7\].*Q\[8\]"):
        open_store(path, g, "metamodel")


def test_foreign_and_non_zarr_directories_are_refused(tmp_path):
    foreign = tmp_path / "foreign.zarr"
    xr.Dataset({"x": ("i", np.arange(3))}).to_zarr(foreign, consolidated=False)
    with pytest.raises(StoreError, match="not a neurogel sweep store"):
        open_store(foreign, make_grid(), "metamodel")
    plain = tmp_path / "plain"
    plain.mkdir()
    (plain / "notes.txt").write_text("hello")
    with pytest.raises(StoreError, match="not a readable zarr store"):
        open_store(plain, make_grid(), "metamodel")


def test_corrupt_metadata_is_refused(tmp_path):
    path = tmp_path / "s.zarr"
    open_store(path, make_grid(), "metamodel")
    (path / "zarr.json").write_text("{ this is not json")
    with pytest.raises(StoreError, match="not a readable zarr store"):
        open_store(path, make_grid(), "metamodel")


def test_corrupt_chunk_or_wrong_shape_is_refused(tmp_path):
    g = make_grid()
    path = tmp_path / "s.zarr"
    st = open_store(path, g, "metamodel", chunks=(7, 1))
    region = ((0, 7), (0, 1))
    st.write(region, evaluate_block(BlockTask(region, g.block(region), "metamodel"))[1])
    chunk = next((path / "done").rglob("c/*/*"))
    chunk.write_bytes(b"\x00garbage")
    with pytest.raises(StoreError, match="corrupt"):
        open_store(path, g, "metamodel")
    path2 = tmp_path / "t.zarr"
    open_store(path2, g, "metamodel")
    zarr.open_group(path2, mode="r+")["state"].resize((3, 3))
    with pytest.raises(StoreError, match="corrupt.*shape"):
        open_store(path2, g, "metamodel")
