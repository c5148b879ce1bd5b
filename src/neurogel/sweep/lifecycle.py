"""Worker processes that live no longer than their parent and leave Ctrl-C to it.

A pool worker (local process or Dask worker) calls :func:`bind_to_parent` when it starts:

* SIGINT is ignored in the worker: Ctrl-C reaches the whole process group, and only the
  parent, which owns the store, reacts to it (it stops submitting, cancels what is queued
  and prints one line); the workers then end with the pool, without a traceback each;
* the worker ends itself when its parent dies, ``kill -9`` included.  On Linux the kernel
  sends it SIGTERM (``prctl(PR_SET_PDEATHSIG)``); everywhere, a daemon thread compares
  ``os.getppid()`` with the parent's pid every :data:`POLL_SECONDS` and exits the process
  when the worker has been re-parented.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import signal
import sys
import threading
import time

__all__ = ["POLL_SECONDS", "bind_to_parent"]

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


def bind_to_parent() -> None:
    """Ignore SIGINT and end this process when its parent dies (see the module docstring)."""
    parent = os.getppid()
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    _death_signal()
    if os.getppid() != parent:       # the parent died before the death signal was armed
        os._exit(1)
    threading.Thread(target=_watch, args=(parent,), name="neurogel-parent-watch",
                     daemon=True).start()
