"""Start-up time of the command line: wall time of whole processes, against ``python -c pass``.

    python benchmarks/bench_startup.py            # median of 5 runs per command
    python benchmarks/bench_startup.py --repeats 9

Each command runs as a fresh process (``python -m neurogel.cli.main ...``, what the
``neurogel`` script does), so the time includes the interpreter, the imports the command
needs and its computation.  The commands are the help page and the closed forms, whose budget
is 0.3 s wall; the baseline ``python -c pass`` measured in the same run shows what the
interpreter alone costs on this machine.  The load averages (1, 5, 15 min) before and after are
printed: the machine may be shared.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time

COMMANDS: dict[str, list[str]] = {
    "neurogel --help": ["--help"],
    "neurogel params": ["params"],
    "neurogel params --json": ["params", "--json"],
    "neurogel state": ["state"],
    "neurogel static --Q 0.04 --route eps0 --json": ["static", "--Q", "0.04", "--route", "eps0",
                                                      "--json"],
    "neurogel threshold --route metamodel": ["threshold", "--route", "metamodel"],
}
BUDGET_S = 0.3


def wall(argv: list[str], repeats: int) -> float:
    """Median wall time of ``repeats`` runs of ``argv`` (one untimed run first)."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    subprocess.run(argv, check=True, capture_output=True, env=env)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True, env=env)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="runs per command (median)")
    args = parser.parse_args()
    print(f"load average before: {os.getloadavg()}")
    base = wall([sys.executable, "-c", "pass"], args.repeats)
    print(f"{'command':48s} {'wall (s)':>9s} {'- python':>9s} {'budget':>7s}")
    print(f"{'python -c pass':48s} {base:9.3f} {0.0:9.3f}")
    worst = 0.0
    for label, argv in COMMANDS.items():
        t = wall([sys.executable, "-m", "neurogel.cli.main", *argv], args.repeats)
        worst = max(worst, t)
        print(f"{label:48s} {t:9.3f} {t - base:9.3f} {'ok' if t <= BUDGET_S else 'OVER':>7s}")
    print(f"slowest {worst:.3f} s against the budget of {BUDGET_S} s "
          f"({worst / base:.1f}x python -c pass)")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
