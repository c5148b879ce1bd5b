"""Running a sweep: blocks evaluated on local processes or a Dask cluster, streamed to a store.

The sweep is cut into the store's blocks (:meth:`Grid.blocks`); each block is one task,
:func:`evaluate_block`, a picklable top-level function that hands the whole block to a
:class:`BlockEvaluator` and returns the block's arrays.  The calling process is the only
writer: it writes each finished block to the store at once and drops it, and keeps at most
``2 x workers`` blocks in flight, so memory does not grow with the number of points.  Blocks
already done in the store are skipped: re-running a sweep resumes it.  A store on disk has
one writer at a time (:mod:`neurogel.sweep.lock`), and local pool workers end with the process
that started them (:mod:`neurogel.sweep.lifecycle`).

Evaluators
----------
An evaluator declares the variables it stores and computes a whole block in one call, so a
vectorised model (the uncertainty sample of :mod:`neurogel.uq.execute`) costs one call per
block, not one per point.  :class:`PointMethod` is the evaluator of the per-point methods of
:data:`neurogel.sweep.methods.METHODS`; a method name given to :func:`run_sweep` means it.

Executors
---------
* local processes (default): :class:`concurrent.futures.ProcessPoolExecutor` with both
  cores, one BLAS thread each (``workers=1`` evaluates in the calling process, also on one
  thread); a worker that dies breaks the
  pool, which is replaced, and the blocks it held are computed again;
* Dask: an existing ``distributed`` scheduler (``scheduler="tcp://..."``) or a
  :class:`distributed.LocalCluster` of ``dask_workers`` single-threaded processes.  A worker
  that dies has its tasks rescheduled by the scheduler.  Every worker gets the allocator
  settings of :mod:`neurogel.sweep.allocator` (without them a point takes about 1.5 times
  as long in a Dask worker as in a local process).
"""

from __future__ import annotations

import math
import os
import time
from collections import Counter
from collections.abc import Callable, Iterable, Iterator, Mapping
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from ..limits import available_cores
from ..results import MESSAGES, State, Status
from .cluster import DASHBOARD_ADDRESS, hosted_client
from .grid import Grid, Points, Region, SweepGrid
from .lifecycle import bind_to_parent, end_pool, sigint_held
from .lock import store_lock
from .methods import PointResult, Threshold, get_method, threshold_key
from .store import CHUNK_POINTS, VARIABLES, StoreError, SweepStore, Variable, open_store

__all__ = ["CONNECT_TIMEOUT", "MIN_BLOCKS", "BlockEvaluator", "BlockTask", "PointMethod",
           "Progress", "SchedulerUnreachable",
           "SweepSummary", "evaluate_block", "run_sweep", "single_threaded", "summarize"]


#: A new store is cut into at least this many blocks (when it has as many points), so that
#: both cores stay busy to the end of a small sweep.
MIN_BLOCKS = 16

#: Seconds allowed to reach a Dask scheduler given by its address.
CONNECT_TIMEOUT = 5.0


class SchedulerUnreachable(ValueError):
    """The Dask scheduler given by address could not be reached (nothing was written)."""


class Progress(Protocol):
    """Observer of a running sweep (the CLI draws a progress bar with it)."""

    def start(self, total: int, done: int) -> None:
        """``total`` points in the sweep, ``done`` of them already in the store."""

    def advance(self, points: int) -> None:
        """A block of ``points`` points was stored."""


class BlockEvaluator(Protocol):
    """What a sweep computes: the variables of its store and their values on a whole block.

    It must be picklable (it travels to worker processes with every block).  ``name`` and
    :meth:`settings` enter the store's fingerprint; ``variables`` maps each stored variable
    to ``(dtype, fill value, attributes)`` (the store adds the ``done`` flags);
    :meth:`evaluate` returns one array of the block's shape per variable.
    """

    @property
    def name(self) -> str:
        """Name recorded as the store's ``method``."""

    @property
    def variables(self) -> Mapping[str, Variable]:
        """The stored variables."""

    def settings(self) -> dict[str, Any]:
        """Settings that change the results (fingerprinted with the grid)."""

    def evaluate(self, block: Any) -> dict[str, np.ndarray]:
        """Values of every variable on ``block`` (a sub-grid of the sweep)."""


@dataclass(frozen=True)
class BlockTask:
    """One unit of work: a block of the sweep and the evaluator to compute it with (a
    method name stands for its :class:`PointMethod`)."""

    region: Region
    grid: SweepGrid
    evaluator: BlockEvaluator

    def __post_init__(self) -> None:
        if isinstance(self.evaluator, str):
            object.__setattr__(self, "evaluator", PointMethod(self.evaluator))


def _evaluate(method: Any, p: Any, th: Threshold, row: Any) -> PointResult:
    try:
        if row is not None:
            return method.point(p, th, row=row)
        return method.point(p, th)
    except Exception as exc:  # a solver bug must not take the sweep down: record it
        return PointResult(State.FAILED, math.nan, math.nan, p.Qmu, th.Q_s, p.Q_gc,
                           Status.CONVERGENCE_FAILURE,
                           f"solver raised {type(exc).__name__}: {exc}")


def _threshold(method: Any, p: Any) -> Threshold:
    try:
        return method.threshold(p)
    except Exception as exc:
        return Threshold(math.nan, Status.CONVERGENCE_FAILURE,
                         f"threshold raised {type(exc).__name__}: {exc}")


@dataclass(frozen=True)
class PointMethod:
    """Evaluator of a per-point method of :data:`~neurogel.sweep.methods.METHODS`.

    The stalling threshold is computed once per distinct ``(w, a, eps, Qc, Qmu)`` in the
    block, and its wall time is shared equally among the points that use it.  A route with
    ``continuation`` gets one continuation state per row of the block, passed to every point
    of that row in the block's order (``Q`` increasing along a grid row); ``continued=False``
    solves every point alone instead (the same answers to the solver tolerance, at the cost
    of independent solves: the baseline of ``benchmarks/bench_sweep.py``).
    """

    method: str
    continued: bool = True

    @property
    def name(self) -> str:
        """The method's name."""
        return self.method

    @property
    def variables(self) -> Mapping[str, Variable]:
        """State, length, velocity, the three loads, status, message and wall time."""
        return VARIABLES

    def settings(self) -> dict[str, Any]:
        """None beyond the method itself, or ``continued=False`` when points are solved
        alone."""
        return {} if self.continued else {"continued": False}

    def evaluate(self, block: Grid | Points) -> dict[str, np.ndarray]:
        """Every point of ``block``; a solver that raises gives a ``failed`` point."""
        method = get_method(self.method)
        shape = block.shape
        out: dict[str, np.ndarray] = {
            name: (np.empty(shape, dtype=object) if dtype is str else np.empty(shape,
                                                                               dtype=dtype))
            for name, (dtype, _, _) in VARIABLES.items()
        }
        indices = list(np.ndindex(*shape))
        points = [block.params(ix) for ix in indices]
        keys = [threshold_key(p) for p in points]
        users = Counter(keys)
        thresholds: dict[tuple[float, ...], tuple[Threshold, float]] = {}
        rows: dict[tuple[float, ...], Any] = {}  # the continuation state of each row
        for ix, p, key in zip(indices, points, keys, strict=True):
            if key not in thresholds:
                t0 = time.perf_counter()
                th = _threshold(method, p)
                thresholds[key] = (th, (time.perf_counter() - t0) / users[key])
            th, th_share = thresholds[key]
            if self.continued and method.continuation is not None and key not in rows:
                rows[key] = method.continuation()
            t0 = time.perf_counter()
            r = _evaluate(method, p, th, rows.get(key))
            elapsed = time.perf_counter() - t0 + th_share
            out["state"][ix] = r.state.value
            out["length"][ix] = r.length
            out["velocity"][ix] = r.velocity
            out["Q_mu"][ix] = r.Q_mu
            out["Q_s"][ix] = r.Q_s
            out["Q_gc"][ix] = r.Q_gc
            out["status"][ix] = int(r.status)
            out["message"][ix] = r.message
            out["wall_time"][ix] = elapsed
        return out


def evaluate_block(task: BlockTask) -> tuple[Region, dict[str, np.ndarray]]:
    """Evaluate a block; return its region and one array per variable of its evaluator."""
    return task.region, task.evaluator.evaluate(task.grid)


# ------------------------------------------------------------------------------ executors
def single_threaded() -> None:
    """Limit the BLAS thread pools of this process to one thread (the pool initializer).

    A worker is one core: without this, every worker process would run multi-threaded BLAS
    and ``N`` workers would oversubscribe ``N`` cores.  (Dask's nanny does the same for its
    workers through ``OMP_NUM_THREADS`` and friends.)
    """
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)


def _pool_worker(parent: int) -> None:
    """Initializer of a local pool worker: one BLAS thread, bound to its parent ``parent``
    (it ignores Ctrl-C and ends when the parent dies, see :mod:`neurogel.sweep.lifecycle`)."""
    single_threaded()
    bind_to_parent(parent)


def _pool(workers: int) -> ProcessPoolExecutor:
    return ProcessPoolExecutor(max_workers=workers, initializer=_pool_worker,
                               initargs=(os.getpid(),))


def _serial(tasks: Iterable[BlockTask]) -> Iterator[tuple[Region, dict[str, np.ndarray]]]:
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1):
        for task in tasks:
            yield evaluate_block(task)


def _bounded(submit: Callable[[BlockTask], Any], next_done: Callable[[set[Any]], Any],
             result: Callable[[Any], Any], tasks: Iterable[BlockTask], in_flight: int,
             ) -> Iterator[tuple[Region, dict[str, np.ndarray]]]:
    """Keep at most ``in_flight`` tasks submitted; yield results as they complete."""
    it = iter(tasks)
    running: set[Any] = set()
    for task in it:
        running.add(submit(task))
        if len(running) >= in_flight:
            break
    while running:
        done = next_done(running)
        for fut in done:
            running.discard(fut)
            yield result(fut)
            nxt = next(it, None)
            if nxt is not None:
                running.add(submit(nxt))


def _local(tasks: Iterable[BlockTask], workers: int, max_restarts: int = 3
           ) -> Iterator[tuple[Region, dict[str, np.ndarray]]]:
    """Blocks on a process pool; a pool broken by a dead worker is replaced and the blocks
    that were in flight are submitted again (at most ``max_restarts`` times)."""
    it = iter(tasks)
    pool = _pool(workers)
    running: dict[Future[Any], BlockTask] = {}
    retry: list[BlockTask] = []
    restarts = 0

    def fill() -> None:
        while len(running) < 2 * workers:
            task = retry.pop() if retry else next(it, None)
            if task is None:
                return
            try:
                with sigint_held():       # the first submit forks the workers
                    running[pool.submit(evaluate_block, task)] = task
            except BrokenProcessPool:
                retry.append(task)
                return

    try:
        while True:
            fill()
            if not running and not retry:
                return
            lost = bool(retry)
            if not lost:
                for fut in wait(running, return_when=FIRST_COMPLETED).done:
                    try:
                        result = fut.result()
                    except BrokenProcessPool:
                        lost = True
                        continue
                    del running[fut]
                    yield result
            if lost:
                restarts += 1
                if restarts > max_restarts:
                    raise BrokenProcessPool(f"a worker process died {restarts} times (the "
                                            f"pool was replaced {max_restarts} times)")
                pool.shutdown(wait=False, cancel_futures=True)
                pool = _pool(workers)
                retry.extend(running.values())
                running.clear()
    except BaseException:
        end_pool(pool)
        raise
    finally:
        pool.shutdown(wait=False, cancel_futures=True)


def _connect(scheduler: str) -> Any:
    """A Dask client of the scheduler at ``scheduler``, connected before anything is written."""
    from distributed import Client

    try:
        return Client(scheduler, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise SchedulerUnreachable(f"--scheduler {scheduler!r} could not be reached within "
                                   f"{CONNECT_TIMEOUT:g} s ({type(exc).__name__}: {exc}); "
                                   "nothing was written") from None


@contextmanager
def _cluster(scheduler: str | None, dask_workers: int | None, dask: bool,
             dashboard: str | None = None) -> Iterator[Any]:
    """The Dask client of the run (None for local processes), closed with its cluster."""
    if not dask:
        yield None
        return
    if scheduler is None:      # a LocalCluster in a process of its own (Ctrl-C stays here)
        with hosted_client(dask_workers or 2, CONNECT_TIMEOUT,
                           dashboard or DASHBOARD_ADDRESS) as client:
            yield client
        return
    client = _connect(scheduler)
    try:
        yield client
    finally:
        client.close()


def _dask(tasks: Iterable[BlockTask], client: Any
          ) -> Iterator[tuple[Region, dict[str, np.ndarray]]]:
    from distributed import wait as dwait

    from .allocator import AllocatorSettings

    client.register_plugin(AllocatorSettings())
    n = max(sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values()), 1)
    yield from _bounded(lambda t: client.submit(evaluate_block, t, pure=False),
                        lambda s: dwait(list(s), return_when="FIRST_COMPLETED").done,
                        lambda f: f.result(), tasks, 2 * n)


# -------------------------------------------------------------------------------- driver
@dataclass
class SweepSummary:
    """What a sweep run did and what its store now holds.

    ``counts`` maps each state to its number of points in the whole store, ``failures``
    the messages of failed points to their counts, ``computed`` the points evaluated by this
    run and ``resumed`` those found already done.  ``store`` is the store a run wrote (the
    only way to its results when it was kept in memory, ``path`` None).
    """

    path: Path | None
    method: str
    total: int
    computed: int
    resumed: int
    elapsed: float
    counts: dict[str, int] = field(default_factory=dict)
    failures: dict[str, int] = field(default_factory=dict)
    point_time: float = math.nan
    complete: bool = False
    store: SweepStore | None = field(default=None, repr=False, compare=False)

    @property
    def rate(self) -> float:
        """Points computed per second of wall time in this run."""
        return self.computed / self.elapsed if self.elapsed > 0 else math.nan


def summarize(path: str | Path, method: str = "", computed: int = 0, resumed: int = 0,
              elapsed: float = 0.0) -> SweepSummary:
    """Count states and failure reasons of a store, reading one slab of blocks at a time."""
    try:
        return _summarize(Path(path), method, computed, resumed, elapsed)
    except StoreError:
        raise
    except Exception as exc:  # zarr raises several types for damaged metadata
        raise StoreError(f"store {str(path)!r} cannot be read ({type(exc).__name__}: {exc}); "
                         "it is damaged: remove it and run the sweep again") from None


def _summarize(path: Path, method: str, computed: int, resumed: int, elapsed: float
               ) -> SweepSummary:
    import zarr

    group = zarr.open_group(path, mode="r")
    arrays = {name: group[name] for name in group.array_keys()}
    return _summary(path, arrays, tuple(group["done"].chunks),
                    group["state"].attrs.get("flag_meanings"),
                    method or str(group.attrs.get("method", "")), computed, resumed, elapsed)


def _summary(path: Path | None, arrays: Mapping[str, Any], chunks: tuple[int, ...],
             meanings: str | None, method: str, computed: int, resumed: int,
             elapsed: float) -> SweepSummary:
    """Tally the arrays of a store (zarr or numpy); a damaged chunk is a
    :class:`~neurogel.sweep.store.StoreError`."""
    try:
        return _tally(path, arrays, chunks, meanings, method, computed, resumed, elapsed)
    except Exception as exc:  # zarr and numcodecs raise several types for damaged chunks
        raise StoreError(f"store {str(path)!r} cannot be read ({type(exc).__name__}: {exc}); "
                         "it is damaged: remove it and run the sweep again") from None


def _tally(path: Path | None, arrays: Mapping[str, Any], chunks: tuple[int, ...],
           meanings: str | None, method: str, computed: int, resumed: int,
           elapsed: float) -> SweepSummary:
    """Tally the arrays of a store (zarr or numpy), one slab of blocks at a time."""
    counts: Counter[str] = Counter()
    failures: Counter[str] = Counter()
    n_done, t_sum = 0, 0.0
    shape = tuple(arrays["done"].shape)
    for sl in _slabs(shape, chunks):
        done = np.asarray(arrays["done"][sl], dtype=bool)
        state = _state_names(np.asarray(arrays["state"][sl]), meanings, done)
        counts.update(state[done].tolist())
        failed = done & (state == State.FAILED.value)
        if failed.any():
            failures.update(_reasons(arrays, sl)[failed].tolist())
        n_done += int(done.sum())
        t_sum += float(np.nansum(np.asarray(arrays["wall_time"][sl])[done]))
    total = math.prod(shape)
    return SweepSummary(path, method, total, computed, resumed, elapsed, dict(counts),
                        dict(failures), t_sum / n_done if n_done else math.nan, n_done == total)


def _state_names(values: np.ndarray, meanings: str | None, done: np.ndarray) -> np.ndarray:
    """State names of a slab: stored as names, or as the codes of a ``flag_meanings`` list."""
    if meanings is None:
        return values.astype(object)
    names = np.array(str(meanings).split(), dtype=object)
    return np.where(done, names[np.where(done, values, 0).astype(int)], "")


def _reasons(arrays: Mapping[str, Any], sl: tuple[slice, ...]) -> np.ndarray:
    """Failure reason of every point of a slab: its message, or that of its status."""
    if "message" in arrays:
        return np.asarray(arrays["message"][sl], dtype=object)
    codes = np.asarray(arrays["status"][sl])
    return np.vectorize(lambda c: MESSAGES.get(Status(int(c)), f"status {int(c)}")
                        if np.isfinite(c) else "no status", otypes=[object])(codes)


def _slabs(shape: tuple[int, ...], chunks: tuple[int, ...]) -> Iterator[tuple[slice, ...]]:
    """Slabs one block thick along the dimension cut into the most blocks."""
    counts = [math.ceil(n / c) for n, c in zip(shape, chunks, strict=True)]
    d = int(np.argmax(counts))
    for start in range(0, shape[d], chunks[d]):
        yield tuple(slice(start, start + chunks[d]) if i == d else slice(None)
                    for i in range(len(shape)))


def run_sweep(
    grid: SweepGrid, method: str | BlockEvaluator, store: str | Path | None, *,
    workers: int | None = None, scheduler: str | None = None, dask_workers: int | None = None,
    chunks: tuple[int, ...] | None = None, chunk_points: int = CHUNK_POINTS,
    progress: Progress | None = None, settings: dict[str, Any] | None = None,
    wait: bool | float = False, dashboard: str | None = None, repair: bool = False,
) -> SweepSummary:
    """Evaluate ``method`` on every point of ``grid`` not yet in ``store``; write as it goes.

    Parameters
    ----------
    grid : SweepGrid
        What to sweep (a :class:`~neurogel.sweep.grid.Grid`, a
        :class:`~neurogel.sweep.grid.Points` list, or another
        :class:`~neurogel.sweep.grid.SweepGrid` that ``method`` can evaluate).
    method : str or BlockEvaluator
        A name in :data:`neurogel.sweep.methods.METHODS` (its :class:`PointMethod`), or a
        block evaluator.
    store : str or Path or None
        Zarr store directory; created, or reopened and resumed.  None keeps the store in
        memory: its results are then read from the summary's ``store``.
    workers : int, optional
        Local processes (default: all cores available,
        :func:`neurogel.limits.available_cores`), never more than the blocks to compute; 1
        runs in this process.
    scheduler : str, optional
        Address of a Dask distributed scheduler to run on instead.
    dask_workers : int, optional
        Run on a Dask LocalCluster of this many single-threaded worker processes.
    chunks, chunk_points :
        Block shape of a new store, or its target number of points (default
        :data:`~neurogel.sweep.store.CHUNK_POINTS`, fewer when needed to make at least
        :data:`MIN_BLOCKS` blocks; whole ``Q`` rows are kept together when they fit).
    progress : Progress, optional
        Observer notified of the total and of every stored block.
    settings : dict, optional
        Further settings recorded in, and checked against, the store's fingerprint.
    wait : bool or float
        When another process writes the store: fail at once (False, default), wait for it
        (True) or wait at most this many seconds (:func:`neurogel.sweep.lock.store_lock`).
    dashboard : str, optional
        Address of the dashboard of a LocalCluster (``dask_workers``); default a free port
        of 127.0.0.1 (:data:`neurogel.sweep.cluster.DASHBOARD_ADDRESS`).
    repair : bool
        Repair a damaged store (``open_store(..., repair=True)``): its lost points are
        computed again.

    Returns
    -------
    SweepSummary
        Counts over the whole store, and what this run computed.

    Raises
    ------
    ValueError
        Invalid ``workers``/``dask_workers``/``chunk_points``, an unknown method, an
        unreachable scheduler (:class:`SchedulerUnreachable`), or (as
        :class:`~neurogel.sweep.store.StoreError`) an unusable store or one locked by
        another writer (:class:`~neurogel.sweep.lock.StoreLocked`); all before any work.
    BrokenProcessPool
        When local worker processes died more often than the pool is replaced; the message
        says how many points are stored (the store stays resumable).
    """
    for name, value in (("workers", workers), ("dask_workers", dask_workers)):
        if value is not None and (not isinstance(value, int) or value < 1):
            raise ValueError(f"{name} must be a positive integer, got {value!r}")
    if not isinstance(chunk_points, int) or chunk_points < 1:
        raise ValueError(f"chunk_points must be a positive integer, got {chunk_points!r}")
    if scheduler is not None and dask_workers is not None:
        raise ValueError("give either scheduler (an existing cluster) or dask_workers "
                         "(a LocalCluster), not both")
    if isinstance(method, str):
        get_method(method)
        method = PointMethod(method)
    target = min(chunk_points, max(1, grid.size // MIN_BLOCKS))
    dask = scheduler is not None or dask_workers is not None
    with _locked(store, wait), _cluster(scheduler, dask_workers, dask, dashboard) as client:
        st: SweepStore = open_store(store, grid, method.name, {**method.settings(),
                                                               **(settings or {})},
                                    chunks or grid.default_chunks(target), method.variables,
                                    repair)
        pending = st.pending(grid)
        done_before = int(st.done_mask().sum())
        if progress is not None:
            progress.start(grid.size, done_before)
        tasks = (BlockTask(r, grid.block(r), method) for r in pending)
        if client is not None:
            results = _dask(tasks, client)
        else:
            n = min(workers or available_cores(), max(len(pending), 1))
            results = _serial(tasks) if n == 1 else _local(tasks, n)
        t0 = time.perf_counter()
        computed = 0
        try:
            for region, arrays in results:
                st.write(region, arrays)
                size = math.prod(b - a for a, b in region)
                computed += size
                if progress is not None:
                    progress.advance(size)
        except BrokenProcessPool as exc:  # workers killed again and again
            if st.path is None:  # an in-memory sweep keeps nothing
                raise BrokenProcessPool(f"{exc}; nothing was kept") from None
            raise BrokenProcessPool(f"{exc}; {done_before + computed} of {grid.size} points "
                                    f"are stored in {st.path} and the same command resumes "
                                    "the sweep") from None
        elapsed = time.perf_counter() - t0
        summary = _summary(st.path, st.arrays, st.chunks,
                           method.variables["state"][2].get("flag_meanings"), method.name,
                           computed, done_before, elapsed)
    summary.store = st
    return summary


@contextmanager
def _locked(store: str | Path | None, wait: bool | float) -> Iterator[None]:
    """The write lock of a store on disk (:func:`~neurogel.sweep.lock.store_lock`); an
    in-memory sweep (``store=None``) has nothing to lock."""
    if store is None:
        yield
        return
    with store_lock(store, wait):
        yield
