"""The Dask LocalCluster of a sweep, hosted in a process of its own.

A sweep run with ``dask_workers`` (``neurogel sweep --executor dask``) does not start its
:class:`distributed.LocalCluster` in the calling process but in a *host* process
(:func:`serve`):

* the host starts in a session, hence a process group, of its own, with its scheduler and its
  worker processes: Ctrl-C, which a terminal sends to its foreground process group, reaches
  only the sweep, which owns the store.  The sweep then stops the cluster itself, and no
  worker or nanny prints an interrupt traceback or a warning of its own;
* the host is bound to the sweep (:func:`neurogel.sweep.lifecycle.bind_to_parent`): it ends
  when the sweep dies, ``kill -9`` included, and its Dask workers end with it (each watches a
  pipe from the process that started it);
* the host reports its scheduler's address on a private copy of its standard output; what the
  host and its workers write (Dask's warnings) reaches the sweep's standard error through a
  relay thread, which is muted once the sweep stops the cluster;
* on a normal end the cluster is closed and the host waited for (at most
  :data:`STOP_SECONDS`); on an interrupt or an error it is given :data:`INTERRUPT_SECONDS`.
  Whatever then remains of the host's process group is killed.

The scheduler and its dashboard listen on the loopback interface only
(:data:`DASHBOARD_ADDRESS`, a free port of 127.0.0.1) unless another dashboard address is
given (``neurogel sweep --dashboard-address``, which then warns that it is public).
"""

from __future__ import annotations

import os
import queue
import signal
import subprocess
import sys
import threading
from collections import deque
from collections.abc import Iterator
from contextlib import contextmanager
from typing import IO, Any

from .lifecycle import bind_to_parent, sigint_held

__all__ = ["DASHBOARD_ADDRESS", "INTERRUPT_SECONDS", "START_SECONDS", "STOP_SECONDS",
           "ClusterStartFailed", "hosted_client", "serve"]

#: Where the dashboard of a LocalCluster listens by default: a free port of the loopback
#: interface (``":0"`` would listen on every interface; ``None`` takes 8787 and warns when it
#: is in use).
DASHBOARD_ADDRESS = "127.0.0.1:0"

#: Seconds allowed for the host to start its cluster and report the scheduler's address.
START_SECONDS = 120.0
#: Seconds allowed for a cluster to close after a sweep that ended normally.
STOP_SECONDS = 10.0
#: Seconds allowed for a cluster to close after an interrupt or an error.
INTERRUPT_SECONDS = 1.0
_TAIL_LINES = 20
_DRAIN_SECONDS = 2.0
_HOST = ("import sys; from neurogel.sweep.cluster import serve; "
         "serve(int(sys.argv[1]), int(sys.argv[2]), sys.argv[3])")


class ClusterStartFailed(ChildProcessError):
    """The host process did not report a running cluster (its last messages are given).

    An :class:`OSError`: the command line reports it in one line and exits 1."""


class _Relay:
    """Copies the host's standard error to this process's, until muted; keeps its tail."""

    def __init__(self, stream: IO[bytes]) -> None:
        self.tail: deque[str] = deque(maxlen=_TAIL_LINES)
        self.muted = threading.Event()
        self._thread = threading.Thread(target=self._copy, args=(stream,),
                                        name="neurogel-cluster-relay", daemon=True)
        self._thread.start()

    def _copy(self, stream: IO[bytes]) -> None:
        for raw in iter(stream.readline, b""):
            line = raw.decode(errors="replace")
            self.tail.append(line.rstrip())
            if not self.muted.is_set():
                sys.stderr.write(line)
                sys.stderr.flush()

    def drain(self, timeout: float) -> None:
        """Wait at most ``timeout`` seconds for the host to close its standard error."""
        self._thread.join(timeout)

    def mute(self) -> None:
        """Drop what the host writes from now on (its shutdown messages)."""
        self.muted.set()


def _start_host(n_workers: int, dashboard: str) -> subprocess.Popen[bytes]:
    cmd = [sys.executable, "-c", _HOST, str(os.getpid()), str(n_workers), dashboard]
    with sigint_held():      # a Ctrl-C before the host's new session: not there, here after
        return subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, start_new_session=True)


def _address(host: subprocess.Popen[bytes], relay: _Relay) -> str:
    """The scheduler address the host reports, or :class:`ClusterStartFailed`."""
    assert host.stdout is not None
    lines: queue.Queue[bytes] = queue.Queue()
    threading.Thread(target=lambda: lines.put(host.stdout.readline()),  # type: ignore[union-attr]
                     name="neurogel-cluster-address", daemon=True).start()
    try:
        line = lines.get(timeout=START_SECONDS).decode().strip()
    except queue.Empty:
        line = ""
    if not line.startswith(("tcp://", "tls://", "inproc://")):
        relay.drain(_DRAIN_SECONDS)
        tail = "; ".join(line for line in relay.tail if line) or "no message"
        raise ClusterStartFailed(f"the Dask LocalCluster did not start within "
                                 f"{START_SECONDS:g} s ({tail})")
    return line


def _stop(host: subprocess.Popen[bytes], grace: float) -> None:
    """Ask the host to close its cluster, wait ``grace`` seconds, then kill its group."""
    try:
        if host.stdin is not None:
            host.stdin.close()
    except OSError:
        pass
    try:
        host.wait(timeout=grace)
    except subprocess.TimeoutExpired:
        pass
    # the host is not reaped yet (or its group is gone): its pid still names its group
    try:
        os.killpg(host.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    host.wait()


@contextmanager
def hosted_client(n_workers: int, connect_timeout: float = 5.0,
                  dashboard: str = DASHBOARD_ADDRESS) -> Iterator[Any]:
    """A :class:`distributed.Client` of a LocalCluster of ``n_workers`` single-threaded worker
    processes in a host process (see the module docstring), its scheduler on 127.0.0.1 and
    its dashboard at ``dashboard``; the cluster ends with the block."""
    host = _start_host(n_workers, dashboard)
    assert host.stderr is not None
    relay = _Relay(host.stderr)
    grace = INTERRUPT_SECONDS
    try:
        from distributed import Client  # imported while the host starts its cluster

        client = Client(_address(host, relay), timeout=connect_timeout)
        try:
            yield client
            grace = STOP_SECONDS
        finally:
            relay.mute()
            client.close()
    finally:
        relay.mute()
        _stop(host, grace)


def serve(parent: int, n_workers: int, dashboard: str = DASHBOARD_ADDRESS) -> None:
    """The host: run the cluster (scheduler on 127.0.0.1, dashboard at ``dashboard``) until
    the sweep ``parent`` closes its end of the standard input (or dies)."""
    bind_to_parent(parent)
    report = os.fdopen(os.dup(1), "w")
    os.dup2(2, 1)               # the workers' prints go to the relayed standard error
    from distributed import LocalCluster

    with LocalCluster(n_workers=n_workers, threads_per_worker=1, processes=True,
                      host="127.0.0.1", dashboard_address=dashboard) as cluster:
        report.write(f"{cluster.scheduler_address}\n")
        report.close()
        sys.stdin.buffer.read()
