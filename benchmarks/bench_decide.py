"""Time to a decided state: ``neurogel.axoplasm.simulate`` against ``solve_ivp`` BDF.

    python benchmarks/bench_decide.py [--quick]

The cases of the performance targets: eps = 1, a = w = 0.1, Qc = 0.3, Qmu = 0, from
rho = 1 on l0 = 1; a static point (Q = 0.012) and a motile one (Q = 0.06).  The reference
values are the direct steady solvers' (Chebyshev collocation, tol 1e-12: ``solve_static``
for the length, ``solve_travelling_wave`` for the velocity), independent of the time
solver.

1. neurogel with its default settings (``simulate(problem, n_cells=N)``) until it decides:
   CPU time (best of five), relative error of the decided value, steps, Newton iterations,
   and the work per step and cell from N = 100 to 6400, from rho = 1 and from the default
   start of a classification (the eps -> 0 static state where it exists).
2. The baseline at N = 400: the same semi-discretisation with ``v`` and ``V`` eliminated
   (``bench_timestep.ReducedODE``), integrated by ``solve_ivp(method="BDF")`` to the time at
   which the transient has decayed to 1e-5 of the reference (read off a neurogel run without
   decisions), at its default tolerance rtol = 1e-3 and tightened until its error is
   <= 1e-5 (or the tightest tried).

Times are CPU seconds of this process (``time.process_time``, robust to a shared host).
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time

import numpy as np
from bench_timestep import run_bdf

from neurogel.axoplasm import AxoplasmProblem, simulate, solve_static, solve_travelling_wave
from neurogel.axoplasm.timestep import default_start
from neurogel.parameters import Dimensionless

TARGET = 1e-5
BDF_RTOLS = (1e-3, 1e-4, 1e-5, 1e-6, 1e-7)
CASES = {"static": (0.012, "length"), "motile": (0.06, "velocity")}


def params(Q: float) -> Dimensionless:
    return Dimensionless(eps=1.0, a=0.1, w=0.1, Qc=0.3, Qmu=0.0, Q=Q)


def reference(p: Dimensionless, what: str) -> float:
    if what == "length":
        return solve_static(p, tol=1e-12).length
    return solve_travelling_wave(p, tol=1e-12).velocity


def best_run(problem: AxoplasmProblem, n: int, repeat: int) -> tuple[float, object]:
    best, res = math.inf, None
    for _ in range(repeat):
        t0 = time.process_time()
        res = simulate(problem, n_cells=n, n_saves=2)
        best = min(best, time.process_time() - t0)
    return best, res


def settled_time(problem: AxoplasmProblem, what: str, ref: float) -> float:
    """First time at which a run without decisions (N = 400) is within TARGET of ``ref``."""
    run = simulate(problem, n_cells=400, decide=False, n_saves=4001).to_xarray()
    values = run[what].values
    close = np.abs(values - ref) <= TARGET * abs(ref)
    later = np.flatnonzero(close)
    return float(run.time.values[later[0]]) if later.size else float(run.time.values[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="N = 100, 400, 1600; best of three")
    args = ap.parse_args()
    sizes = (100, 400, 1600) if args.quick else (100, 400, 1600, 6400)
    repeat = 3 if args.quick else 5
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f}; python {platform.python_version()}; CPU seconds")
    simulate(AxoplasmProblem(params(0.06), l0=1.0, t_end=5.0), n_cells=16)   # compile
    for name, (Q, what) in CASES.items():
        p = params(Q)
        ref = reference(p, what)
        plain = AxoplasmProblem(p, l0=1.0, t_end=2000.0)
        l0, rho0 = default_start(p)
        starts = {"rho = 1, l0 = 1": plain,
                  "default start": AxoplasmProblem(p, l0=l0, t_end=2000.0, rho0=rho0)}
        print(f"\n== {name} (Q = {Q:g}): reference {what} {ref:.12g} (collocation, tol 1e-12)")
        print(f"{'start':>16} {'N':>5} {'state':>7} {'ms':>8} {'rel err':>9} {'t decided':>9} "
              f"{'steps':>6} {'Newton':>7} {'ns/step/cell':>12}")
        ng_400 = math.nan
        for label, problem in starts.items():
            for n in sizes:
                cpu, res = best_run(problem, n, repeat)
                err = abs(getattr(res, what) - ref) / abs(ref)
                steps = res.stats["steps"]
                print(f"{label:>16} {n:>5} {res.state.value:>7} {cpu * 1e3:>8.1f} {err:>9.2g} "
                      f"{res.t_final:>9.4g} {steps:>6} {res.stats['newton_iterations']:>7} "
                      f"{cpu / steps / n * 1e9:>12.0f}")
                if n == 400 and problem is plain:
                    ng_400 = cpu
        T = settled_time(plain, what, ref)
        print(f"baseline: solve_ivp BDF on the same semi-discretisation (N = 400, graded mesh "
              f"for l0, no regrid) to t = {T:.4g}, where the transient is within {TARGET:g}")
        for rtol in BDF_RTOLS:
            cpu, value = run_bdf(plain.replace(t_end=T), 400, rtol, what)
            err = abs(value - ref) / abs(ref)
            print(f"   rtol {rtol:.0e}: {cpu * 1e3:9.1f} ms, rel err {err:.2g}, "
                  f"{cpu / ng_400:6.1f}x neurogel's default run at N = 400")
            if err <= TARGET:
                break


if __name__ == "__main__":
    main()
