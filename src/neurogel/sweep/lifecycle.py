"""Worker processes that live no longer than their parent and leave Ctrl-C to it.

A pool worker (local process or Dask worker) calls :func:`bind_to_parent` when it starts:

* SIGINT is ignored in the worker: Ctrl-C reaches the whole process group, and only the
  parent, which owns the store, reacts to it (it stops submitting, cancels what is queued
  and prints one line); the workers then end with the pool, without a traceback each.
  The parent forks its workers inside :func:`sigint_held`, so that a Ctrl-C arriving
  between the fork and the worker's initializer is ignored there, and reaches the parent
  once the workers are forked;
* the worker ends itself when its parent dies, ``kill -9`` included.  On Linux the kernel
  sends it SIGTERM (``prctl(PR_SET_PDEATHSIG)``); everywhere, a daemon thread compares
  ``os.getppid()`` with the parent's pid every :data:`POLL_SECONDS` and exits the process
  when the worker has been re-parented.

The parent ends a pool of such workers by :func:`end_pool` (Ctrl-C, an error).
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from concurrent.futures import ProcessPoolExecutor

__all__ = ["END_SECONDS", "POLL_SECONDS", "bind_to_parent", "end_pool", "sigint_held"]

#: Seconds between two checks of the parent by the watchdog thread.
POLL_SECONDS = 1.0
_PR_SET_PDEATHSIG = 1


def _death_signal() -> None:
    if not sys.platform.startswith("linux"):
        return
    name = ctypes.util.find_library("c")
    if name is not None:
        ctypes.CDLL(name, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)


def _watch(parent: int) -> None:
    while True:
        if os.getppid() != parent:
            os._exit(1)
        time.sleep(POLL_SECONDS)


def bind_to_parent(parent: int | None = None) -> None:
    """Ignore SIGINT and end this process when its parent dies (see the module docstring).

    ``parent`` is the pid of the parent as the parent saw it (``os.getpid()`` there, passed
    to the worker): a parent killed between the fork and this call is then noticed too.
    """
    parent = os.getppid() if parent is None else parent
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _death_signal()
    if os.getppid() != parent:       # the parent died before the death signal was armed
        os._exit(1)
    threading.Thread(target=_watch, args=(parent,), name="neurogel-parent-watch",
                     daemon=True).start()


@contextmanager
def sigint_held() -> Iterator[None]:
    """Hold SIGINT off in this (main) thread for the block, and deliver a SIGINT that arrived
    in it once the block is over: a Ctrl-C while the workers are forked is not lost.

    The holding handler only takes note.  Processes forked in the block inherit it, so a
    Ctrl-C between their fork and their :func:`bind_to_parent` does nothing there (a program
    they execute starts with the default handler).  Outside the main thread, where signals
    cannot be set, nothing changes.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    arrived: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, _frame: arrived.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if arrived:
            signal.raise_signal(signal.SIGINT)


#: Seconds :func:`end_pool` gives the workers, then the pool's own thread, to end.
END_SECONDS = 10.0


def end_pool(pool: ProcessPoolExecutor, grace: float = END_SECONDS) -> None:
    """Cancel what is queued on ``pool`` and end its workers now: SIGTERM (a worker that
    handles it unwinds), SIGKILL for one still there after ``grace`` seconds; then wait
    (``grace`` again at most) for the pool's own thread.

    The workers and that thread are taken before ``shutdown``, which drops the pool's
    references to them; the wait on the workers is on their sentinels (the pool's thread
    reaps them meanwhile).  The thread is waited for because it closes its wake-up pipe as
    it ends, and the interpreter's exit hook of ``concurrent.futures`` writes to that pipe
    unless it is closed: a thread still closing it at exit made the hook fail with
    ``OSError: [Errno 9] Bad file descriptor`` and print its traceback after Ctrl-C.
    """
    from multiprocessing.connection import wait as wait_for

    processes = list((getattr(pool, "_processes", None) or {}).values())
    manager = getattr(pool, "_executor_manager_thread", None)
    pool.shutdown(wait=False, cancel_futures=True)
    for proc in processes:
        proc.terminate()
    pending = {proc.sentinel: proc for proc in processes}
    deadline = time.monotonic() + grace
    while pending and (left := deadline - time.monotonic()) > 0:
        for ready in wait_for(list(pending), left):
            pending.pop(ready)  # type: ignore[call-overload]
    for proc in pending.values():
        proc.kill()
    if manager is not None:
        manager.join(grace)
