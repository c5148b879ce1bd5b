"""A sample through the sweep engine and store: kill / resume equivalence, one fingerprint."""

from __future__ import annotations

import numpy as np
import pytest
import zarr

from neurogel.results import STATE_NAMES
from neurogel.routes import DEFAULT_ROUTE
from neurogel.sweep import StoreError, open_dataset, summarize
from neurogel.uq.execute import VARIABLES, WholeNeurite, evaluate
from neurogel.uq.sample import Sample
from neurogel.uq.space import ParameterSpace

SPACE = ParameterSpace.table_i()


class Killed(Exception):
    """Stands for a run killed between two blocks."""


class KillAfter:
    """Progress observer that kills the run after ``blocks`` stored blocks."""

    def __init__(self, blocks: int | None = None):
        self.blocks, self.stored, self.resumed = blocks, 0, None

    def start(self, total, done):
        self.resumed = done

    def advance(self, points):
        self.stored += 1
        if self.stored == self.blocks:
            raise Killed


def assert_same_store(path_a, path_b):
    """Every variable but the wall time, and the fingerprint, identical point for point."""
    a, b = open_dataset(path_a, lazy=False), open_dataset(path_b, lazy=False)
    assert set(a.variables) == set(b.variables)
    for name in a.variables:
        if name != "wall_time":
            np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)
    assert a.attrs["sweep_fingerprint"] == b.attrs["sweep_fingerprint"]


def test_interrupted_sample_resumes_to_the_uninterrupted_store(tmp_path):
    X = SPACE.sample(50, seed=4)
    reference = tmp_path / "ref.zarr"
    whole = evaluate(SPACE, X, store=reference, chunk_size=10, workers=1)
    path = tmp_path / "killed.zarr"
    with pytest.raises(Killed):
        evaluate(SPACE, X, store=path, chunk_size=10, workers=1, progress=KillAfter(3))
    assert int(zarr.open_group(path, mode="r")["done"][...].sum()) == 30
    observer = KillAfter()
    resumed = evaluate(SPACE, X, store=path, chunk_size=10, workers=1, progress=observer)
    assert observer.resumed == 30 and observer.stored == 2  # only the missing blocks ran
    assert_same_store(reference, path)
    for name in whole.data_vars:
        np.testing.assert_array_equal(resumed[name].values, whole[name].values)
    summary = summarize(path)
    assert summary.complete and summary.counts == summarize(reference).counts
    assert sum(summary.counts.values()) == 50


def test_store_in_memory_and_on_disk_agree(tmp_path):
    X = SPACE.sample(40, seed=8)
    memory = evaluate(SPACE, X, chunk_size=16, workers=1)
    disk = evaluate(SPACE, X, chunk_size=16, workers=1, store=tmp_path / "d.zarr")
    assert memory.attrs["fingerprint"] == disk.attrs["fingerprint"]
    for name in memory.variables:
        np.testing.assert_array_equal(memory[name].values, disk[name].values, err_msg=name)
    codes = memory.state.values
    counts = {STATE_NAMES[c]: int((codes == c).sum()) for c in set(codes.tolist())}
    assert summarize(tmp_path / "d.zarr").counts == counts


@pytest.mark.parametrize("change, fragment", [
    (dict(X=SPACE.sample(20, seed=2)), "grid"),
    (dict(route="metamodel"), "method"),
    (dict(space=ParameterSpace.table_i(["E", "L"])), "grid"),
])
def test_store_of_another_sample_or_route_is_refused(tmp_path, change, fragment):
    store = tmp_path / "s.zarr"
    evaluate(SPACE, SPACE.sample(20, seed=1), store=store, workers=1)
    space = change.get("space", SPACE)
    X = change.get("X", space.sample(20, seed=1))
    with pytest.raises(StoreError, match=f"other parameters or settings.*{fragment}"):
        evaluate(space, X, change.get("route", DEFAULT_ROUTE), store=store, workers=1)


def test_a_block_is_evaluated_in_one_call():
    sample = Sample.of(SPACE, SPACE.sample(12, seed=3))
    block = sample.block(((4, 12),))
    out = WholeNeurite().evaluate(block)
    assert set(out) == set(VARIABLES) and all(v.shape == (8,) for v in out.values())
    assert block.coords()["sample"][1].tolist() == list(range(4, 12))
    assert sample.to_dict()["values_sha256"] != block.to_dict()["values_sha256"]


KILLED_RUN = """
import sys
from neurogel.uq.execute import evaluate
from neurogel.uq.space import ParameterSpace
space = ParameterSpace.table_i()
evaluate(space, space.sample(400, seed=6), store=sys.argv[1], chunk_size=2, workers=1)
"""


@pytest.mark.slow
def test_sample_killed_with_sigkill_resumes_to_the_uninterrupted_store(tmp_path):
    """A process evaluating a sample into a store is killed (SIGKILL) mid-way; the same
    evaluation run again completes the store exactly as an uninterrupted run."""
    import os
    import signal
    import subprocess
    import sys
    import time

    path = tmp_path / "k.zarr"
    proc = subprocess.Popen([sys.executable, "-c", KILLED_RUN, str(path)],
                            start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if (path / "zarr.json").exists() and \
                int(zarr.open_group(path, mode="r")["done"][...].sum()) >= 20:
            break
        time.sleep(0.02)
    assert proc.poll() is None, f"the run ended before it could be killed: {proc.stderr.read()}"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    killed_at = int(zarr.open_group(path, mode="r")["done"][...].sum())
    assert 0 < killed_at < 400
    X = SPACE.sample(400, seed=6)
    observer = KillAfter()
    evaluate(SPACE, X, store=path, chunk_size=2, workers=1, progress=observer)
    assert observer.resumed == killed_at
    reference = tmp_path / "ref.zarr"
    evaluate(SPACE, X, store=reference, chunk_size=50, workers=1)
    assert_same_store(reference, path)
