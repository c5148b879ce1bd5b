"""The C allocator settings of the processes that evaluate a sweep.

Dask's nanny starts every worker with ``MALLOC_TRIM_THRESHOLD_=65536`` (to hand freed memory
back to the system quickly).  Setting any of glibc's malloc thresholds turns off its dynamic
thresholds, so the mmap threshold stays at 128 KiB: every numpy temporary above that size is
then mapped and unmapped again, and each new page is faulted in and zeroed.  The steady-state
solvers of a sweep allocate such temporaries at every Newton step, and a point evaluated in
a Dask worker took about 1.5 times as long as in a local process (measured, see
``benchmarks/RESULTS.md``).

:class:`AllocatorSettings` is a Dask worker plugin that gives each worker the thresholds
:func:`tune_allocator` sets: mmap above 32 MiB only, trim beyond 64 MiB of free memory at
the top of the heap.  A worker then keeps at most that much freed memory, which its memory
limits allow for.  On a C library other than glibc nothing is changed.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import platform
from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin

__all__ = ["AllocatorSettings", "tune_allocator", "MMAP_THRESHOLD", "TRIM_THRESHOLD"]

MMAP_THRESHOLD = 32 * 2**20     # bytes; glibc's largest allowed value on 64-bit systems
TRIM_THRESHOLD = 64 * 2**20     # bytes
_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3     # mallopt parameters of <malloc.h>


def tune_allocator() -> bool:
    """Set this process's glibc mmap and trim thresholds; False where that is not possible
    (another C library, or ``mallopt`` refused)."""
    if platform.libc_ver()[0] != "glibc":
        return False
    name = ctypes.util.find_library("c")
    if name is None:
        return False
    libc = ctypes.CDLL(name)
    return bool(libc.mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and \
        bool(libc.mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD))


class AllocatorSettings(WorkerPlugin):
    """Dask worker plugin: :func:`tune_allocator` in every worker, present and future."""

    name = "neurogel-allocator"

    def setup(self, worker: Any) -> None:
        """Called by each worker when the plugin is registered or the worker starts."""
        tune_allocator()
