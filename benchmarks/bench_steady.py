"""Benchmark of the direct steady solvers against the time-dependent solver, side by side.

    python benchmarks/bench_steady.py [--quick]

Three answers, each by (a) ``neurogel.axoplasm.steady`` (Chebyshev collocation + Newton) and
(b) ``neurogel.axoplasm.simulate`` (time integration) in the same run:

1. the static length at (eps, Q) = (0.1, 0.045): (b) runs from rho = 1 (the default start of
   ``classify_by_simulation``), and from the eps -> 0 state, until the static decision; a
   further baseline is ``scipy.integrate.solve_bvp`` on the same ODEs;
2. the stalling threshold Q_s at eps = 1: (b) is a secant iteration on the tip velocity of a
   long neurite (30 density layers) simulated to t = 50, until the load changes by < 1e-7;
3. the motile velocity at (eps, Q) = (1, 0.5): (b) runs from rho = 1 until the velocity
   decision.

Errors are relative to a reference of the steady solver at n = 128 and a 50 % longer domain.
Times are CPU seconds of this process (median over repeats for the steady solvers), with the
wall time beside them; ratios are of CPU times.
The other groups are the paper's defaults (w = a = 0.1, Qc = 0.3, Qmu = 0.03).

The target block times each solver at the default n = 64 and tol = 1e-8 (target <= 1 ms) at
the three points above and at the performance point eps = 1, a = w = 0.1, Qc = 0.3, Qmu = 0
(Q = 0.012 static, Q = 0.06 motile): best and median CPU time of the repeats, against
``scipy.integrate.solve_bvp`` on the same ODEs measured in the same run (tol 1e-8 for the
wave and the threshold, started from the steady solver's first iterate; the static length as
in the ratios below), median of 3 calls after a first one.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import time
from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_bvp

from neurogel.analytic import metamodel, static_eps0
from neurogel.axoplasm import (
    AxoplasmProblem,
    classify_by_simulation,
    simulate,
    solve_static,
    solve_travelling_wave,
    stalling_threshold,
)
from neurogel.axoplasm.collocation import (
    SteadySystem,
    Unknown,
    far_field_decay_rate,
    layer_guess,
    tip_scale,
)
from neurogel.axoplasm.mesh import ChebyshevMesh
from neurogel.axoplasm.timestep import default_length
from neurogel.parameters import Dimensionless

STATIC = Dimensionless(eps=0.1, Q=0.045)
THRESHOLD = Dimensionless(eps=1.0)
MOTILE = Dimensionless(eps=1.0, Q=0.5)
PERFORMANCE = {"eps": 1.0, "a": 0.1, "w": 0.1, "Qc": 0.3, "Qmu": 0.0}
REFERENCE = {"n": 128, "n_widths": 45.0}
#: The smallest degree giving 1e-6 relative accuracy at all three points (printed errors).
FAST_DEGREE = 32


def timed(func: Callable[[], object], repeats: int) -> tuple[float, float, object]:
    """Median CPU time and median wall time in seconds over ``repeats`` calls, last result.

    CPU time of this process is the figure compared: on a shared machine the wall time of a
    millisecond solve mostly measures waiting for a core.
    """
    cpu, wall, out = [], [], None
    for _ in range(repeats):
        c0, t0 = time.process_time(), time.perf_counter()
        out = func()
        cpu.append(time.process_time() - c0)
        wall.append(time.perf_counter() - t0)
    return statistics.median(cpu), statistics.median(wall), out


def bvp_length(p: Dimensionless) -> float:
    """Static length by solve_bvp on the first-order system in y = x / l (unknown l)."""
    w, a, eps = p.w, p.a, p.eps
    l0 = static_eps0.static_length(p).length
    y = np.linspace(0.0, 1.0, 100)
    u0 = np.log(static_eps0.density(l0 * y, l0, p))
    v0 = static_eps0.velocity(l0 * y, l0, p)

    def rhs(_y, Y, q):
        u, J, v, s = Y
        return np.vstack([q[0] / (1 - w) * (v - J * np.exp(-u)), q[0] * eps * (1 - np.exp(u)),
                          s, q[0] ** 2 * ((1 + a) * v - J * np.exp(-u)) / w])

    def bc(Ya, Yb, q):
        return np.array([Ya[1], Ya[2], Yb[0] - (p.Qmu - p.Q), Yb[1], Yb[3] - q[0] * (p.Q - p.Qc)])

    Y0 = np.vstack([u0, np.zeros_like(y), v0, l0 * np.gradient(v0, y)])
    sol = solve_bvp(rhs, bc, y, Y0, p=[l0], tol=1e-9, max_nodes=100000)
    return float(sol.p[0]) if sol.success else float("nan")


def bvp_far_field(p: Dimensionless, unknown: Unknown) -> float:
    """Wave velocity (``Unknown.VELOCITY``) or stalling threshold (``Unknown.LOAD``, V = 0) by
    solve_bvp on the tip-frame ODEs of :mod:`neurogel.axoplasm.collocation`, on the domain
    and from the first iterate (the layer guess) of the steady solver."""
    w, a, eps = p.w, p.a, p.eps
    V0 = metamodel.motile_velocity(p) if unknown is Unknown.VELOCITY else 0.0
    V0 = max(V0, 0.0)
    dQ0 = p.dQ if unknown is Unknown.VELOCITY else metamodel.threshold(p) - p.Qmu
    L = 30.0 / far_field_decay_rate(p, V0)
    mesh = ChebyshevMesh.for_length(64, L, tip_scale(p, V0))
    system = SteadySystem(p, mesh, unknown, length=L)
    f = system.split(layer_guess(system, L, V0, dQ0))

    def scalars(q):
        return (q[0], p.dQ) if unknown is Unknown.VELOCITY else (0.0, q[0])

    def rhs(_x, Y, q):
        V, _ = scalars(q)
        u, J, v, s = Y
        Je = J * np.exp(-u)
        return np.vstack([(v - V - Je) / (1 - w), eps * (1 - np.exp(u)), s,
                          ((1 + a) * v - V - Je) / w])

    def bc(Ya, Yb, q):
        V, dQ = scalars(q)
        return np.array([Ya[2], Ya[1] + V * np.exp(Ya[0]), Yb[0] + dQ, Yb[1],
                         Yb[3] - (dQ - p.dQc)])

    Y0 = np.vstack([f.u, f.J, f.v, mesh.Dy @ f.v / L])
    q0 = [V0 if unknown is Unknown.VELOCITY else dQ0]
    sol = solve_bvp(rhs, bc, L * mesh.y, Y0, p=q0, tol=1e-8, max_nodes=100000)
    if not sol.success:
        return float("nan")
    return float(sol.p[0]) + (0.0 if unknown is Unknown.VELOCITY else p.Qmu)


def simulated_static_length(p: Dimensionless, **options: object) -> float:
    s0 = static_eps0.static_length(p).length
    prob = AxoplasmProblem(p, l0=s0, t_end=1e5, rho0=lambda x: static_eps0.density(x, s0, p))
    return simulate(prob, n_saves=2, **options).length


def simulated_threshold(p: Dimensionless, **options: object) -> float:
    """Secant on the simulated velocity of a long neurite, from Q_s0 +- 2e-3."""
    length = 30.0 / far_field_decay_rate(p, 0.0)

    def V(Q: float) -> float:
        prob = AxoplasmProblem(p.replace(Q=Q), l0=length, t_end=50.0 / p.eps)
        return simulate(prob, decide=False, n_saves=2, **options).velocity

    q0 = static_eps0.threshold(p) - 0.03
    q1 = q0 + 4e-3
    v0, v1 = V(q0), V(q1)
    for _ in range(20):
        q0, q1, v0 = q1, q1 - v1 * (q1 - q0) / (v1 - v0), v1
        if abs(q1 - q0) < 1e-7:
            break
        v1 = V(q1)
    return q1


def row(name: str, fast: tuple[float, float], err_fast: float, base: tuple[float, float],
        err_base: float, label: str) -> None:
    """One line: CPU ms (wall ms) and relative error of both routes, and the CPU-time ratio."""
    print(f"  {name:<20} {label:<34} {base[0] * 1e3:9.1f} ms CPU ({base[1] * 1e3:8.1f} ms wall),"
          f" error {err_base:.0e} (steady {err_fast:.0e}): ratio {base[0] / fast[0]:6.0f}x")


def best_and_median(func: Callable[[], object], repeats: int) -> tuple[float, float]:
    """Best and median CPU time in seconds of ``repeats`` single calls."""
    cpu = [timed(func, 1)[0] for _ in range(repeats)]
    return min(cpu), statistics.median(cpu)


def target_block(reps: int) -> None:
    """The 1 ms target: best and median CPU per solver at n = 64, tol = 1e-8, and solve_bvp."""
    static_performance = Dimensionless(**PERFORMANCE, Q=0.012)
    cases = [
        ("static length", "(eps, Q) = (0.1, 0.045)", lambda: solve_static(STATIC, tol=1e-8).length,
         lambda: bvp_length(STATIC)),
        ("static length", "performance point, Q = 0.012",
         lambda: solve_static(static_performance, tol=1e-8).length,
         lambda: bvp_length(static_performance)),
        ("stalling threshold", "eps = 1", lambda: stalling_threshold(THRESHOLD, tol=1e-8).Q_s,
         lambda: bvp_far_field(THRESHOLD, Unknown.LOAD)),
        ("stalling threshold", "performance point",
         lambda: stalling_threshold(Dimensionless(**PERFORMANCE), tol=1e-8).Q_s,
         lambda: bvp_far_field(Dimensionless(**PERFORMANCE), Unknown.LOAD)),
        ("motile velocity", "(eps, Q) = (1, 0.5)",
         lambda: solve_travelling_wave(MOTILE, tol=1e-8).velocity,
         lambda: bvp_far_field(MOTILE, Unknown.VELOCITY)),
        ("motile velocity", "performance point, Q = 0.06",
         lambda: solve_travelling_wave(Dimensionless(**PERFORMANCE, Q=0.06), tol=1e-8).velocity,
         lambda: bvp_far_field(Dimensionless(**PERFORMANCE, Q=0.06), Unknown.VELOCITY)),
    ]
    print(f"target: n = 64, tol = 1e-8, best / median CPU of {reps * 10} calls (target <= 1 ms),"
          " against solve_bvp (tol 1e-8; median of 3 calls after one) in the same run:")
    for name, point, solve, baseline in cases:
        value = solve()
        best, median = best_and_median(solve, reps * 10)
        baseline()  # solve_bvp's first call in a process costs several times the later ones
        bvp_cpu, _, bvp_value = timed(baseline, 3)
        print(f"  {name:<20} {point:<30} {best * 1e3:5.2f} / {median * 1e3:5.2f} ms;"
              f" solve_bvp {bvp_cpu * 1e3:7.1f} ms (relative difference"
              f" {abs(bvp_value / value - 1):.0e}): ratio {bvp_cpu / median:5.0f}x (median)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer repeats")
    args = parser.parse_args()
    reps = 3 if args.quick else 15
    print(f"machine: {platform.machine()} {platform.processor() or ''}, {os.cpu_count()} cores,"
          f" load average {os.getloadavg()[0]:.1f}; python {platform.python_version()}")
    classify_by_simulation(Dimensionless(eps=1.0, Q=0.0), n_cells=16)  # compile the kernels

    steady = {
        "static length": (lambda **o: solve_static(STATIC, **o).length),
        "stalling threshold": (lambda **o: stalling_threshold(THRESHOLD, **o).Q_s),
        "motile velocity": (lambda **o: solve_travelling_wave(MOTILE, **o).velocity),
    }
    fast: dict[str, tuple[tuple[float, float], float]] = {}
    for name, solve in steady.items():
        ref = solve(**REFERENCE)
        for n in (64, FAST_DEGREE):
            *t, value = timed(lambda solve=solve, n=n: solve(n=n), reps)
            err = abs(value / ref - 1)
            print(f"{name:<22} steady n = {n:3d}: {t[0] * 1e3:6.2f} ms CPU ({t[1] * 1e3:6.1f} ms"
                  f" wall), relative error {err:.1e}")
            fast[name] = (t, err), ref

    target_block(reps)

    def compare(name: str, label: str, func: Callable[[], float]) -> None:
        (t, err), ref = fast[name]
        *tb, value = timed(func, 1)
        row(name, t, err, tb, abs(value / ref - 1), label)

    print(f"ratios against the steady solver at n = {FAST_DEGREE} (CPU time):")
    compare("static length", "simulate from rho = 1 (t_end 3e4)",
            lambda: classify_by_simulation(STATIC, l0=default_length(STATIC), t_end=3e4).length)
    compare("static length", "simulate from the eps->0 state",
            lambda: simulated_static_length(STATIC))
    compare("static length", "simulate from eps->0, 800 cells",
            lambda: simulated_static_length(STATIC, n_cells=800, rtol=1e-9, static_tol=1e-9))
    compare("static length", "solve_bvp (tol 1e-9)", lambda: bvp_length(STATIC))
    compare("stalling threshold", "simulate + secant", lambda: simulated_threshold(THRESHOLD))
    compare("motile velocity", "simulate from rho = 1",
            lambda: classify_by_simulation(MOTILE).velocity)
    if not args.quick:
        compare("stalling threshold", "simulate + secant, 800 cells",
                lambda: simulated_threshold(THRESHOLD, n_cells=800, rtol=1e-9))
        compare("motile velocity", "simulate from rho = 1, 800 cells",
                lambda: classify_by_simulation(MOTILE, n_cells=800, rtol=1e-9,
                                               motile_tol=1e-8).velocity)
    print(f"load average after: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
