"""A damaged sweep store is refused by name, ``--repair`` recomputes what it lost, and a
block is marked done only after its data are stored."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import zarr
from typer.testing import CliRunner

from neurogel.cli.main import app
from neurogel.parameters import Dimensionless
from neurogel.sweep import Grid, parse_axis, run_sweep
from neurogel.sweep.engine import BlockTask, evaluate_block
from neurogel.sweep.store import StoreError, check_store, open_dataset, open_store

runner = CliRunner()
GRID = ["--grid", "Q=0.0:0.25:6", "--grid", "eps=0.1,1", "--route", "eps0", "--workers", "1",
        "--chunk-points", "2", "--quiet"]
#: Every stored variable but the wall time, which differs from run to run.
COMPARED = ("state", "length", "velocity", "Q_mu", "Q_s", "Q_gc", "status", "message", "done")


def sweep(store: Path, *extra: str) -> tuple[int, dict | None, str]:
    result = runner.invoke(app, ["sweep", *GRID, "--store", str(store), "--json", *extra])
    data = json.loads(result.stdout) if result.exit_code == 0 else None
    return result.exit_code, data, result.output


def assert_same_results(path: Path, fresh: Path) -> None:
    a, b = open_dataset(path, lazy=False), open_dataset(fresh, lazy=False)
    for name in COMPARED:
        np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)


@pytest.fixture
def finished(tmp_path):
    """A finished store and an identical fresh one to compare a repaired store with."""
    path, fresh = tmp_path / "s.zarr", tmp_path / "fresh.zarr"
    code, out, text = sweep(path)
    assert code == 0 and out["complete"] and out["total"] == 12, text
    assert sweep(fresh)[0] == 0
    return path, fresh


def test_a_lost_data_chunk_is_refused_then_repaired(finished, tmp_path):
    path, fresh = finished
    chunk_shape = tuple(zarr.open_array(path / "state", mode="r").chunks)
    block_points = int(np.prod(chunk_shape))
    (path / "state" / "c" / "1" / "0").unlink()  # the data of block (1, 0) are lost

    code, _, text = sweep(path)
    assert code == 2 and "'state'" in text and "1 of the" in text and "--repair" in text
    with pytest.raises(StoreError, match="'state'"):
        open_dataset(path)

    out = tmp_path / "pd.png"
    pd = runner.invoke(app, ["phase-diagram", "--store", str(path), "--out", str(out)])
    assert pd.exit_code == 2 and "'state'" in pd.output and not out.exists()

    code, rep, text = sweep(path, "--repair")
    assert code == 0, text
    assert rep["computed"] == block_points and rep["resumed"] == 12 - block_points
    assert rep["complete"] and "" not in rep["counts"]
    check_store(path)
    assert_same_results(path, fresh)


def test_a_missing_array_is_recreated_and_all_its_points_recomputed(finished):
    path, fresh = finished
    shutil.rmtree(path / "velocity")
    code, _, text = sweep(path)
    assert code == 2 and "array 'velocity' is missing" in text
    code, rep, text = sweep(path, "--repair")
    assert code == 0 and rep["computed"] == 12 and rep["resumed"] == 0, text
    assert_same_results(path, fresh)


def test_a_missing_coordinate_is_rewritten_without_recomputing(finished):
    path, fresh = finished
    shutil.rmtree(path / "Q")
    code, _, text = sweep(path)
    assert code == 2 and "array 'Q' is missing" in text
    code, rep, text = sweep(path, "--repair")
    assert code == 0 and rep["computed"] == 0 and rep["resumed"] == 12, text
    np.testing.assert_array_equal(open_dataset(path)["Q"].values,
                                  open_dataset(fresh)["Q"].values)
    assert_same_results(path, fresh)


def test_an_array_of_another_dtype_is_refused_by_name(finished):
    path, fresh = finished
    group = zarr.open_group(path, mode="r+", use_consolidated=False)
    arr = group["length"]
    group.create_array("length", shape=arr.shape, chunks=arr.chunks, dtype="f4",
                       overwrite=True, dimension_names=("Q", "eps"))
    code, _, text = sweep(path)
    assert code == 2 and "'length'" in text and "dtype float32 (expected float64)" in text
    code, rep, text = sweep(path, "--repair")
    assert code == 0 and rep["computed"] == 12, text
    assert_same_results(path, fresh)


def small_grid() -> Grid:
    return Grid(Dimensionless(), (parse_axis("Q=0.0:0.25:4"), parse_axis("eps=0.1,1")))


class Recorder:
    """An array wrapper recording the order of writes, optionally failing one of them."""

    def __init__(self, name: str, arr, log: list[str], fail: bool = False) -> None:
        self.name, self.arr, self.log, self.fail = name, arr, log, fail

    def __getitem__(self, key):
        return self.arr[key]

    def __setitem__(self, key, value) -> None:
        if self.fail:
            raise OSError("disk full")
        self.arr[key] = value
        self.log.append(self.name)


def test_data_are_written_before_the_done_flags(tmp_path):
    g = small_grid()
    st = open_store(tmp_path / "s.zarr", g, "eps0", chunks=(2, 2))
    log: list[str] = []
    st.arrays = {n: Recorder(n, a, log) for n, a in st.arrays.items()}
    region = ((0, 2), (0, 2))
    st.write(region, evaluate_block(BlockTask(region, g.block(region), "eps0"))[1])
    assert log[-1] == "done" and log.count("done") == 1
    assert sorted(log[:-1]) == sorted(st.variables)


def test_a_block_whose_data_write_fails_is_not_marked_done(tmp_path):
    g = small_grid()
    st = open_store(tmp_path / "s.zarr", g, "eps0", chunks=(2, 2))
    log: list[str] = []
    st.arrays = {n: Recorder(n, a, log, fail=n == "message") for n, a in st.arrays.items()}
    region = ((2, 4), (0, 2))
    with pytest.raises(OSError, match="disk full"):
        st.write(region, evaluate_block(BlockTask(region, g.block(region), "eps0"))[1])
    assert "done" not in log and not st.done_mask().any()
    assert region in st.pending(g)


def test_a_partly_done_block_is_pending_and_resumed(tmp_path):
    g = small_grid()
    fresh = run_sweep(g, "eps0", tmp_path / "fresh.zarr", workers=1, chunks=(2, 2))
    path = tmp_path / "s.zarr"
    run_sweep(g, "eps0", path, workers=1, chunks=(2, 2))
    done = zarr.open_array(path / "done", mode="r+")
    done[1, 1] = False  # one point of block ((0, 2), (0, 2)) not done
    st = open_store(path, g, "eps0", chunks=(2, 2))
    assert st.pending(g) == [((0, 2), (0, 2))]
    again = run_sweep(g, "eps0", path, workers=1)
    assert again.computed == 4 and again.resumed == 7 and again.complete
    assert_same_results(path, fresh.path)
