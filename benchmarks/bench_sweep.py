"""Benchmark of the phase-diagram sweep (Fig. 5(a)): one command, ratios against baselines
measured in the same run.

    python benchmarks/bench_sweep.py                 # the 200 (Q) x 100 (eps) grid
    python benchmarks/bench_sweep.py --n-eps 20      # a smaller grid
    python benchmarks/bench_sweep.py --dask-full     # the whole grid on Dask too

It reports

* the wall time of the full-model sweep on the 200 x n_eps grid with 2 local processes
  (target: 10 s for n_eps = 100) and the time per point, against the same sweep with every
  point solved alone (``PointMethod(method, continued=False)``: no continuation along the
  rows) in the same run, ``--rounds`` times each, alternating; the two stores' states,
  statuses and messages are compared and the largest relative differences of their lengths
  and velocities printed; then ``--ab-rows`` eps rows in this process, each alone and
  continued in turn, by CPU time (a ratio that other work on the machine disturbs little);
* on a sub-grid of ``--ratio-eps`` eps rows: 1 process vs 2 processes (target >= 1.8x), and
  2 local processes vs a Dask LocalCluster of 2 workers (target: overhead within 15%);
* the time-dependent solver on ``--sim-sample`` random points of the grid, extrapolated to
  the whole grid on 2 cores, as a ratio against the full-model sweep;
* the peak memory of the sweeping process for a grid and one ten times larger (it must not
  grow with the number of points).

The load average before and after is printed: the machine may be shared.
"""

from __future__ import annotations

import argparse
import os
import platform
import shutil
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np
from distributed import LocalCluster

from neurogel.parameters import Dimensionless
from neurogel.sweep import Grid, Points, open_dataset, parse_axis, run_sweep
from neurogel.sweep.engine import PointMethod

BASE = Dimensionless(w=0.1, a=0.1, Qc=0.3, Qmu=0.0)


def fig5a_grid(n_Q: int, n_eps: int) -> Grid:
    return Grid(BASE, (parse_axis(f"Q=-0.02:0.06:{n_Q}"), parse_axis(f"eps=1e-3:10:{n_eps}:log")))


def timed_sweep(grid: Grid | Points, method: str | PointMethod, tmp: Path, name: str,
                **kw: object
                ) -> tuple[float, object]:
    path = tmp / f"{name}.zarr"
    shutil.rmtree(path, ignore_errors=True)
    t0 = time.perf_counter()
    summary = run_sweep(grid, method, path, **kw)
    return time.perf_counter() - t0, summary


def compare_stores(reference: Path, other: Path) -> str:
    """How the results of two stores of the same grid differ: states, statuses and messages
    (number of points that differ) and the largest relative differences of the lengths and
    velocities."""
    a, b = open_dataset(reference, lazy=False), open_dataset(other, lazy=False)
    out = [f"{name} differ at {int((a[name].values != b[name].values).sum())} points"
           for name in ("state", "status", "message")]
    for name in ("length", "velocity"):
        x, y = a[name].values, b[name].values
        both = np.isfinite(x) & np.isfinite(y) & (x != 0)
        same_rest = bool(np.all((x == y) | both | (np.isnan(x) & np.isnan(y))))
        rel = np.abs(y[both] / x[both] - 1.0)
        out.append(f"{name}: max relative difference {rel.max() if rel.size else 0.0:.2e}"
                   f"{'' if same_rest else ' (and non-finite values differ)'}")
    return "; ".join(out)


def interleaved_cpu(grid: Grid, method: str, n_rows: int) -> dict[str, float]:
    """CPU seconds of ``n_rows`` evenly spaced eps rows of ``grid``, each evaluated in this
    process by the points alone and continued, alternately (so that a change in the load of
    the machine falls on both alike)."""
    evaluators = {"alone": PointMethod(method, continued=False),
                  "continued": PointMethod(method)}
    n_Q, n_eps = grid.shape
    evaluators["continued"].evaluate(grid.block(((0, n_Q), (0, 1))))  # imports, first calls
    cpu = dict.fromkeys(evaluators, 0.0)
    for j in np.linspace(0, n_eps - 1, min(n_rows, n_eps)).round().astype(int).tolist():
        for label, evaluator in evaluators.items():
            c0 = time.process_time()
            evaluator.evaluate(grid.block(((0, n_Q), (j, j + 1))))
            cpu[label] += time.process_time() - c0
    return cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--method", default="full")
    ap.add_argument("--n-q", type=int, default=200)
    ap.add_argument("--n-eps", type=int, default=100)
    ap.add_argument("--ratio-eps", type=int, default=20)
    ap.add_argument("--sim-sample", type=int, default=12)
    ap.add_argument("--rounds", type=int, default=1,
                    help="runs of the whole grid with and without continuation, alternating")
    ap.add_argument("--ab-rows", type=int, default=20,
                    help="eps rows timed in one process, alone and continued in turn")
    ap.add_argument("--dask-full", action="store_true",
                    help="also run the whole grid on a Dask LocalCluster of 2 workers")
    ap.add_argument("--quick", action="store_true",
                    help="a 50 x 20 grid, 5 eps rows for the ratios, 4 simulated points")
    args = ap.parse_args()
    if args.quick:
        args.n_q, args.n_eps, args.ratio_eps, args.sim_sample = 50, 20, 5, 4
        args.ab_rows = 5

    print(f"command: python benchmarks/bench_sweep.py {' '.join(sys.argv[1:])}")
    print(f"machine: {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}; load average {os.getloadavg()}")
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        g = fig5a_grid(args.n_q, args.n_eps)
        alone = PointMethod(args.method, continued=False)
        print(f"\n[1] {args.method} sweep, {args.n_q} x {args.n_eps} = {g.size} points, "
              "2 processes")
        runs: dict[str, list[float]] = {"alone": [], "continued": []}
        for k in range(args.rounds):
            for label, method in (("alone", alone), ("continued", args.method)):
                t, s = timed_sweep(g, method, tmp, f"{label}{k}", workers=2)
                runs[label].append(t)
                print(f"    {label:9s} {t:7.2f} s ({1e3 * t / g.size:.3f} ms/point wall, "
                      f"{1e3 * s.point_time:.3f} ms/point solver); states {s.counts}")
        t_full, t_alone = min(runs["continued"]), min(runs["alone"])
        print(f"    best continued {t_full:.2f} s (target 10 s), best alone {t_alone:.2f} s: "
              f"{t_alone / t_full:.2f}x")
        diff = compare_stores(tmp / "alone0.zarr", tmp / "continued0.zarr")
        print(f"    continued vs alone: {diff}")
        cpu = interleaved_cpu(g, args.method, args.ab_rows)
        print(f"    one process, {args.ab_rows} eps rows, each evaluated alone and continued in "
              f"turn (CPU time, robust to other load): alone {cpu['alone']:.2f} s, continued "
              f"{cpu['continued']:.2f} s: {cpu['alone'] / cpu['continued']:.2f}x")

        if args.dask_full:
            # two rounds, interleaved, best of each: this host's speed drifts by ~10 %
            times: dict[str, list[float]] = {"local": [t_full], "started": [], "running": []}
            with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                              dashboard_address=None) as cluster:
                timed_sweep(Points(BASE, {"Q": (0.01, 0.05, -0.01, 0.02)}), args.method, tmp,
                            "warmfull", scheduler=cluster.scheduler_address, chunk_points=1)
                for k in range(2):
                    times["started"].append(
                        timed_sweep(g, args.method, tmp, f"fulld{k}", dask_workers=2)[0])
                    times["running"].append(timed_sweep(
                        g, args.method, tmp, f"fullw{k}", scheduler=cluster.scheduler_address)[0])
                    if k == 0:
                        times["local"].append(
                            timed_sweep(g, args.method, tmp, "full2b", workers=2)[0])
            t_local = min(times["local"])
            print(f"    local, 2 processes: {', '.join(f'{t:.2f}' for t in times['local'])} s")
            for label, key in (("started by the sweep", "started"), ("already running",
                                                                     "running")):
                t = min(times[key])
                ratio = t / t_local
                print(f"    same sweep on a Dask LocalCluster(2) {label}: "
                      f"{', '.join(f'{x:.2f}' for x in times[key])} s; best / best local = "
                      f"{ratio:.3f} (overhead {100 * (ratio - 1):+.1f}%, target <= +15%)")

        sub = fig5a_grid(args.n_q, args.ratio_eps)
        t1, _ = timed_sweep(sub, args.method, tmp, "sub1", workers=1)
        t2, _ = timed_sweep(sub, args.method, tmp, "sub2", workers=2)
        td, _ = timed_sweep(sub, args.method, tmp, "subd", dask_workers=2)
        t_start = time.perf_counter()
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster:
            t_start = time.perf_counter() - t_start
            warm = Points(BASE, {"Q": (0.01, 0.05, -0.01, 0.02)})
            t_warm, _ = timed_sweep(warm, args.method, tmp, "warm",
                                    scheduler=cluster.scheduler_address, chunk_points=1)
            tw, _ = timed_sweep(sub, args.method, tmp, "subw",
                                scheduler=cluster.scheduler_address)
        print(f"\n[2] sub-grid {args.n_q} x {args.ratio_eps} = {sub.size} points")
        print(f"    1 process      {t1:8.2f} s")
        print(f"    2 processes    {t2:8.2f} s   speed-up 1 -> 2: {t1 / t2:.2f}x (target >= 1.8)")
        print(f"    Dask LocalCluster(2), started by the sweep {td:8.2f} s   Dask / local: "
              f"{td / t2:.3f} (overhead {100 * (td / t2 - 1):+.1f}%, target <= +15%)")
        print(f"    Dask LocalCluster(2), already running      {tw:8.2f} s   Dask / local: "
              f"{tw / t2:.3f} (overhead {100 * (tw / t2 - 1):+.1f}%); cluster start-up "
              f"{t_start:.2f} s, first tasks (imports in the workers) {t_warm:.2f} s")

        rng = np.random.default_rng(5)
        idx = [tuple(int(rng.integers(n)) for n in g.shape) for _ in range(args.sim_sample)]
        pts = [g.params(ix) for ix in idx]
        if pts:                                 # --sim-sample 0 leaves [3] out
            sample = Points(BASE, {"Q": tuple(p.Q for p in pts),
                                   "eps": tuple(p.eps for p in pts)})
            ts, ss = timed_sweep(sample, "simulation", tmp, "sim", workers=1, chunk_points=1)
            per_point = ts / sample.size
            extrapolated = per_point * g.size / 2
            print(f"\n[3] simulate on {sample.size} random grid points: {per_point:.2f} "
                  f"s/point (states {ss.counts}); whole grid on 2 cores ~ "
                  f"{extrapolated:,.0f} s = {extrapolated / t_full:,.0f}x the {args.method} "
                  "sweep")
        print("\n[4] peak memory of the sweeping process (tracemalloc), metamodel, 2 processes;"
              " the first run includes one-off allocations (imports, interned names)")
        for k, n_eps in enumerate((10 * args.ratio_eps, args.ratio_eps, 10 * args.ratio_eps)):
            big = fig5a_grid(args.n_q, n_eps)
            tracemalloc.start()
            tb, _ = timed_sweep(big, "metamodel", tmp, f"mem{k}", workers=2)
            peak = tracemalloc.get_traced_memory()[1]
            tracemalloc.stop()
            print(f"    {big.size:7d} points: peak {peak / 2**20:6.2f} MiB, {tb:.2f} s")
    print(f"\nload average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
