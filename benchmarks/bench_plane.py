"""Benchmark of the whole-neurite planes of Figs. 6-8: rows continued against points alone.

    python benchmarks/bench_plane.py                  # Fig. 6(a), 49 x 49, one process
    python benchmarks/bench_plane.py --plane fig8b    # another panel
    python benchmarks/bench_plane.py --quick          # 15 x 15, one round

Each round sweeps the plane as a figure does on one process
(:func:`neurogel.neurite.plane.sweep_plane` with ``workers=1``, the store in memory), with
every point solved alone (``continued=False``, the baseline) and then continued along its
rows (:mod:`neurogel.neurite.plane_rows`), in this process; it prints the wall and CPU time
of both and their ratio (the CPU ratio is the one other work on the machine disturbs
little), the states of both planes, and the largest differences between them: states,
statuses and messages must be equal, the thresholds, lengths and velocities agree to the
solvers' tolerance.  The load average before and after is printed: the machine may be
shared.
"""

from __future__ import annotations

import argparse
import os
import platform
import time
from collections import Counter

import numpy as np
import xarray as xr

from neurogel.neurite.plane import sweep_plane
from neurogel.parameters import PAPER_DEFAULTS

#: The panels' axes (x, rows, then y) as the figures draw them
#: (``src/neurogel/reproduce/figures/fig6.py``, ``fig7.py``, ``fig8.py``), for n points each.
PANELS = {
    "fig6a": lambda n: (("eps", np.logspace(-6, 1, n)), ("Qmu", np.linspace(-0.06, 0.1, n))),
    "fig6b": lambda n: (("Qc", np.linspace(0.0, 0.5, n)), ("Qmu", np.linspace(-0.06, 0.1, n))),
    "fig7": lambda n: (("vp", np.linspace(0.0, 0.3, n)), ("Qc", np.linspace(0.0, 0.5, n))),
    "fig8a": lambda n: (("a", np.logspace(np.log10(5e-3), 1, n)),
                        ("Qc", np.linspace(0.0, 0.5, n))),
    "fig8b": lambda n: (("a", np.logspace(np.log10(5e-3), 1, n)),
                        ("vp", np.linspace(0.0, 0.3, n))),
}


def sweep(x: tuple[str, np.ndarray], y: tuple[str, np.ndarray], continued: bool
          ) -> tuple[xr.Dataset, float, float]:
    """The plane on one process as a figure sweeps it, its wall and CPU time."""
    wall, cpu = time.perf_counter(), time.process_time()
    ds = sweep_plane(PAPER_DEFAULTS, x, y, "full", workers=1, continued=continued)
    return ds, time.perf_counter() - wall, time.process_time() - cpu


def largest_difference(a: xr.Dataset, b: xr.Dataset, name: str) -> tuple[float, float]:
    """Largest relative and absolute difference of ``name`` where both are finite."""
    x, y = a[name].values.astype(float), b[name].values.astype(float)
    both = np.isfinite(x) & np.isfinite(y)
    if not both.any():
        return 0.0, 0.0
    absolute = np.abs(x[both] - y[both])
    scale = np.maximum(np.abs(y[both]), 1e-300)
    return float(np.max(absolute / scale)), float(np.max(absolute))


def main() -> None:
    """Sweep the plane alone and continued, ``--rounds`` times, and print the comparison."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--plane", choices=sorted(PANELS), default="fig6a")
    parser.add_argument("--size", type=int, default=49, help="points per axis (default 49)")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="15 x 15 points, one round")
    args = parser.parse_args()
    size, rounds = (15, 1) if args.quick else (args.size, args.rounds)
    x, y = PANELS[args.plane](size)
    points = x[1].size * y[1].size
    print(f"machine: {platform.machine()} {os.cpu_count()} cores, load "
          f"{os.getloadavg()[0]:.2f}; {args.plane}: {x[0]} (rows) x {y[0]}, {points} points, "
          "one process")
    sweep((x[0], x[1][:3]), (y[0], y[1][:1]), continued=True)  # warm up
    for k in range(rounds):
        alone, wall_a, cpu_a = sweep(x, y, continued=False)
        continued, wall_c, cpu_c = sweep(x, y, continued=True)
        print(f"round {k + 1}: alone {wall_a:6.2f} s wall, {cpu_a:6.2f} s CPU "
              f"({cpu_a / points * 1e3:.2f} ms/point) | continued {wall_c:6.2f} s wall, "
              f"{cpu_c:6.2f} s CPU ({cpu_c / points * 1e3:.2f} ms/point) | ratio "
              f"{wall_a / wall_c:.2f}x wall, {cpu_a / cpu_c:.2f}x CPU")
    same = {name: bool((alone[name].values == continued[name].values).all())
            for name in ("state", "status", "message")}
    print(f"states {dict(Counter(continued.state.values.ravel().tolist()))}; equal: {same}")
    for name in ("Q_s", "length", "velocity"):
        rel, absolute = largest_difference(continued, alone, name)
        print(f"largest difference of {name:8s}: {rel:.1e} relative, {absolute:.1e} absolute")
    print(f"load after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
