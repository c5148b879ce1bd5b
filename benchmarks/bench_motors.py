"""Benchmark of the motor model on the axoplasm's engine (one command:
``python benchmarks/bench_motors.py``; ``--quick`` for 50 cells).

1. The motor model with homogeneous motors (c = c_bar), which is the axoplasm's model on the
   compiled step loop, against ``neurogel.axoplasm.simulate`` at equal resolution (uniform
   mesh): the baseline.
2. The motor model with its motor field (``MotorDiscretization``) on the compiled step loop
   with both tableaus, and on the engine's Python reference stepper (``compiled=False``),
   beside the axoplasm on that Python stepper.
Each row gives wall time (best of three), steps, residual evaluations and the error of
l(t_end) against the same solver on the same grid at a tolerance 100 times tighter, and the
ratio to the baseline.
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


def _timed(fn, repeats: int = 3):  # type: ignore[no-untyped-def]
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - start)
    return out, best


def _motor(n: int, motors: MotorParameters, method: str, rtol: float,  # type: ignore[no-untyped-def]
           compiled: bool = True):
    pb = MotorProblem(P, motors, l0=L0, t_end=T_END, n_cells=n, t_eval=(0.0, T_END), rtol=rtol,
                      atol=rtol * 1e-2)
    r, dt = _timed(lambda: simulate(pb, method=method, compiled=compiled))
    return float(r.length[-1]), dt, r.stats


def _axoplasm(n: int, rtol: float, compiled: bool = True):  # type: ignore[no-untyped-def]
    pb = axoplasm.AxoplasmProblem(P, l0=L0, t_end=T_END)
    r, dt = _timed(lambda: axoplasm.simulate(pb, n_cells=n, uniform=True, decide=False,
                                             rtol=rtol, atol=rtol * 1e-2, compiled=compiled,
                                             save_times=[0.0, T_END]))
    return float(r.to_xarray().length.values[-1]), dt, r.stats


def main() -> None:
    import argparse

    ap = argparse.ArgumentParser(description="Motor model on the axoplasm's engine.")
    ap.add_argument("--quick", action="store_true", help="50 cells instead of 100")
    n, rtol = (50 if ap.parse_args().quick else 100), 1e-6
    print(f"load average before: {os.getloadavg()[0]:.1f}; n_cells = {n}, rtol = {rtol:g}, "
          f"eps = {P.eps:g}, Q = {P.Q:g}, l0 = {L0:g}, t_end = {T_END:g}")
    hom = MotorParameters(D=math.inf)
    dyn = MotorParameters(D=0.1, tau_c=1.0, c_tip=1.0)
    _motor(8, dyn, "esdirk3", rtol)          # compile and import outside the timings
    _motor(8, dyn, "esdirk3", rtol, compiled=False)
    _axoplasm(8, rtol)
    ref_axo = _axoplasm(n, rtol * 1e-2)[0]
    ref_dyn = {m: _motor(n, dyn, m, rtol * 1e-2)[0] for m in ("esdirk3", "trbdf2")}
    rows = [
        ("axoplasm.simulate (c = c_bar)", _axoplasm(n, rtol), ref_axo),
        ("motors, c = c_bar (compiled loop)", _motor(n, hom, "esdirk3", rtol), ref_axo),
        ("motors esdirk3, dynamic c", _motor(n, dyn, "esdirk3", rtol), ref_dyn["esdirk3"]),
        ("motors trbdf2, dynamic c", _motor(n, dyn, "trbdf2", rtol), ref_dyn["trbdf2"]),
        ("axoplasm, Python stepper", _axoplasm(n, rtol, compiled=False), ref_axo),
        ("motors esdirk3, dynamic c, Python", _motor(n, dyn, "esdirk3", rtol, compiled=False),
         ref_dyn["esdirk3"]),
    ]
    base = rows[0][1][1]
    print(f"{'solver':36s} {'time s':>8s} {'/axoplasm':>9s} {'steps':>6s} {'rhs':>6s} "
          f"{'l(t_end)':>12s} {'error':>9s}")
    for name, (length, dt, stats), ref in rows:
        print(f"{name:36s} {dt:8.3f} {dt / base:9.2f} {stats['steps']:6d} "
              f"{stats['rhs_evaluations']:6d} {length:12.8f} {abs(length - ref):9.2e}")
    print(f"c = c_bar: motors vs axoplasm l(t_end) differ by "
          f"{abs(rows[1][1][0] - rows[0][1][0]):.2e} (same model, same engine)")
    print(f"dynamic c: Python stepper / compiled loop (esdirk3): "
          f"{rows[5][1][1] / rows[2][1][1]:.2f}; dynamic c / c = c_bar (compiled): "
          f"{rows[2][1][1] / rows[1][1][1]:.2f}")
    print(f"load average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
