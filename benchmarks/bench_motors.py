"""Benchmark of the motor-model solvers (one command: ``python benchmarks/bench_motors.py``).

1. The time-dependent three-field solver with homogeneous motors (c = c_bar) against the
   c = c_bar solver ``neurogel.axoplasm.simulate`` at equal resolution (uniform mesh).
2. Dynamic motors against homogeneous motors in the same solver (the cost of the motor field).
3. The SDIRK2 stepper on the sparse DAE against ``scipy.integrate.solve_ivp`` (BDF) on the
   reduced ODE form of the same discretisation.
Each row gives wall time, steps and the error of l(t_end) against a reference computed in the
same run (same grid, tolerance 100 times tighter), and ratios to the baseline.
"""

from __future__ import annotations

import math
import os
import time

from neurogel import axoplasm
from neurogel.motors import MotorParameters, MotorProblem, simulate
from neurogel.parameters import Dimensionless

P = Dimensionless(eps=1.0, Q=0.05)
T_END, L0 = 5.0, 1.0


def _timed(fn):  # type: ignore[no-untyped-def]
    start = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - start


def _motor(n: int, motors: MotorParameters, method: str, rtol: float):  # type: ignore[no-untyped-def]
    pb = MotorProblem(P, motors, l0=L0, t_end=T_END, n_cells=n, t_eval=(0.0, T_END), rtol=rtol,
                      atol=rtol * 1e-3)
    r, dt = _timed(lambda: simulate(pb, method=method))
    return float(r.length[-1]), dt, r.stats


def _axoplasm(n: int, rtol: float):  # type: ignore[no-untyped-def]
    pb = axoplasm.AxoplasmProblem(P, l0=L0, t_end=T_END)
    r, dt = _timed(lambda: axoplasm.simulate(pb, n_cells=n, uniform=True, decide=False,
                                             rtol=rtol, atol=rtol * 1e-2,
                                             save_times=[0.0, T_END]))
    return float(r.to_xarray().length.values[-1]), dt, r.stats


def main() -> None:
    import argparse

    ap = argparse.ArgumentParser(description="Motor model against the c = c_bar solver.")
    ap.add_argument("--quick", action="store_true", help="50 cells instead of 100")
    n, rtol = (50 if ap.parse_args().quick else 100), 1e-6
    print(f"load average before: {os.getloadavg()[0]:.1f}; n_cells = {n}, rtol = {rtol:g}, "
          f"eps = {P.eps:g}, Q = {P.Q:g}, l0 = {L0:g}, t_end = {T_END:g}")
    hom = MotorParameters(D=math.inf)
    dyn = MotorParameters(D=0.1, tau_c=1.0, c_tip=1.0)
    ref_hom = _motor(n, hom, "sdirk2", rtol * 1e-2)[0]
    ref_axo = _axoplasm(n, rtol * 1e-2)[0]
    ref_dyn = _motor(n, dyn, "sdirk2", rtol * 1e-2)[0]
    rows = [
        ("axoplasm.simulate (c = c_bar)", _axoplasm(n, rtol), ref_axo),
        ("motors sdirk2, c = c_bar", _motor(n, hom, "sdirk2", rtol), ref_hom),
        ("motors solve_ivp BDF, c = c_bar", _motor(n, hom, "bdf", rtol), ref_hom),
        ("motors sdirk2, dynamic c", _motor(n, dyn, "sdirk2", rtol), ref_dyn),
        ("motors solve_ivp BDF, dynamic c", _motor(n, dyn, "bdf", rtol), ref_dyn),
    ]
    base = rows[0][1][1]
    print(f"{'solver':36s} {'time s':>8s} {'/axoplasm':>9s} {'steps':>6s} {'rhs':>6s} "
          f"{'l(t_end)':>12s} {'error':>9s}")
    for name, (length, dt, stats), ref in rows:
        steps = str(stats.get("n_steps", stats.get("steps", "-")))
        rhs = stats.get("n_rhs", stats.get("rhs_evaluations", -1))
        print(f"{name:36s} {dt:8.3f} {dt / base:9.2f} {steps:>6s} {rhs:6d} {length:12.8f} "
              f"{abs(length - ref):9.2e}")
    print(f"c = c_bar: motors vs axoplasm l(t_end) differ by {abs(ref_hom - ref_axo):.2e} "
          "(discretisation)")
    print(f"sdirk2 / BDF on the motor field: {rows[3][1][1] / rows[4][1][1]:.2f}; dynamic / "
          f"homogeneous motors (sdirk2): {rows[3][1][1] / rows[1][1][1]:.2f}")
    print(f"load average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
