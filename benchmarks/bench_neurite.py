"""Benchmark of the three routes to the whole-neurite state, side by side.

    python benchmarks/bench_neurite.py [--quick]

At each point the meta-model (closed forms), the full steady route (axoplasm steady solvers and
the 1-D root of V_gc(Q) = V_n(Q)) and the coupled time-dependent simulation are timed in the
same run; the ratios full/meta-model and simulation/full are printed with the agreement of the
simulation with the steady full route (the independent check of the coupling).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from collections.abc import Callable

from neurogel.analytic.neurite import neurite_state_metamodel
from neurogel.neurite.dynamics import simulate_neurite
from neurogel.neurite.whole import solve_neurite_full
from neurogel.parameters import PAPER_DEFAULTS

POINTS = {
    "static, eps=1": PAPER_DEFAULTS.replace(eps=1.0),
    "motile, eps=1": PAPER_DEFAULTS.replace(eps=1.0, Qmu=-0.02),
    "motile, eps=1e-3": PAPER_DEFAULTS.replace(Qmu=-0.02),
}


def timed(func: Callable[[], object], repeats: int) -> tuple[float, object]:
    """Median wall time over ``repeats`` calls, and the last result."""
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = func()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main() -> None:
    """Time the routes at every point and print the ratios."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="one repeat, coarser simulation")
    args = parser.parse_args()
    repeats, n_cells = (1, 60) if args.quick else (3, 100)
    print(f"machine: {platform.machine()} {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
    simulate_neurite(POINTS["motile, eps=1"], n_cells=16)  # compile the kernels first
    solve_neurite_full(POINTS["motile, eps=1"])
    for label, p in POINTS.items():
        t_meta, meta = timed(lambda p=p: neurite_state_metamodel(p), 50 * repeats)
        t_full, full = timed(lambda p=p: solve_neurite_full(p), repeats)
        t_sim, sim = timed(lambda p=p: simulate_neurite(p, n_cells=n_cells), repeats)
        key = "velocity" if meta.state.value == "motile" else "length"
        diff = abs(getattr(sim.state, key) / getattr(full.state, key) - 1.0)
        print(f"{label:18s} meta {t_meta * 1e6:8.1f} us | full {t_full * 1e3:8.1f} ms "
              f"({t_full / t_meta:8.0f}x meta) | simulation {t_sim:6.2f} s "
              f"({t_sim / t_full:6.1f}x full) | states {meta.state.value}/"
              f"{full.state.state.value}/{sim.state.state.value} | simulation vs full "
              f"{key}: {diff:.2e}")


if __name__ == "__main__":
    main()
