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
import re
import shutil
import uuid
from collections.abc import Callable, Mapping
from pathlib import Path

from .parameters import ParameterError

__all__ = ["DATASET_SUFFIXES", "FIGURE_SUFFIXES", "OutputError", "check_output",
           "check_output_folder", "check_outputs", "check_parents", "foreign_entries",
           "is_neurogel_store", "write_output"]

#: Suffixes of the figures matplotlib writes (``savefig`` picks the format by suffix).
FIGURE_SUFFIXES = (".png", ".pdf", ".svg", ".svgz", ".eps", ".ps", ".jpg", ".jpeg", ".tif",
                   ".tiff", ".webp", ".pgf")
#: Suffixes of the datasets neurogel writes (netCDF-4 files and zarr stores).
DATASET_SUFFIXES = (".nc", ".zarr")
#: Characters a temporary sibling adds to the name (``.NAME.tmp-PID-XXXXXXXX.SUFFIX``).
_TMP_EXTRA = 32
#: Names of zarr metadata (format 3, and the files of format 2).
_ZARR_META = ("zarr.json", ".zgroup", ".zattrs", ".zarray", ".zmetadata")
#: Chunk keys inside an array folder (``c/0/1`` of format 3, ``0.1`` or ``0/1`` of format 2).
_CHUNK_KEY = re.compile(r"c(/\d+)*|\d+([./]\d+)*")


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


def _is_array(folder: Path) -> bool:
    meta = folder / "zarr.json"
    if (folder / ".zarray").is_file():
        return True
    try:
        return json.loads(meta.read_text()).get("node_type") == "array"
    except (OSError, ValueError, AttributeError):
        return False


def foreign_entries(store: Path, limit: int = 3) -> list[str]:
    """Entries of the zarr store folder ``store`` that are not part of a zarr store: not a
    metadata file of a group or array, not a chunk inside an array folder (a link is always
    foreign).  At most ``limit`` are returned, relative to ``store``."""
    found: list[str] = []

    def walk(folder: Path, array: Path | None) -> None:
        for entry in sorted(folder.iterdir()):
            if len(found) >= limit:
                return
            rel = entry.relative_to(store).as_posix()
            if entry.is_symlink():
                found.append(rel)
            elif entry.is_dir():
                if array is not None and _CHUNK_KEY.fullmatch(
                        entry.relative_to(array).as_posix()):
                    walk(entry, array)
                elif array is None and any((entry / m).is_file() for m in _ZARR_META):
                    walk(entry, entry if _is_array(entry) else None)
                else:
                    found.append(rel + "/")
            elif entry.name in _ZARR_META:
                continue
            elif array is None or not _CHUNK_KEY.fullmatch(entry.relative_to(array).as_posix()):
                found.append(rel)

    walk(store, store if _is_array(store) else None)
    return found


def check_parents(path: Path, option: str) -> None:
    """Refuse ``path`` when a folder on the way to it, as written, is a symbolic link (every
    component of an absolute path, those below the working folder for a relative one)."""
    here = Path(path.anchor) if path.is_absolute() else Path(".")
    for part in path.parent.parts[1 if path.is_absolute() else 0:]:
        here = here / part
        if part not in ("", ".", "..") and here.is_symlink():
            raise OutputError(f"{option} {str(path)!r}: the folder {str(here)!r} is a "
                              "symbolic link; links are never followed, give the real folder")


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
    check_parents(path, option)
    try:
        name_max = os.pathconf(parent, "PC_NAME_MAX") if parent.is_dir() else 255
    except (OSError, ValueError):
        name_max = 255
    if len(os.fsencode(path.name)) + _TMP_EXTRA > name_max:
        raise OutputError(f"{option}: the name {path.name[:40]!r}... is too long (at most "
                          f"{name_max - _TMP_EXTRA} bytes here, the room its temporary "
                          "sibling needs)")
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
    if path.is_dir():
        foreign = foreign_entries(path)
        if foreign:
            raise OutputError(f"{option} {str(path)!r} holds files that are not part of its "
                              f"zarr store ({', '.join(foreign)}); they are never removed, "
                              "even with --overwrite. Move them, or choose another name")
    if not path.is_dir() and not path.is_file():
        raise OutputError(f"{option} {str(path)!r} is neither a file nor a folder")
    return path


def check_outputs(outputs: Mapping[str, str | Path | None], *, overwrite: bool = False,
                  suffixes: Mapping[str, tuple[str, ...]] | None = None) -> None:
    """Check every output of a command before any work: each with :func:`check_output`, its
    suffix among ``suffixes[option]`` (the formats that option writes), and no two options
    naming one file (``--out run.png --plot run.png``).

    Examples
    --------
    >>> try:
    ...     check_outputs({"--plot": "run.xyz"}, suffixes={"--plot": FIGURE_SUFFIXES})
    ... except OutputError as exc:
    ...     print(str(exc)[-13:])
    got 'run.xyz'
    """
    seen: dict[str, str] = {}
    for option, target in outputs.items():
        if target is None:
            continue
        allowed = (suffixes or {}).get(option)
        suffix = Path(target).suffix.lower()
        if allowed is not None and suffix not in allowed:
            raise OutputError(f"{option} must end in {' or '.join(allowed)} (the formats it "
                              f"writes), got {str(target)!r}")
        key = os.path.normcase(os.path.abspath(target))
        if key in seen:
            raise OutputError(f"{seen[key]} and {option} name the same file {str(target)!r}; "
                              "give each its own")
        seen[key] = option
        check_output(target, option=option, overwrite=overwrite)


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
