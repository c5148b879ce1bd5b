"""Drawing figures on a pool of processes, one figure per process at a time.

The figures of ``neurogel reproduce`` do not depend on each other, so :func:`figure_pool`
draws them on local processes (both cores by default) while the calling process computes the
paper-versus-ours table.  Every figure is drawn by :func:`draw`, in a pool worker or, on one
core, in the calling process: the files and the values are the same either way.

A pool worker is one core: its BLAS runs on one thread and the sweeps of its figure run in
the worker itself (:func:`sweep_workers` is 1 there), so two figures never start four
processes on two cores.  The workers are bound to the calling process
(:func:`neurogel.sweep.lifecycle.bind_to_parent`): they ignore Ctrl-C, which the caller
handles by ending them, and end when it dies.  A worker told to end (SIGTERM) unwinds its
figure, so the temporary sweep stores it made are removed.

The compiled time solver is compiled once (:func:`submit_figures`): the figures that run it
(:attr:`~neurogel.reproduce.figures.registry.FigureSpec.kernels`) are queued after the
calling process has compiled its kernels, or loaded them from numba's cache, while the
workers draw the other figures; a worker then loads the kernels from the cache.  Without
this, on a fresh install two or three processes would compile the same kernels at once.
"""

from __future__ import annotations

import os
import signal
import time
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType

__all__ = ["Drawn", "draw", "figure_pool", "submit_figures", "sweep_workers"]

_IN_WORKER = False


def sweep_workers(quick: bool = False) -> int | None:
    """Processes a figure's sweep may start: 1 with ``quick`` or inside a pool worker (the
    pool already uses every core), otherwise ``None`` (all cores)."""
    return 1 if quick or _IN_WORKER else None


@dataclass(frozen=True)
class Drawn:
    """What drawing one figure gave: its files, or the error that stopped it."""

    name: str
    files: list[str] = field(default_factory=list)
    error: str | None = None
    seconds: float = 0.0


def draw(name: str, quick: bool, out: Path) -> Drawn:
    """Draw the registered figure ``name`` and save it into ``out``.

    A figure that raises gives its error (``Type: message``) instead of files: one failed
    figure must not lose the others.  A state the figure asks for twice is solved once
    (:func:`neurogel.neurite.whole.shared_solves`).
    """
    import matplotlib

    matplotlib.use("Agg")
    from ..neurite.whole import shared_solves
    from .figures import FIGURES
    from .figures.registry import save

    t0 = time.perf_counter()
    try:
        with shared_solves():
            paths = save(FIGURES[name].make(quick), out, name)
    except Exception as exc:
        return Drawn(name, error=f"{type(exc).__name__}: {exc}",
                     seconds=round(time.perf_counter() - t0, 3))
    return Drawn(name, [p.name for p in paths], seconds=round(time.perf_counter() - t0, 3))


def submit_figures(pool: ProcessPoolExecutor, names: Sequence[str], quick: bool, out: Path,
                   done: Callable[[str, Future[Drawn]], object]) -> list[Future[Drawn]]:
    """Queue :func:`draw` of each of ``names`` on ``pool``; the futures, in that order.

    The figures that need the compiled time solver are queued last, after this process has
    compiled the kernels or loaded them from numba's cache
    (:func:`neurogel.axoplasm.timestep.warm_up`, :func:`neurogel.motors.simulate.prepare`),
    while the workers draw the others; each
    queue keeps the order of ``names``.  ``done(name, future)`` is attached to each future
    as it is queued.
    """
    from .figures import FIGURES

    futures: dict[str, Future[Drawn]] = {}

    def queue(batch: list[str]) -> None:
        for name in batch:
            futures[name] = pool.submit(draw, name, quick, out)
            futures[name].add_done_callback(lambda fut, name=name: done(name, fut))

    queue([n for n in names if not FIGURES[n].kernels])
    compiled = [n for n in names if FIGURES[n].kernels]
    if compiled:
        from ..axoplasm.timestep import warm_up
        from ..motors.simulate import prepare

        warm_up()
        prepare()
        queue(compiled)
    return [futures[n] for n in names]


def _unwind(signum: int, frame: FrameType | None) -> None:
    raise SystemExit(128 + signum)


def _worker(parent: int) -> None:
    """Pool initializer: one core, bound to ``parent``, SIGTERM unwinds the figure."""
    global _IN_WORKER
    from ..sweep.engine import single_threaded
    from ..sweep.lifecycle import bind_to_parent

    _IN_WORKER = True
    single_threaded()
    bind_to_parent(parent)
    signal.signal(signal.SIGTERM, _unwind)


@contextmanager
def figure_pool(workers: int) -> Iterator[ProcessPoolExecutor]:
    """A pool of ``workers`` processes for :func:`draw`; on any exception (Ctrl-C included)
    the queued figures are cancelled and the running ones ended before it propagates."""
    import multiprocessing

    from ..sweep.lifecycle import end_pool, sigint_held

    # fork: the workers start with the figures already imported (and with whatever the
    # caller set up, which a fresh interpreter would not see)
    context = multiprocessing.get_context("fork")
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context, initializer=_worker,
                               initargs=(os.getpid(),))
    try:
        with sigint_held():
            pool.submit(int).result()  # start the workers now, a Ctrl-C held until they are
        yield pool
    except BaseException:
        # the queued figures cancelled, the workers told to end (SIGTERM: they unwind) and
        # waited for, one still there after GRACE_SECONDS killed
        end_pool(pool, GRACE_SECONDS)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


#: Seconds a worker told to end may take to unwind its figure before it is killed.
GRACE_SECONDS = 10.0
