"""Start-up time of the command line: wall time of whole processes, against ``python -c pass``.

    python benchmarks/bench_startup.py            # median of 5 runs per command
    python benchmarks/bench_startup.py --repeats 9
    python benchmarks/bench_startup.py --quick     # 3 runs per command

It reports, per command, the median wall time, the median CPU time of the process and the
ratio to ``python -c pass``.  typer 0.29 validates every option through pydantic (about
0.3 s more per command), hence the ``typer < 0.29`` of the dependencies; the version in use
is printed.

Each command runs as a fresh process (``python -m neurogel.cli.main ...``, what the
``neurogel`` script does), so the time includes the interpreter, the imports the command needs
and its computation. The commands are the help pages and ``params``, whose budget is 0.3 s wall
(the answers, ``state``, ``static``, ``threshold``, come from the full model, or from an
approximation beside it, and load its steady solvers); the baseline ``python -c pass`` measured
in the same run shows what the interpreter alone costs on this machine. The load averages (1,
5, 15 min) before and after are printed: the machine may be shared.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time

COMMANDS: dict[str, list[str]] = {
    "neurogel --help": ["--help"],
    "neurogel params": ["params"],
    "neurogel params --json": ["params", "--json"],
    "neurogel state --help": ["state", "--help"],
    "neurogel static --help": ["static", "--help"],
    "neurogel threshold --help": ["threshold", "--help"],
}
BUDGET_S = 0.3


def timed(argv: list[str], repeats: int) -> tuple[float, float]:
    """Median wall time and median CPU time (user + system of the child) of ``repeats`` runs
    of ``argv``, after one untimed run.  On a loaded machine the CPU time is the steadier
    figure: the wall time adds the waits for a core."""
    env = dict(os.environ, OPENBLAS_NUM_THREADS="1")
    subprocess.run(argv, check=True, capture_output=True, env=env)
    walls, cpus = [], []
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True, env=env)
        walls.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(walls), statistics.median(cpus)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="runs per command (median)")
    parser.add_argument("--quick", action="store_true", help="3 runs per command")
    args = parser.parse_args()
    if args.quick:
        args.repeats = 3
    import typer

    print(f"python {sys.version.split()[0]}, typer {typer.__version__}")
    print(f"load average before: {os.getloadavg()}")
    base, base_cpu = timed([sys.executable, "-c", "pass"], args.repeats)
    print(f"{'command':48s} {'wall (s)':>9s} {'cpu (s)':>8s} {'/ pass':>7s} {'budget':>7s}")
    print(f"{'python -c pass':48s} {base:9.3f} {base_cpu:8.3f} {1.0:7.1f}")
    worst = 0.0
    for label, argv in COMMANDS.items():
        t, cpu = timed([sys.executable, "-m", "neurogel.cli.main", *argv], args.repeats)
        worst = max(worst, t)
        print(f"{label:48s} {t:9.3f} {cpu:8.3f} {t / base:7.1f} "
              f"{'ok' if t <= BUDGET_S else 'OVER':>7s}")
    print(f"slowest {worst:.3f} s wall against the budget of {BUDGET_S} s")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
