"""Benchmark of ``neurogel uq`` by the full model (the default route) against the meta-model,
both measured in the same run: one command.

    python benchmarks/bench_uq_route.py            # 2000 samples, 3 runs of each command
    python benchmarks/bench_uq_route.py --quick    # 400 samples, 2 runs

It reports

* the command ``neurogel uq --n N --seed 1`` (the full model) and the same command with
  ``--route metamodel``, each run as a fresh process (start-up, imports and the local worker
  processes included, as a user runs it), alternated, best and median wall time and the CPU
  time of each process tree; the ratio full / meta-model of the best times; the target
  (2000 samples by the full model in at most 15 s on 2 cores);
* the same sample evaluated in this process (``neurogel.uq.execute.evaluate``, one process,
  no start-up): milliseconds per sample by each route, and how many samples the two routes
  put in different states.

The load average before and after is printed: the machine may be shared.
"""

from __future__ import annotations

import argparse
import os
import platform
import resource
import statistics
import subprocess
import sys
import time

import numpy as np

from neurogel.routes import DEFAULT_ROUTE
from neurogel.uq.execute import evaluate
from neurogel.uq.space import ParameterSpace

#: The target of 2000 samples by the full model on 2 cores, in seconds.
TARGET_S = 15.0
#: The route the default is compared with: the meta-model, asked for by name.
BASELINE = "metamodel"


def _command(n: int, route: str) -> list[str]:
    return [sys.executable, "-m", "neurogel.cli.main", "uq", "--n", str(n), "--seed", "1",
            "--route", route]


def _run(cmd: list[str]) -> tuple[float, float]:
    """Wall and CPU time (user + system of the process and its workers) of one command."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def bench_commands(n: int, repeats: int) -> None:
    """Both commands alternated ``repeats`` times, after one warm-up run of each (the
    compiled kernels' cache and the file cache)."""
    routes = (DEFAULT_ROUTE, BASELINE)
    for route in routes:
        _run(_command(n, route))
    runs: dict[str, list[tuple[float, float]]] = {r: [] for r in routes}
    for _ in range(repeats):
        for route in routes:
            runs[route].append(_run(_command(n, route)))
    best = {}
    for route in routes:
        walls = [w for w, _ in runs[route]]
        cpus = [c for _, c in runs[route]]
        best[route] = min(walls)
        print(f"neurogel uq --n {n} --seed 1 --route {route}: best {min(walls):.2f} s, "
              f"median {statistics.median(walls):.2f} s wall; CPU {min(cpus):.2f}-"
              f"{max(cpus):.2f} s ({repeats} runs)")
    ratio = best[DEFAULT_ROUTE] / best[BASELINE]
    print(f"full / meta-model (best wall times): {ratio:.2f}")
    if n == 2000:
        status = "met" if best[DEFAULT_ROUTE] <= TARGET_S else "not met"
        print(f"target: 2000 samples by the full model in <= {TARGET_S:.0f} s on "
              f"{os.cpu_count()} cores: {best[DEFAULT_ROUTE]:.2f} s, {status}")


def bench_in_process(n: int) -> None:
    """The sample of the commands evaluated in this process by both routes."""
    space = ParameterSpace.table_i()
    X = space.sample(n, seed=1)
    evaluate(space, X[:8], DEFAULT_ROUTE, workers=1)  # the compiled kernels loaded
    out = {}
    for route in (DEFAULT_ROUTE, BASELINE):
        t0 = time.perf_counter()
        out[route] = evaluate(space, X, route, workers=1)
        dt = time.perf_counter() - t0
        print(f"{n} samples in this process, 1 process, route {route}: {dt:.2f} s, "
              f"{dt / n * 1e3:.3f} ms a sample")
    full, meta = (out[r] for r in (DEFAULT_ROUTE, BASELINE))
    differ = int(np.sum(full.state.values != meta.state.values))
    motile = (full.state.values == meta.state.values) & np.isfinite(full.velocity.values) \
        & (full.velocity.values > 0)
    ratio = np.median(meta.velocity.values[motile] / full.velocity.values[motile])
    print(f"samples in different states by the two routes: {differ} of {n}; median "
          f"meta-model / full velocity of the motile ones: {ratio:.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="400 samples, 2 runs of each")
    args = ap.parse_args()
    n, repeats = (400, 2) if args.quick else (2000, 3)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
          f"load average before: {os.getloadavg()}")
    bench_commands(n, repeats)
    bench_in_process(n)
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
