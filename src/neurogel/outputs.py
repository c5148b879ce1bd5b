"""Safe writing of output files and folders: nothing a user has is destroyed by accident.

Every command that writes a file (a netCDF or zarr dataset, an image, a table) goes through
this module, in two steps:

1. :func:`check_output` before any work: the target's folder must exist and be writable; an
   existing target is refused unless ``overwrite=True`` (the ``--overwrite`` option); a
   symbolic link is never followed (with ``overwrite`` the link itself is replaced, never the
   file it points to); an existing folder is replaced only when it is a zarr store written by
   neurogel (its root attributes carry ``neurogel_version``), never a folder of other files.
2. :func:`write_output` at the end: the writer fills a temporary sibling (same folder, so the
   final rename stays on one file system), which is then renamed into place with
   :func:`os.replace`.  A failure or an interruption removes the temporary and leaves the
   target as it was.

A command that fills a folder with files of its own (``reproduce --out``) checks it with
:func:`check_output_folder`: a folder of other files is not written into unless asked.

Refusals raise :class:`OutputError`, a :class:`~neurogel.parameters.ParameterError` (bad
input, exit code 2) that names the option.
"""

from __future__ import annotations

import json
import os
import shutil
import uuid
from collections.abc import Callable
from pathlib import Path

from .parameters import ParameterError

__all__ = ["OutputError", "check_output", "check_output_folder", "is_neurogel_store",
           "write_output"]


class OutputError(ParameterError):
    """An output location that cannot be written without losing or corrupting something."""


def is_neurogel_store(path: Path) -> bool:
    """True when ``path`` is a zarr store whose root attributes were written by neurogel.

    Both zarr formats are recognised (``zarr.json`` of format 3, ``.zattrs`` of format 2).
    """
    for name, key in (("zarr.json", "attributes"), (".zattrs", None)):
        meta = path / name
        if meta.is_file() and not meta.is_symlink():
            try:
                data = json.loads(meta.read_text())
            except (OSError, ValueError):
                return False
            attrs = data.get(key, {}) if key else data
            return isinstance(attrs, dict) and "neurogel_version" in attrs
    return False


def check_output(path: str | Path, *, option: str, overwrite: bool = False) -> Path:
    """Check that ``path`` can be written; call it before any work.

    Parameters
    ----------
    path : str or Path
        File (or zarr store folder) to be written.
    option : str
        The command-line option that named it (quoted in every refusal).
    overwrite : bool
        Allow replacing an existing file, link, or neurogel zarr store.

    Returns
    -------
    Path
        ``path`` as a :class:`~pathlib.Path`.

    Raises
    ------
    OutputError
        When the folder is missing or read-only, or the target exists and may not be replaced.
    """
    path = Path(path)
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        raise OutputError(f"{option} {str(path)!r}: the folder {str(parent)!r} does not exist; "
                          "create it first")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{option} {str(path)!r}: the folder {str(parent)!r} is not "
                          "writable")
    if path.is_symlink():
        if not overwrite:
            raise OutputError(f"{option} {str(path)!r} is a symbolic link; it is never "
                              "followed. Pass --overwrite to replace the link itself (its "
                              "target is kept)")
        return path
    if not path.exists():
        return path
    if not overwrite:
        raise OutputError(f"{option} {str(path)!r} exists; pass --overwrite to replace it, or "
                          "choose another name")
    if path.is_dir() and not is_neurogel_store(path):
        raise OutputError(f"{option} {str(path)!r} is a folder that neurogel did not write; "
                          "it is never emptied, even with --overwrite. Choose another name")
    if not path.is_dir() and not path.is_file():
        raise OutputError(f"{option} {str(path)!r} is neither a file nor a folder")
    return path


def check_output_folder(path: str | Path, *, option: str, marker: str,
                        overwrite: bool = False) -> Path:
    """Check a folder that a command fills with its own files, before any work.

    The folder may be missing (its parent must then exist), empty, or hold ``marker`` (a
    file the command writes there, e.g. ``manifest.json``: the command wrote the folder
    before).  A folder of other files, a file, or a symbolic link is refused; with
    ``overwrite`` a folder of other files is written into (nothing in it is removed).
    """
    path = Path(path)
    if path.is_symlink():
        raise OutputError(f"{option} {str(path)!r} is a symbolic link; give a folder")
    if not path.exists():
        return check_output(path, option=option)
    if not path.is_dir():
        raise OutputError(f"{option} {str(path)!r} exists and is not a folder")
    if not os.access(path, os.W_OK | os.X_OK):
        raise OutputError(f"{option} {str(path)!r}: the folder is not writable")
    if not overwrite and any(path.iterdir()) and not (path / marker).is_file():
        raise OutputError(f"{option} {str(path)!r} holds files that neurogel did not write "
                          f"(no {marker}); choose another folder, or pass --overwrite to "
                          "write into it (nothing in it is removed)")
    return path


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    elif path.exists() or path.is_symlink():
        path.unlink(missing_ok=True)


def write_output(path: str | Path, write: Callable[[Path], object], *, option: str,
                 overwrite: bool = False) -> Path:
    """Write ``path`` through a temporary sibling renamed into place.

    Parameters
    ----------
    path : str or Path
        Final location (checked again with :func:`check_output`).
    write : callable
        ``write(tmp)`` creates the file or store at ``tmp``, a path in the same folder with
        the same suffix (so that writers choosing a format by suffix still work).
    option, overwrite :
        As for :func:`check_output`.

    Returns
    -------
    Path
        ``path``.
    """
    path = check_output(path, option=option, overwrite=overwrite)
    tmp = path.with_name(f".{path.stem}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}{path.suffix}")
    try:
        write(tmp)
        present = path.exists() or path.is_symlink()
        if present and (tmp.is_dir() or (path.is_dir() and not path.is_symlink())):
            # a folder cannot be renamed over (or replaced by) a non-empty or other kind of
            # entry: move the old one aside first, then drop it
            old = path.with_name(f".{path.name}.old-{uuid.uuid4().hex[:8]}")
            os.replace(path, old)
            os.replace(tmp, path)
            _remove(old)
        else:
            os.replace(tmp, path)
    except BaseException:
        _remove(tmp)
        raise
    return path
