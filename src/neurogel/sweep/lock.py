"""One writer per sweep store: an exclusive lock beside the store, held for the whole run.

:func:`store_lock` takes the lock file ``.NAME.lock`` next to the store ``NAME`` (beside it,
so that it exists before the store is created and is never part of it) with the `filelock`
library, and records who holds it (pid, host, start time) in ``.NAME.lock.json``.  A second
writer fails at once with :class:`StoreLocked`, naming the holder, or waits for the lock
with ``wait=True`` (or at most ``wait`` seconds).  The operating system drops the lock when
its holder ends, ``kill -9`` included, so a stale lock never blocks a resume.

No link is followed: a lock file or holder file that is a symbolic link is refused (the
holder file is opened with ``O_NOFOLLOW``), and so is a store below a linked folder.
"""

from __future__ import annotations

import json
import os
import socket
from collections.abc import Iterator
from contextlib import contextmanager
from datetime import UTC, datetime
from pathlib import Path

from filelock import FileLock, Timeout

from ..outputs import check_parents
from .store import StoreError

__all__ = ["StoreLocked", "check_store_location", "lock_path", "store_lock"]


class StoreLocked(StoreError):
    """The store is being written by another process."""


def lock_path(store: str | Path) -> Path:
    """The lock file of ``store``: ``.NAME.lock`` in the same folder."""
    store = Path(store)
    return store.with_name(f".{store.name}.lock")


def check_store_location(store: str | Path) -> Path:
    """Refuse, with :class:`StoreError`, a store whose folder is missing or read-only, or a
    path that exists and is not a folder (a symbolic link is never followed)."""
    store = Path(store)
    parent = store.parent if str(store.parent) else Path(".")
    check_parents(store, "--store")
    if store.is_symlink():
        raise StoreError(f"--store {str(store)!r} is a symbolic link; give the store folder "
                         "itself")
    if store.exists() and not store.is_dir():
        raise StoreError(f"--store {str(store)!r} exists and is not a zarr store folder")
    if not parent.is_dir():
        raise StoreError(f"--store {str(store)!r}: the folder {str(parent)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise StoreError(f"--store {str(store)!r}: the folder {str(parent)!r} is not writable")
    return store


def _holder(path: Path) -> str:
    try:
        fd = os.open(path.with_name(path.name + ".json"), os.O_RDONLY | os.O_NOFOLLOW)
        with os.fdopen(fd) as f:
            info = json.loads(f.read(4096))
        return f"process {info['pid']} on {info['host']} (since {info['since']})"
    except (OSError, ValueError, KeyError, TypeError):
        return "another process"


def _refuse_link(path: Path) -> None:
    if path.is_symlink():
        raise StoreError(f"{str(path)!r} (a lock file of the store) is a symbolic link; links "
                         "are never followed: remove it and run again")


def _write_holder(info: Path) -> None:
    """Write the holder's pid, host and start time to ``info``, never through a link."""
    text = json.dumps({"pid": os.getpid(), "host": socket.gethostname(),
                       "since": datetime.now(UTC).isoformat(timespec="seconds")})
    try:
        fd = os.open(info, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NOFOLLOW, 0o644)
    except OSError as exc:
        raise StoreError(f"{str(info)!r} (a lock file of the store) cannot be written without "
                         f"following a link or is not a file ({exc.strerror}): remove it and "
                         "run again") from None
    with os.fdopen(fd, "w") as f:
        f.write(text)


@contextmanager
def store_lock(store: str | Path, wait: bool | float = False) -> Iterator[Path]:
    """Hold the write lock of ``store`` for the duration of the ``with`` block.

    Parameters
    ----------
    store : str or Path
        The store (which need not exist yet); its folder must be writable.
    wait : bool or float
        False: fail at once when the store is locked; True: wait until it is free; a number:
        wait at most that many seconds.

    Raises
    ------
    StoreLocked
        When another process holds the lock (after waiting, if asked to).
    """
    store = check_store_location(store)
    path = lock_path(store)
    info = path.with_name(path.name + ".json")
    for file in (path, info):
        _refuse_link(file)
    timeout = -1.0 if wait is True else float(wait or 0.0)
    lock = FileLock(path, timeout=timeout)
    try:
        lock.acquire()
    except Timeout:
        raise StoreLocked(f"store {str(store)!r} is being written by {_holder(path)} (lock "
                          f"{str(path)!r}); wait for it to finish, or pass --wait") from None
    try:
        _write_holder(info)
    except BaseException:
        lock.release()
        raise
    try:
        yield store
    finally:
        info.unlink(missing_ok=True)
        lock.release()
