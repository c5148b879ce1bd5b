"""Run every benchmark of neurogel in turn: ``python benchmarks/run.py [--quick] [NAME ...]``.

Each ``bench_<name>.py`` beside this file measures its baseline(s) in the same process and
prints the ratios; this runner only starts them one after another, passing ``--quick`` on, and
reports which failed.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def main() -> int:
    """Parse arguments, run the selected benchmarks, return a non-zero code if any failed."""
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("names", nargs="*", help="benchmarks to run (default: all)")
    parser.add_argument("--quick", action="store_true", help="reduced sizes")
    args = parser.parse_args()
    scripts = sorted(HERE.glob("bench_*.py"))
    available = [s.stem.removeprefix("bench_") for s in scripts]
    chosen = args.names or available
    unknown = sorted(set(chosen) - set(available))
    if unknown:
        parser.error(f"unknown benchmark(s) {unknown}; available: {available}")
    failed = []
    for name in chosen:
        cmd = [sys.executable, str(HERE / f"bench_{name}.py")] + (["--quick"] if args.quick else [])
        print(f"\n=== {name}: {' '.join(cmd[1:])}", flush=True)
        t0 = time.perf_counter()
        if subprocess.call(cmd) != 0:
            failed.append(name)
        print(f"=== {name}: {time.perf_counter() - t0:.1f} s", flush=True)
    if failed:
        print(f"failed: {failed}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
