"""Execution: serial, local processes and Dask agree; interruption, kill -9 and dead workers
lose nothing; failures are recorded, never mistaken for states."""

from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
import zarr
from typer.testing import CliRunner

from neurogel import routes
from neurogel.cli.main import app
from neurogel.limits import available_cores
from neurogel.parameters import Dimensionless
from neurogel.results import MESSAGES, State, Status
from neurogel.sweep import engine
from neurogel.sweep.engine import run_sweep, summarize
from neurogel.sweep.grid import Grid, parse_axis
from neurogel.sweep.store import VARIABLES, open_dataset

BASE = Dimensionless(Qmu=0.0)
runner = CliRunner()


def grid(nq: int = 24, neps: int = 5) -> Grid:
    return Grid(BASE, (parse_axis(f"Q=-0.01:0.06:{nq}"), parse_axis(f"eps=1e-3:10:{neps}:log")))


def assert_same_results(path_a, path_b):
    """Every stored variable but the wall time is identical, point for point."""
    a, b = open_dataset(path_a).load(), open_dataset(path_b).load()
    assert bool(a["done"].all()) and bool(b["done"].all())
    for name in VARIABLES:
        if name == "wall_time":
            continue
        va, vb = a[name].values, b[name].values
        if va.dtype.kind == "f":
            np.testing.assert_array_equal(va, vb, err_msg=name)
        else:
            assert (va.astype(object) == vb.astype(object)).all(), name


class Counting:
    """Progress observer that records calls and can act after ``after`` blocks."""

    def __init__(self, after: int | None = None, action=None):
        self.total = self.done = self.blocks = 0
        self.after, self.action = after, action

    def start(self, total, done):
        self.total, self.done = total, done

    def advance(self, points):
        self.blocks += 1
        if self.after is not None and self.blocks == self.after:
            self.action()


def test_serial_and_two_processes_agree(tmp_path):
    g = grid()
    s1 = run_sweep(g, "metamodel", tmp_path / "a.zarr", workers=1, chunk_points=24)
    obs = Counting()
    s2 = run_sweep(g, "metamodel", tmp_path / "b.zarr", workers=2, chunk_points=24,
                   progress=obs)
    assert obs.total == g.size and obs.blocks == 20  # 16 blocks at least: (7, 1) each
    assert s1.complete and s2.complete and s1.counts == s2.counts
    assert sum(s1.counts.values()) == g.size and s1.computed == g.size
    assert_same_results(tmp_path / "a.zarr", tmp_path / "b.zarr")


def test_interrupted_sweep_resumes_only_what_is_missing(tmp_path):
    g = grid(12, 8)
    ref = tmp_path / "ref.zarr"
    run_sweep(g, "eps0", ref, workers=1, chunk_points=12)
    path = tmp_path / "s.zarr"

    def interrupt():
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        run_sweep(g, "eps0", path, workers=2, chunk_points=12,
                  progress=Counting(after=3, action=interrupt))
    done = int(zarr.open_group(path, mode="r")["done"][...].sum())
    assert 3 * 6 <= done < g.size  # blocks of (6, 1): at least 16 of them
    obs = Counting()
    s = run_sweep(g, "eps0", path, workers=2, progress=obs)
    assert obs.done == done and s.resumed == done and s.computed == g.size - done
    assert_same_results(ref, path)
    again = run_sweep(g, "eps0", path, workers=2)
    assert again.computed == 0 and again.resumed == g.size


def test_dead_local_worker_is_replaced_and_its_blocks_recomputed(tmp_path):
    import multiprocessing

    g = grid(12, 8)
    ref = tmp_path / "ref.zarr"
    run_sweep(g, "eps0", ref, workers=1)
    killed = []

    def kill_worker():
        victim = multiprocessing.active_children()[0]
        os.kill(victim.pid, signal.SIGKILL)
        killed.append(victim.pid)

    s = run_sweep(g, "eps0", tmp_path / "k.zarr", workers=2,
                  progress=Counting(after=2, action=kill_worker))
    assert killed and s.complete and s.computed >= g.size
    assert_same_results(ref, tmp_path / "k.zarr")


def flaky_point(p, th):
    """A solver that fails above Q = 0.03 and crashes above Q = 0.05."""
    if p.Q > 0.05:
        raise ArithmeticError("pivot vanished")
    if p.Q > 0.03:
        return routes.PointResult(State.FAILED, math.nan, math.nan, p.Qmu, th.Q_s, p.Q_gc,
                                   Status.MAX_ITERATIONS, MESSAGES[Status.MAX_ITERATIONS])
    return routes.eps0_point(p, th)


def test_failed_points_are_stored_with_reason_and_counted(tmp_path, monkeypatch):
    monkeypatch.setitem(routes.ROUTES, "flaky", routes.Route(
        "flaky", "test solver", routes.eps0_threshold, flaky_point))
    g = grid(15, 2)
    s = run_sweep(g, "flaky", tmp_path / "f.zarr", workers=1)
    ds = open_dataset(tmp_path / "f.zarr").load()
    Q = ds["Q"].values
    state = ds["state"].values.astype(object)
    assert (state[Q > 0.03] == "failed").all() and not (state[Q <= 0.03] == "failed").any()
    status = ds["status"].values
    assert (status[(Q > 0.03) & (Q <= 0.05)] == Status.MAX_ITERATIONS).all()
    assert all("ArithmeticError: pivot vanished" in m
               for m in ds["message"].values[Q > 0.05].ravel().astype(object))
    assert (status[Q > 0.03] < 0).all()
    n_failed = int((Q > 0.03).sum()) * 2
    assert s.counts["failed"] == n_failed and sum(s.failures.values()) == n_failed
    assert s.failures[MESSAGES[Status.MAX_ITERATIONS]] == int(((Q > 0.03) & (Q <= 0.05)).sum()) * 2


def test_in_flight_tasks_are_bounded():
    running, peak = set(), [0]

    def submit(t):
        running.add(t)
        peak[0] = max(peak[0], len(running))
        return t

    def next_done(s):
        done = {min(s)}
        running.difference_update(done)
        return done

    out = list(engine._bounded(submit, next_done, lambda f: f, range(50), 4))
    assert sorted(out) == list(range(50)) and peak[0] == 4


def test_invalid_execution_options_fail_before_work(tmp_path):
    with pytest.raises(ValueError, match="workers must be a positive integer"):
        run_sweep(grid(), "eps0", tmp_path / "x.zarr", workers=0)
    with pytest.raises(ValueError, match="not both"):
        run_sweep(grid(), "eps0", tmp_path / "x.zarr", scheduler="tcp://x:1", dask_workers=2)
    with pytest.raises(ValueError, match="chunk_points"):
        run_sweep(grid(), "eps0", tmp_path / "x.zarr", chunk_points=0)
    assert not (tmp_path / "x.zarr").exists()


SWEEP_ARGS = ["sweep", "--grid", "Q=0.001:0.054:40", "--grid", "eps=1e-3:10:15:log",
              "--Qmu", "0", "--route", "eps0", "--chunk-points", "10", "--quiet"]


@pytest.mark.slow
def test_kill_9_then_resume_equals_uninterrupted_run(tmp_path):
    """A CLI sweep killed with SIGKILL mid-way resumes (the same command, run again) to
    exactly the uninterrupted store."""
    path = tmp_path / "k.zarr"
    cmd = [sys.executable, "-m", "neurogel.cli.main", *SWEEP_ARGS, "--store", str(path),
           "--workers", "1"]
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE)
    done, deadline = 0, time.monotonic() + 120
    total = 40 * 15
    while time.monotonic() < deadline and proc.poll() is None:
        if (path / "zarr.json").exists():
            done = int(zarr.open_group(path, mode="r")["done"][...].sum())
            if done >= total // 20:
                break
        time.sleep(0.02)
    assert proc.poll() is None, f"sweep ended before it could be killed: {proc.stderr.read()}"
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    killed_at = int(zarr.open_group(path, mode="r")["done"][...].sum())
    assert 0 < killed_at < total
    workers = str(min(2, available_cores()))  # --workers is at most the cores available
    resumed = CliRunner().invoke(app, [*cmd[3:-2], "--workers", workers, "--json"])
    assert resumed.exit_code == 0, resumed.output
    assert json.loads(resumed.stdout)["resumed"] == killed_at
    ref = tmp_path / "ref.zarr"
    g = Grid(BASE, (parse_axis("Q=0.001:0.054:40"), parse_axis("eps=1e-3:10:15:log")))
    run_sweep(g, "eps0", ref, workers=2, chunk_points=10)
    assert_same_results(ref, path)


@pytest.mark.slow
def test_dask_local_cluster_survives_a_killed_worker(tmp_path):
    """Killing a worker process mid-sweep: the scheduler reruns its blocks, nothing is lost."""
    from distributed import LocalCluster

    g = grid(20, 10)
    ref = tmp_path / "ref.zarr"
    run_sweep(g, "eps0", ref, workers=1, chunk_points=20)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        victim = cluster.workers[0].pid

        def kill_one():
            os.kill(victim, signal.SIGKILL)

        path = tmp_path / "d.zarr"
        s = run_sweep(g, "eps0", path, scheduler=cluster.scheduler_address, chunk_points=20,
                      progress=Counting(after=2, action=kill_one))
        replaced = cluster.workers[0].pid
    assert replaced != victim, "the killed worker should have been restarted by its nanny"
    assert s.complete and s.computed == g.size
    assert_same_results(ref, path)
    assert summarize(path).counts == summarize(ref).counts


def test_peak_memory_does_not_grow_with_the_number_of_points(tmp_path):
    """Blocks are streamed to the store: ten times the points, about the same peak."""
    import tracemalloc

    peaks = []
    for n_eps in (3, 30):
        g = grid(40, n_eps)
        tracemalloc.start()
        run_sweep(g, "metamodel", tmp_path / f"m{n_eps}.zarr", workers=1, chunk_points=40)
        peaks.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()
    assert peaks[1] < 1.5 * peaks[0] + 2**16, peaks


def _blas_threads() -> int:
    from threadpoolctl import threadpool_info

    return max(info["num_threads"] for info in threadpool_info())


def test_pool_workers_run_one_blas_thread():
    """A worker is one core: its BLAS pools are limited to one thread."""
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(1, initializer=engine.single_threaded) as pool:
        assert pool.submit(_blas_threads).result() == 1


def test_dask_workers_get_the_allocator_settings(tmp_path):
    """A sweep on an existing cluster registers the allocator plugin on every worker."""
    from distributed import Client, LocalCluster

    from neurogel.sweep.allocator import tune_allocator

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as client:
        s = run_sweep(grid(6, 2), "eps0", tmp_path / "d.zarr",
                      scheduler=cluster.scheduler_address, chunk_points=6)
        assert s.complete
        names = client.run(lambda dask_worker: sorted(dask_worker.plugins))
        assert all("neurogel-allocator" in v for v in names.values())
        assert all(client.run(tune_allocator).values())


def test_a_continuing_route_gets_one_state_per_row_in_order_of_q(monkeypatch):
    seen: list[tuple[float, float, int]] = []

    def point(p, th, row=None):
        row.append(p.Q)
        seen.append((p.eps, p.Q, id(row)))
        return routes.PointResult(State.COLLAPSE, 0.0, math.nan, p.Qmu, th.Q_s, p.Q,
                                  Status.SUCCESS, "ok")

    fake = routes.Route("fake", "test", routes.eps0_threshold, point, continuation=list)
    monkeypatch.setattr(engine, "get_method", lambda name: fake)
    grid = Grid(Dimensionless(), (parse_axis("Q=0.01:0.03:3"), parse_axis("eps=1e-3:1e-2:2")))
    engine.PointMethod("eps0").evaluate(grid.block(((0, 3), (0, 2))))
    states = {eps: {ident for e, _, ident in seen if e == eps} for eps, _, _ in seen}
    assert [len(s) for s in states.values()] == [1, 1]  # one state per row ...
    assert len(set().union(*states.values())) == 2      # ... not shared between rows
    for eps in states:
        assert [q for e, q, _ in seen if e == eps] == [0.01, 0.02, 0.03]


def test_a_local_cluster_started_by_the_sweep_gives_the_serial_result(tmp_path):
    """``dask_workers``: the LocalCluster runs in a host process and ends with the sweep."""
    import psutil

    g = grid(6, 2)
    ref, path = tmp_path / "ref.zarr", tmp_path / "d.zarr"
    run_sweep(g, "eps0", ref, workers=1, chunk_points=6)
    before = {p.pid for p in psutil.Process().children(recursive=True)}
    s = run_sweep(g, "eps0", path, dask_workers=1, chunk_points=6)
    assert s.complete and s.computed == g.size
    assert_same_results(ref, path)
    assert {p.pid for p in psutil.Process().children(recursive=True)} <= before


def test_a_local_cluster_that_does_not_start_is_reported_with_its_messages(tmp_path,
                                                                          monkeypatch):
    from neurogel.sweep import cluster

    monkeypatch.setattr(cluster, "_HOST", "import sys; sys.exit('no cluster here')")
    with pytest.raises(cluster.ClusterStartFailed, match="did not start.*no cluster here"):
        run_sweep(grid(6, 2), "eps0", tmp_path / "d.zarr", dask_workers=1, chunk_points=6)
    assert not (tmp_path / "d.zarr").exists()


def dying_point(p, th):
    """The closed form below Q = 0.03; above it the worker process dies (as under kill -9)."""
    if p.Q > 0.03:
        os._exit(9)
    return routes.eps0_point(p, th)


def test_a_pool_whose_workers_keep_dying_exits_1_in_one_line_and_resumes(tmp_path,
                                                                          monkeypatch):
    """Four killed pool workers gave a BrokenProcessPool traceback.  Every block above
    Q = 0.03 kills its worker: after the pool was replaced three times the sweep stops with
    one line and exit 1; the blocks below are stored and the same command then completes."""
    import dataclasses

    if available_cores() < 2:
        pytest.skip("a process pool needs two cores here")
    store = tmp_path / "d.zarr"
    args = ["sweep", "--store", str(store), "--grid", "Q=0.01:0.05:8", "--Qmu", "0",
            "--route", "eps0", "--chunk-points", "1", "--workers", "2", "--quiet", "--json"]
    monkeypatch.setitem(routes.ROUTES, "eps0", dataclasses.replace(routes.ROUTES["eps0"],
                                                                   point=dying_point))
    broken = runner.invoke(app, args)
    assert broken.exit_code == 1, broken.output
    assert broken.stdout == "" and "Traceback" not in broken.output
    lines = broken.stderr.strip().splitlines()
    assert len(lines) == 1 and "a worker process died 4 times" in lines[0]
    assert str(store) in lines[0] and "the same command resumes" in lines[0]
    stored = int(zarr.open_group(store, mode="r")["done"][...].sum())
    Q = np.linspace(0.01, 0.05, 8)
    assert stored <= int((Q <= 0.03).sum()) and f"{stored} of 8 points" in lines[0]
    monkeypatch.undo()
    resumed = runner.invoke(app, args)
    assert resumed.exit_code == 0, resumed.output
    out = json.loads(resumed.stdout)
    assert out["complete"] and out["resumed"] == stored and out["computed"] == 8 - stored
