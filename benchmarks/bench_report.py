"""Benchmark of ``neurogel reproduce`` and its report: one command, ratios measured in one run.

    python benchmarks/bench_report.py            # figures fig3, fig4, fig5a at --quick
    python benchmarks/bench_report.py --quick    # fig3 and fig4 only

It reports

* a first ``reproduce --quick`` run into an empty folder (figures drawn, table computed,
  report written) against a second run that reuses everything (target: the second run at
  least 5x faster, since only the report is written again);
* the time of each row of the paper-versus-ours table, slowest first (the rows a process
  computes once are timed afresh);
* the size of the self-contained report.

The load average before and after is printed: the machine may be shared.
"""

from __future__ import annotations

import argparse
import os
import platform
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="two figures only")
    args = parser.parse_args()
    names = ["fig3", "fig4"] if args.quick else ["fig3", "fig4", "fig5a"]
    print(f"machine: {platform.machine()} {platform.processor() or ''}, "
          f"{os.cpu_count()} cores, load average before {os.getloadavg()[0]:.1f}")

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
