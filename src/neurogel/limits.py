"""Work limits: the memory a command will need, estimated and refused before any work.

Every command that sizes its own work from an option (cells and saved snapshots of a run,
the Chebyshev degree of a collocation, the points of a sweep, the samples of an uncertainty
study) calls :func:`check_memory` with one of the estimates below before it starts.  An
estimate above the limit raises :class:`~neurogel.parameters.ParameterError` (exit code 2)
naming the options and what they would need.

The limit is :data:`DEFAULT_FRACTION` of this machine's physical memory, or the value of the
environment variable :data:`ENV_VAR` (bytes, or a number with a unit ``KB``, ``MB``, ``GB``,
``TB``, e.g. ``NEUROGEL_MEMORY_LIMIT=64GB``).  The estimates are upper bounds of the leading
terms (arrays whose size grows with the option), not measurements: a refused command could
sometimes have fitted, an accepted one never needs much more.

Examples
--------
>>> format_bytes(simulation_bytes(200, 101)) != ""
True
"""

from __future__ import annotations

import math
import os
import re

from .parameters import ParameterError

__all__ = ["CHUNK_POINTS", "DEFAULT_FRACTION", "ENV_VAR", "MAX_CELLS", "MAX_DOSES",
           "MAX_MCMC_STEPS", "MAX_SAVES", "MAX_STARTS", "available_cores", "chain_bytes",
           "check_count", "check_memory", "check_workers", "collocation_bytes", "format_bytes",
           "memory_limit", "parse_bytes", "sample_bytes", "simulation_bytes", "sweep_bytes"]

#: Target number of points of a block of a new sweep store (the sweep engine, the
#: ``sweep`` command and the uncertainty samples use it).  Each block costs the writing process
#: about 10 ms of zarr writes (ten variables) and one slab read of the final tally: at 1024
#: points that is a few per cent of the block's computation by the full model (measured on
#: the Fig. 5 grid: 2.5 s of the writing process's CPU with 200-point blocks, 0.6 s with
#: 800-point ones, see ``benchmarks/RESULTS.md``).
CHUNK_POINTS = 1024

#: Documented ranges of the counts that size a command's work (checked before any work by
#: :func:`check_count`): finite volumes of a run, snapshots saved by a run or a protocol,
#: doses of a dose-response scan, starting points of a fit.  A run of a million volumes takes
#: hours; the other ranges are a thousand times what the paper's figures use.
MAX_CELLS = 10**6
MAX_SAVES = 10**7
MAX_DOSES = 10**5
MAX_STARTS = 10**5
MAX_MCMC_STEPS = 10**7

#: Fraction of the physical memory a single command may plan to use.
DEFAULT_FRACTION = 0.5
#: Environment variable overriding the limit.
ENV_VAR = "NEUROGEL_MEMORY_LIMIT"

_UNITS = {"": 1, "B": 1, "KB": 2**10, "MB": 2**20, "GB": 2**30, "TB": 2**40}
#: Doubles held per finite volume by the time stepper (state, stages, banded Jacobian and its
#: factorisation, work arrays), and per cell of one saved snapshot (4 N + 8 numbers).
_STEPPER_DOUBLES_PER_CELL = 120
_SNAPSHOT_DOUBLES_PER_CELL = 4
#: Unknowns per collocation node (density, velocity, stress) and dense copies of the
#: Jacobian (matrix and LU factors).
_COLLOCATION_FIELDS = 3
_COLLOCATION_COPIES = 2
#: Bytes per point of a sweep (grid, done mask, the pending blocks, object strings of one
#: slab): measured 150 B (peak resident memory 300 MB for a 1e6-point ``eps0`` grid, 150 MB
#: of it the interpreter and its imports), rounded up.
_SWEEP_POINT_BYTES = 256
#: Bytes per sample and per input or output of an uncertainty study.
_SAMPLE_VALUE_BYTES = 64
_SAMPLE_OUTPUTS = 16


def parse_bytes(text: str) -> int:
    """``"8GB"`` -> 8589934592; a bare number is bytes.

    Examples
    --------
    >>> parse_bytes("512MB"), parse_bytes("1e9")
    (536870912, 1000000000)
    """
    m = re.fullmatch(r"\s*([0-9.eE+-]+)\s*([KMGT]?B?)\s*", text.upper())
    try:
        value = float(m.group(1)) * _UNITS[m.group(2) if m.group(2) != "B" else ""] if m \
            else math.nan
    except (ValueError, KeyError):
        value = math.nan
    if not (math.isfinite(value) and value > 0):
        raise ParameterError(f"{ENV_VAR} given an invalid value: {text!r}; give a positive "
                             "number of bytes, optionally with KB, MB, GB or TB")
    return int(value)


def memory_limit() -> int:
    """The limit in bytes: :data:`ENV_VAR` if set, else :data:`DEFAULT_FRACTION` of RAM."""
    text = os.environ.get(ENV_VAR, "").strip()
    if text:
        return parse_bytes(text)
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        total = 8 * 2**30
    return int(DEFAULT_FRACTION * total)


def format_bytes(n: float) -> str:
    """Human-readable size, e.g. ``'1.5 GB'``."""
    for unit in ("TB", "GB", "MB", "KB"):
        if n >= _UNITS[unit]:
            return f"{n / _UNITS[unit]:.3g} {unit}"
    return f"{n:.0f} B"


def simulation_bytes(n_cells: int, n_saves: int) -> float:
    """Memory of a time-dependent run with ``n_cells`` volumes and ``n_saves`` snapshots."""
    return 8.0 * (_STEPPER_DOUBLES_PER_CELL * n_cells
                  + n_saves * (_SNAPSHOT_DOUBLES_PER_CELL * n_cells + 8))


def collocation_bytes(degree: int) -> float:
    """Memory of a dense Chebyshev collocation of ``degree`` (Jacobian and its LU)."""
    unknowns = _COLLOCATION_FIELDS * (degree + 1)
    return 8.0 * _COLLOCATION_COPIES * unknowns * unknowns


def sweep_bytes(points: int) -> float:
    """Memory of the bookkeeping of a sweep of ``points`` points (results are streamed)."""
    return float(_SWEEP_POINT_BYTES) * points


def sample_bytes(samples: int, dimension: int) -> float:
    """Memory of an uncertainty study of ``samples`` evaluations of ``dimension`` inputs."""
    return float(_SAMPLE_VALUE_BYTES) * samples * (dimension + _SAMPLE_OUTPUTS)


def chain_bytes(steps: int, walkers: int, dimension: int) -> float:
    """Memory of an MCMC chain of ``steps`` x ``walkers`` positions of ``dimension`` inputs
    (the positions, their log-probabilities and one copy for the posterior sample)."""
    return 2.0 * 8.0 * steps * walkers * (dimension + 1)


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity where the system tells it)."""
    try:
        return max(len(os.sched_getaffinity(0)), 1)
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def check_workers(workers: int | None, points: int, scheduler: str | None = None,
                  option: str = "--workers") -> int:
    """The worker processes to start for ``points`` independent pieces of work.

    ``workers`` (default: :func:`available_cores`) is refused above the cores available,
    unless a ``scheduler`` address other than ``"local"`` is given (a cluster's workers are
    its own); the number returned is never more than ``points``.

    Examples
    --------
    >>> check_workers(1, 10), check_workers(None, 1)
    (1, 1)
    """
    cores = available_cores()
    remote = scheduler is not None and scheduler != "local"
    if workers is not None and workers > cores and not remote:
        raise ParameterError(f"{option} {workers} is more than the {cores} core(s) available "
                             "to this process; give at most that, or a --scheduler address "
                             "of a cluster")
    return max(1, min(workers or cores, max(int(points), 1)))


def check_count(value: int, option: str, low: int, high: int) -> int:
    """Refuse a count outside its documented range ``[low, high]``, naming ``option``."""
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ParameterError(f"{option} must be an integer in [{low}, {high}], got {value!r}")
    return value


def check_memory(needed: float, options: str) -> None:
    """Refuse work whose estimated memory ``needed`` exceeds :func:`memory_limit`.

    Parameters
    ----------
    needed : float
        Estimated bytes (one of the estimates of this module).
    options : str
        The options that set the size, as the user gave them (e.g. ``"--n-cells 100000000"``).

    Raises
    ------
    ParameterError
        Naming ``options``, the estimate and the limit, and how to raise it.
    """
    limit = memory_limit()
    if needed > limit:
        origin = (f"{ENV_VAR}" if os.environ.get(ENV_VAR, "").strip() else
                  f"{DEFAULT_FRACTION:.0%} of this machine's memory")
        raise ParameterError(f"{options} would need about {format_bytes(needed)} of memory, "
                             f"above the limit of {format_bytes(limit)} ({origin}); lower "
                             f"it, or raise the limit with {ENV_VAR}=SIZE (e.g. 64GB)")
