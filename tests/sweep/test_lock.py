"""One writer per store, clean stops: the lock, concurrent sweeps, workers orphaned by
``kill -9`` and Ctrl-C (each test is subprocess-based, small and bounded in time)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from neurogel.limits import available_cores

CLI = [sys.executable, "-m", "neurogel.cli.main"]
GRID = ["--grid", "Q=0.031:0.05:30", "--grid", "eps=1e-3,1e-2"]
#: A grid the sweeps that are interrupted cannot finish first: 600 time-dependent points
#: (about 75 ms each on two workers; the 60 of GRID take 3.4 s in all).
LONG_GRID = ["--grid", "Q=0.031:0.05:300", "--grid", "eps=1e-3,1e-2"]
HOLD = ("import sys\nfrom neurogel.sweep import store_lock\n"
        "with store_lock(sys.argv[1]):\n    print('held', flush=True)\n    sys.stdin.read()\n")


def _env() -> dict[str, str]:
    src = str(Path(__import__("neurogel").__file__).parents[1])
    return {**os.environ, "PYTHONPATH": src, "OPENBLAS_NUM_THREADS": "1"}


def _holder(store: Path) -> subprocess.Popen:
    proc = subprocess.Popen([sys.executable, "-c", HOLD, str(store)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, text=True, env=_env())
    assert proc.stdout is not None and proc.stdout.readline().strip() == "held"
    return proc


def _sweep(store: Path, *extra: str, grid: list[str] = GRID, **kw) -> subprocess.Popen:
    return subprocess.Popen([*CLI, "sweep", *grid, "--store", str(store), "--quiet", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=_env(), **kw)


def _workers(pid: int, n: int) -> list[psutil.Process]:
    """The pool workers of ``pid`` (its direct children) once ``n`` of them run."""
    return _descendants(pid, n, timeout=90.0, recursive=False)


def _kill_and_expect_no_orphans(sweep: subprocess.Popen, processes: list) -> None:
    """``kill -9`` of the sweep: none of its ``processes`` may outlive it (any that do are
    killed here, so that a failing test leaves nothing behind)."""
    sweep.kill()
    gone, alive = psutil.wait_procs(processes, timeout=15)
    for orphan in alive:
        orphan.kill()
    sweep.communicate(timeout=30)
    assert not alive, f"orphaned: {[p.pid for p in alive]}"


def _interrupt_and_expect_one_line(sweep: subprocess.Popen, store: Path) -> None:
    """Ctrl-C to the sweep's process group: exit 130 and the one line, no traceback."""
    os.killpg(sweep.pid, signal.SIGINT)
    _, err = sweep.communicate(timeout=60)
    assert sweep.returncode == 130
    assert "Traceback" not in err and "KeyboardInterrupt" not in err
    assert [line for line in err.splitlines() if line.strip()] == [
        f"interrupted: finished blocks are stored in {store}; run the same command again to "
        "resume"]


def test_a_second_writer_fails_at_once_naming_the_holder(tmp_path):
    from neurogel.sweep import StoreLocked, store_lock
    from neurogel.sweep.lock import lock_path

    store = tmp_path / "s.zarr"
    holder = _holder(store)
    try:
        with pytest.raises(StoreLocked, match=rf"being written by process {holder.pid} on"):
            with store_lock(store):
                pass
        t0 = time.monotonic()
        cli = _sweep(store, "--route", "eps0", "--workers", "1")
        _, err = cli.communicate(timeout=60)
        assert cli.returncode == 2 and f"process {holder.pid}" in err and "--wait" in err
        assert "Traceback" not in err and time.monotonic() - t0 < 30
        assert not store.exists()
    finally:
        holder.communicate("", timeout=30)
    with store_lock(store, wait=1.0):
        assert lock_path(store).exists()


def test_wait_takes_the_lock_when_the_holder_ends(tmp_path):
    store = tmp_path / "s.zarr"
    holder = _holder(store)
    waiting = _sweep(store, "--route", "eps0", "--workers", "1", "--wait", "--json")
    time.sleep(1.0)
    assert waiting.poll() is None          # still waiting for the lock
    holder.communicate("", timeout=30)
    out, err = waiting.communicate(timeout=120)
    assert waiting.returncode == 0, err
    assert json.loads(out)["computed"] == 60


def test_concurrent_identical_sweeps_compute_each_point_once(tmp_path):
    """Two sweeps started together both computed everything; of three, one crashed on the
    rename of its temporary store and left it behind."""
    store = tmp_path / "race.zarr"
    procs = [_sweep(store, "--route", "eps0", "--workers", "1", "--wait", "--json")
             for _ in range(3)]
    results = [p.communicate(timeout=180) for p in procs]
    assert [p.returncode for p in procs] == [0, 0, 0], [r[1] for r in results]
    summaries = [json.loads(out) for out, _ in results]
    assert sorted(s["computed"] for s in summaries) == [0, 0, 60]
    assert all(s["complete"] for s in summaries)
    assert sorted(p.name for p in tmp_path.iterdir()) == [".race.zarr.lock", "race.zarr"]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="process tree of Linux")
@pytest.mark.skipif(available_cores() < 2, reason="--workers 2 needs two cores")
def test_pool_workers_end_when_the_sweep_is_killed(tmp_path):
    """After `kill -9` of a --workers 2 sweep both workers stayed alive under PID 1."""
    sweep = _sweep(tmp_path / "k.zarr", "--route", "full", "--workers", "2",
                   "--chunk-points", "1")
    _kill_and_expect_no_orphans(sweep, _workers(sweep.pid, 2))


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="process groups of Linux")
def test_ctrl_c_prints_one_line_and_no_worker_traceback(tmp_path):
    """Ctrl-C (SIGINT to the process group) printed a KeyboardInterrupt traceback per worker."""
    store = tmp_path / "c.zarr"
    # time-dependent points, more than the sweep can finish before the signal
    sweep = _sweep(store, "--route", "simulation", "--workers", "2", "--chunk-points", "1",
                   grid=LONG_GRID, start_new_session=True)
    workers = _workers(sweep.pid, 2)
    assert sweep.poll() is None
    _interrupt_and_expect_one_line(sweep, store)
    gone, alive = psutil.wait_procs(workers, timeout=15)
    assert not alive


def test_store_locations_that_cannot_hold_a_store_are_refused(tmp_path, monkeypatch):
    from neurogel.sweep import StoreError
    from neurogel.sweep.lock import check_store_location

    afile = tmp_path / "notes.txt"
    afile.write_text("mine")
    with pytest.raises(StoreError, match="does not exist"):
        check_store_location(afile / "s.zarr")
    with pytest.raises(StoreError, match="not a zarr store folder"):
        check_store_location(afile)
    link = tmp_path / "link.zarr"
    link.symlink_to(tmp_path)
    with pytest.raises(StoreError, match="symbolic link"):
        check_store_location(link)
    monkeypatch.setattr(os, "access", lambda *a, **k: False)   # read-only, even for root
    with pytest.raises(StoreError, match="not writable"):
        check_store_location(tmp_path / "s.zarr")
    assert afile.read_text() == "mine"


def _descendants(pid: int, n: int, timeout: float = 120.0,
                 recursive: bool = True) -> list[psutil.Process]:
    """The processes below ``pid`` (all of them, or its children) once there are ``n``."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        kids = psutil.Process(pid).children(recursive=recursive)
        if len(kids) >= n:
            return kids
        time.sleep(0.2)
    pytest.fail(f"the sweep did not start {n} processes within {timeout} s")


def _points_done(store: Path, timeout: float = 120.0) -> int:
    """The number of points in ``store`` once there is one (the store is read while written)."""
    import zarr

    end = time.monotonic() + timeout
    while time.monotonic() < end:
        try:
            done = int(zarr.open_group(store, mode="r")["done"][...].sum())
        except Exception:  # not created yet, or a chunk being written
            done = 0
        if done:
            return done
        time.sleep(0.2)
    pytest.fail(f"the sweep stored no point within {timeout} s")


DASK = ("--route", "full", "--executor", "dask", "--workers", "2", "--chunk-points", "1")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="process groups of Linux")
def test_ctrl_c_on_a_dask_local_cluster_prints_one_line(tmp_path):
    """Ctrl-C of a sweep on its own LocalCluster: the Dask workers and nannies printed
    KeyboardInterrupt tracebacks and warnings (cancelled tasks, workers killed)."""
    import socket

    from neurogel.sweep import store_lock, summarize

    # the usual dashboard port taken (another cluster running): still one line, no warning
    busy = socket.socket()
    try:
        busy.bind(("", 8787))
        busy.listen()
    except OSError:
        pass                                        # taken already: the same condition
    store = tmp_path / "d.zarr"
    try:
        sweep = _sweep(store, *DASK, start_new_session=True)
        processes = _descendants(sweep.pid, 3)  # the cluster's host and its two workers
        _points_done(store)
        assert sweep.poll() is None
        _interrupt_and_expect_one_line(sweep, store)
    finally:
        busy.close()
    gone, alive = psutil.wait_procs(processes, timeout=15)
    assert not alive, f"left behind: {[p.pid for p in alive]}"
    summary = summarize(store)                  # what was finished is kept, to be resumed
    assert 0 < sum(summary.counts.values()) < summary.total and not summary.complete
    with store_lock(store):
        pass
    assert sorted(p.name for p in tmp_path.iterdir()) == [".d.zarr.lock", "d.zarr"]


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="process tree of Linux")
def test_dask_local_cluster_ends_when_the_sweep_is_killed(tmp_path):
    """``kill -9`` of a sweep leaves neither the cluster's host nor its Dask workers."""
    sweep = _sweep(tmp_path / "k.zarr", *DASK)
    _kill_and_expect_no_orphans(sweep, _descendants(sweep.pid, 3))


def test_stopping_a_local_pool_ends_its_busy_workers():
    """The workers are ended at once, not left to finish their block (``shutdown`` drops
    the pool's reference to them, so they are taken first)."""
    import time
    from concurrent.futures import ProcessPoolExecutor

    from neurogel.sweep.lifecycle import end_pool

    pool = ProcessPoolExecutor(max_workers=1)
    pool.submit(time.sleep, 60.0)
    # psutil, not Process.is_alive: the pool's own thread may reap a worker first, and
    # multiprocessing then never learns that it ended
    workers = [psutil.Process(p.pid) for p in pool._processes.values()]
    manager = pool._executor_manager_thread
    assert workers and all(p.is_running() for p in workers)
    end_pool(pool)
    gone, alive = psutil.wait_procs(workers, timeout=10.0)
    assert not alive, f"left behind: {[p.pid for p in alive]}"
    # the pool's thread has ended and closed its wake-up pipe, which the interpreter's exit
    # hook would otherwise write to (a traceback after Ctrl-C when that raced)
    assert not manager.is_alive() and manager.thread_wakeup._closed


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="signals of POSIX")
def test_a_ctrl_c_while_workers_are_forked_arrives_after_the_fork():
    """A SIGINT sent while the pool forked its workers (``sigint_held``) was discarded,
    and the sweep ran to its end (exit 0) instead of stopping: it is now held and raised
    once the block is over, and a child forked in the block takes no notice of it."""
    from neurogel.sweep.lifecycle import sigint_held

    before = signal.getsignal(signal.SIGINT)
    reached_end = False
    with pytest.raises(KeyboardInterrupt):
        with sigint_held():
            child = os.fork()
            if child == 0:                      # the child: a Ctrl-C does nothing here
                os.kill(os.getpid(), signal.SIGINT)
                os._exit(0)
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)                    # delivered, held: the block goes on
            reached_end = True
    _, status = os.waitpid(child, 0)
    assert reached_end and os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0
    assert signal.getsignal(signal.SIGINT) is before
