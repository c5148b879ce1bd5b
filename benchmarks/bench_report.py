"""Benchmark of ``neurogel reproduce`` and its report: one command, ratios measured in one run.

    python benchmarks/bench_report.py            # figures fig3, fig4, fig5a at --quick
    python benchmarks/bench_report.py --quick    # fig3 and fig4 only
    python benchmarks/bench_report.py --full     # the whole reproduce: serial, pooled, fresh
    python benchmarks/bench_report.py --parts    # each part of it alone, in this process

It reports

* a first ``reproduce --quick`` run into an empty folder (figures drawn, table computed,
  report written) against a second run that reuses everything (target: the second run at
  least 5x faster, since only the report is written again);
* the time of each row of the paper-versus-ours table, slowest first (the rows a process
  computes once are timed afresh);
* the size of the self-contained report;
* with ``--full``: the whole ``neurogel reproduce`` (every figure at full resolution, the
  table, the drug section, the report) in fresh processes, drawn one after the other
  (``--workers 1``, the baseline), on the pool of processes (the default), and on the pool
  with an empty numba cache (a fresh install's first compilation included); for each the
  wall and CPU time, the peak memory of a process and each figure's drawing time; and that
  first compilation alone (``neurogel.axoplasm.timestep.warm_up`` in a fresh process with an
  empty cache, then again with the cache it wrote);
* with ``--parts``: each figure drawn alone in this process at full resolution (its sweeps on
  every core), each statement of the table and the drug section, one after the other.

The load average before and after is printed: the machine may be shared.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from typer.testing import CliRunner

from neurogel.cli.main import app
from neurogel.reproduce.paper_comparison import compare, row_keys
from neurogel.reproduce.paper_comparison.full_model import full_model_exponent
from neurogel.reproduce.paper_comparison.trends import claim_comparisons


def _reproduce(out: Path, names: list[str]) -> tuple[float, str]:
    args = ["reproduce", "--quick", "--out-dir", str(out)]
    for name in names:
        args += ["--only", name]
    t0 = time.perf_counter()
    result = CliRunner().invoke(app, args)
    if result.exit_code != 0:
        raise SystemExit(f"reproduce failed: {result.output}")
    return time.perf_counter() - t0, result.output.strip().splitlines()[-1]


def _full_run(label: str, extra: list[str], numba_cache: str | None) -> float:
    """One whole ``neurogel reproduce`` in a fresh process; prints its figures, returns the
    wall time."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    if numba_cache is not None:
        env["NUMBA_CACHE_DIR"] = numba_cache
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "neurogel.cli.main", "reproduce",
                               "--out-dir", str(out), *extra], env=env, capture_output=True,
                              text=True)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if done.returncode != 0:
            raise SystemExit(f"reproduce failed ({done.returncode}): {done.stderr[-2000:]}")
        figures = json.loads((out / "manifest.json").read_text())["figures"]
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    drawing = sorted(((e["seconds"], n) for n, e in figures.items()), reverse=True)
    print(f"{label}: {wall:7.1f} s wall, {cpu:7.1f} s CPU, peak memory of a process "
          f"{after.ru_maxrss / 1024:.0f} MB; load average now {os.getloadavg()[0]:.1f}")
    print("    drawing (s): " + ", ".join(f"{n} {s:.1f}" for s, n in drawing))
    return wall


def _compilation(numba_cache: str) -> None:
    """``warm_up()`` in a fresh process with the numba cache ``numba_cache``: wall and CPU."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1", NUMBA_CACHE_DIR=numba_cache)
    for label in ("empty numba cache", "the cache it wrote"):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-c", "from neurogel.axoplasm.timestep import warm_up; "
                        "warm_up()"], env=env, check=True)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        print(f"time solver's kernels (warm_up, a fresh process), {label}: {wall:5.1f} s "
              f"wall, {cpu:5.1f} s CPU")


def _table_parts() -> None:
    """The table's statements and the drug section, timed afresh in this process."""
    from neurogel.reproduce.paper_comparison.trends import drug_report
    from neurogel.reproduce.report import drug_section

    full_model_exponent.cache_clear()
    claim_comparisons.cache_clear()
    t0 = time.perf_counter()
    compare()
    t1 = time.perf_counter()
    drug_section(drug_report(41))
    print(f"table (all statements) {t1 - t0:.1f} s, then the drug section "
          f"{time.perf_counter() - t1:.1f} s (in this process, one after the other)")


def parts() -> None:
    """Each figure, then the table's statements and the drug section, timed in turn."""
    from neurogel.reproduce.figures import FIGURES
    from neurogel.reproduce.pool import draw

    with tempfile.TemporaryDirectory() as tmp:
        for name in FIGURES:
            t0, c0 = time.perf_counter(), time.process_time()
            drawn = draw(name, False, Path(tmp))
            print(f"  {name:14s} {time.perf_counter() - t0:6.1f} s wall, "
                  f"{time.process_time() - c0:6.1f} s CPU of this process"
                  + (f"  [{drawn.error}]" if drawn.error else ""))
    _table_parts()


def full() -> None:
    """Serial against pooled, warm, then pooled from an empty numba cache."""
    _full_run("warm cache (numba compiled), figures one after the other (--workers 1)",
              ["--workers", "1"], None)
    _full_run("warm cache, figures on the pool of processes (default)", [], None)
    with tempfile.TemporaryDirectory() as cache:
        _full_run("empty numba cache (a fresh install: first compilation), pool", [], cache)
    with tempfile.TemporaryDirectory() as cache:
        _compilation(cache)
    _table_parts()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="two figures only")
    parser.add_argument("--full", action="store_true",
                        help="the whole reproduce at full resolution, serial against pooled")
    parser.add_argument("--parts", action="store_true",
                        help="each figure, the table and the drug section alone")
    args = parser.parse_args()
    print(f"machine: {platform.machine()} {platform.processor() or ''}, "
          f"{os.cpu_count()} cores, load average before {os.getloadavg()[0]:.1f}")
    if args.full or args.parts:
        if args.full:
            full()
        else:
            parts()
        print(f"load average after {os.getloadavg()[0]:.1f}")
        return
    names = ["fig3", "fig4"] if args.quick else ["fig3", "fig4", "fig5a"]

    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        first, line1 = _reproduce(out, names)
        second, line2 = _reproduce(out, names)
        size = (out / "report.html").stat().st_size
    print(f"first run  ({', '.join(names)}): {first:7.2f} s  [{line1}]")
    print(f"second run (reuse):            {second:7.2f} s  [{line2}]")
    print(f"reuse speed-up: {first / second:.1f}x (target >= 5x); report {size / 1e6:.2f} MB")

    # the rows computed once per process (fitted exponent, trend claims) are timed afresh
    full_model_exponent.cache_clear()
    claim_comparisons.cache_clear()
    timings = []
    for key in row_keys():
        t0 = time.perf_counter()
        compare(keys=[key])
        timings.append((time.perf_counter() - t0, key))
    total = sum(t for t, _ in timings)
    print(f"paper-versus-ours table: {len(timings)} statements in {total:.2f} s; slowest:")
    for t, key in sorted(timings, reverse=True)[:6]:
        print(f"  {t:6.2f} s  {key}")
    print(f"load average after {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
