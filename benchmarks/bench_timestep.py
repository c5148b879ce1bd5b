"""Benchmark of the time-dependent axoplasm solver against two baselines, side by side.

    python benchmarks/bench_timestep.py [--quick | --lu]

(1) the paper's explicit scheme (Appendix B): uniform grid, first-order upwind fluxes,
    explicit Euler with the step set by the CFL and diffusion limits; when it would take too
    long it is timed over a measured window of steps and extrapolated by its step count;
(2) a method-of-lines baseline: ``scipy.integrate.solve_ivp(method="BDF")`` on the same
    semi-discretisation as neurogel, the cortical velocity eliminated by a banded solve in
    every right-hand side (the ODE Jacobian is then dense);
(3) ``neurogel.axoplasm.simulate`` (its default ESDIRK3 pair, compiled step loop, on the
    banded DAE).

``--lu`` instead times the Python reference stepper of (3) with its bordered banded LU
against the same run with the general sparse LU (SuperLU, natural order) it replaced, and
the compiled step loop on the same runs, best of five each, in this process.

Times are CPU seconds of this process (``time.process_time``, robust to a shared host).

Each is taken to a static length and to a motile velocity at t = T; (2) and (3) are
tightened until their relative error against a converged reference of the same
discretisation (neurogel, rtol = 1e-11) is below 1e-6.  The explicit scheme is a different
(first-order) discretisation: its error is against the same references.
"""

from __future__ import annotations

import argparse
import math
import os
import platform
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import solve_banded
from scipy.sparse.linalg import splu

from neurogel.analytic import static_eps0
from neurogel.axoplasm import AxoplasmProblem, SolverOptions, simulate
from neurogel.axoplasm.discretization import Discretization
from neurogel.axoplasm.grid import graded_mesh
from neurogel.axoplasm.problem import tip_layer
from neurogel.parameters import Dimensionless

TARGET = 1e-6
WINDOW = 5.0                                # CPU seconds of explicit steps before extrapolating
RTOLS = (1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 3e-7, 1e-7, 3e-8, 1e-8, 1e-9)   # loosest first
STATIC = Dimensionless(w=0.5, a=1.0, eps=0.1, Q=0.08, Qc=0.3, Qmu=0.03)
MOTILE = Dimensionless(w=0.1, a=0.1, eps=0.01, Q=0.1, Qc=0.3, Qmu=0.03)


def cases() -> dict[str, tuple[AxoplasmProblem, str]]:
    s0 = static_eps0.static_length(STATIC).length
    static = AxoplasmProblem(STATIC, l0=s0, t_end=3000.0,
                             rho0=lambda x: static_eps0.density(x, s0, STATIC))
    l0 = 30.0
    motile = AxoplasmProblem(MOTILE, l0=l0, t_end=10.0 / MOTILE.eps, rho0=lambda x: 1.0 + (
        MOTILE.tip_density - 1.0) * np.exp((x - l0) / 2.0))
    return {"static length": (static, "length"), "motile velocity": (motile, "velocity")}


# ---------------------------------------------------------------------- (3) neurogel
def run_neurogel(prob: AxoplasmProblem, n: int, rtol: float, compiled: bool = True
                 ) -> tuple[float, float]:
    opts = SolverOptions(n_cells=n, rtol=rtol, atol=rtol * 1e-2, regrid_factor=math.inf,
                         decide=False, compiled=compiled)
    t0 = time.process_time()
    res = simulate(prob, opts, n_saves=2)
    elapsed = time.process_time() - t0
    return elapsed, res


# ---------------------------------------------------------------------- (2) MOL + BDF
class ReducedODE:
    """The same semi-discretisation with v and V eliminated: y = (rho_hat, l)."""

    def __init__(self, prob: AxoplasmProblem, n: int) -> None:
        p = prob.params
        self.disc = Discretization(p, graded_mesh(n, prob.l0, tip_layer(p)))
        self.n = n
        self.calls = 0

    def velocity(self, r: np.ndarray, length: float) -> np.ndarray:
        """Solve the momentum rows (tridiagonal in v_1..v_N) for given rho_hat and l."""
        d, p, n = self.disc, self.disc.p, self.n
        h, dual_x = d.h, length * d.dual
        lower = np.zeros(n)
        upper = np.zeros(n)
        diag = -p.w / (length * h) / dual_x - p.a
        diag[:-1] -= p.w / (length * h[1:]) / dual_x[:-1]
        upper[1:] = p.w / (length * h[1:]) / dual_x[:-1]
        lower[:-1] = p.w / (length * h[1:]) / dual_x[1:]
        logr = np.log(r)
        grad_log = np.append(np.diff(logr), math.log(length) + p.Qmu - p.Q - logr[-1])
        rhs = (1.0 - p.w) * grad_log / dual_x
        rhs[-1] -= p.w * (p.Q - p.Qc) / dual_x[-1]
        return solve_banded((1, 1), np.vstack((upper, diag, lower)), rhs)

    def __call__(self, t: float, y: np.ndarray) -> np.ndarray:
        self.calls += 1
        d, n = self.disc, self.n
        r, length = y[:n], y[n]
        if np.any(r <= 0.0) or length <= 0.0:
            return np.full_like(y, np.nan)
        v = self.velocity(r, length)
        V = d.stefan_velocity(r, v[-1], length, d.p.Q)
        z = d.pack(r, v, length, V, 0.0, d.p.Q)
        f = d.rhs(z)
        return np.append(f[0:2 * n:2], f[d.il])

    def initial(self, prob: AxoplasmProblem) -> np.ndarray:
        m = self.disc.mesh
        rho = prob.initial_density(prob.l0 * m.centers)
        return np.append(prob.l0 * rho, prob.l0)

    def observe(self, y: np.ndarray, what: str) -> float:
        if what == "length":
            return float(y[self.n])
        v = self.velocity(y[:self.n], y[self.n])
        return float(self.disc.stefan_velocity(y[:self.n], v[-1], y[self.n], self.disc.p.Q))


def run_bdf(prob: AxoplasmProblem, n: int, rtol: float, what: str) -> tuple[float, float]:
    ode = ReducedODE(prob, n)
    y0 = ode.initial(prob)
    t0 = time.process_time()
    sol = solve_ivp(ode, (0.0, prob.t_end), y0, method="BDF", rtol=rtol,
                    atol=rtol * 1e-2 * np.abs(y0).max(), t_eval=[prob.t_end])
    elapsed = time.process_time() - t0
    return elapsed, ode.observe(sol.y[:, -1], what) if sol.success else math.nan


# ---------------------------------------------------------------------- (1) explicit
def run_explicit(prob: AxoplasmProblem, n: int, what: str, budget_s: float
                 ) -> tuple[float, float, bool, int]:
    """Paper's scheme on a uniform grid; returns (seconds, value, extrapolated, steps)."""
    p = prob.params
    y = (np.arange(n) + 0.5) / n
    faces = np.linspace(0.0, 1.0, n + 1)
    dy = 1.0 / n
    r = prob.l0 * prob.initial_density(prob.l0 * y)
    length = prob.l0
    t, steps = 0.0, 0
    t0 = time.process_time()
    while t < prob.t_end:
        # velocity on the faces (momentum rows of the uniform grid)
        dx = length * dy
        logr = np.log(r)
        grad = np.append(np.diff(logr), math.log(length) + p.Qmu - p.Q - logr[-1])
        dual = np.full(n, dx)
        dual[-1] = 0.5 * dx
        diag = np.full(n, -2.0 * p.w / dx / dx - p.a)
        diag[-1] = -p.w / dx / dual[-1] - p.a
        off = np.full(n, p.w / dx / dx)
        lower = off.copy()
        lower[-2] = p.w / dx / dual[-1]
        rhs = (1.0 - p.w) * grad / dual
        rhs[-1] -= p.w * (p.Q - p.Qc) / dual[-1]
        upper = off.copy()
        upper[0] = 0.0
        lower[-1] = 0.0
        v = solve_banded((1, 1), np.vstack((upper, diag, lower)), rhs)
        r_tip = length * math.exp(p.Qmu - p.Q)
        V = v[-1] - (1.0 - p.w) * (r_tip - r[-1]) / (0.5 * dy) / (length * r_tip)
        u = v[:-1] - faces[1:-1] * V
        D = (1.0 - p.w) / length
        flux = np.zeros(n + 1)
        flux[1:-1] = (np.where(u > 0, u * r[:-1], u * r[1:]) - D * np.diff(r) / dy) / length
        # CFL: diffusion, advection and the source together (forward Euler stability);
        # the Stefan feedback on the last cell doubles the diffusive rate there
        dt = 0.25 / (2.0 * (1.0 - p.w) / (length * dy) ** 2 + np.abs(u).max() / (length * dy)
                    + p.eps)
        dt = min(dt, prob.t_end - t)
        r = r + dt * (-np.diff(flux) / dy + p.eps * (length - r))
        length += dt * V
        t += dt
        steps += 1
        if time.process_time() - t0 > budget_s and t < prob.t_end:
            rate = (time.process_time() - t0) / t          # seconds per unit time
            return rate * prob.t_end, math.nan, True, int(steps * prob.t_end / t)
    value = length if what == "length" else V
    return time.process_time() - t0, value, False, steps


def compare_lu(n: int) -> None:
    """The Python reference stepper with the bordered banded LU versus the same runs with the
    general sparse LU (SuperLU) it replaced, and the compiled step loop on the same runs."""
    banded = Discretization.newton_factor

    def superlu(self: Discretization, jac: object, hd: float) -> object:
        return splu(self.newton_matrix(jac, hd), permc_spec="NATURAL")

    print(f"\n== Newton matrix LU at N = {n} (CPU s, best of 5)")
    for name, (prob, what) in cases().items():
        rtol = 1e-5 if what == "length" else 1e-6
        best = {}
        for label, factor in (("SuperLU", superlu), ("banded", banded)) * 2:
            Discretization.newton_factor = factor
            t = min(run_neurogel(prob, n, rtol, compiled=False)[0] for _ in range(5))
            best[label] = min(best.get(label, math.inf), t)
        Discretization.newton_factor = banded
        compiled = min(run_neurogel(prob, n, rtol)[0] for _ in range(5))
        print(f"{name:>16}: Python stepper with SuperLU {best['SuperLU']:.4f}, with the banded "
              f"LU {best['banded']:.4f} (ratio {best['SuperLU'] / best['banded']:.2f}); "
              f"compiled loop {compiled:.4f} ({best['banded'] / compiled:.2f}x the Python "
              "stepper)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="N = 100, 400 only")
    ap.add_argument("--lu", action="store_true", help="banded LU versus SuperLU at N = 400")
    args = ap.parse_args()
    if args.lu:
        run_neurogel(cases()["motile velocity"][0], 16, 1e-4)      # compile the kernels
        compare_lu(400)
        return
    sizes = (100, 400) if args.quick else (100, 400, 1600)
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f}; python {platform.python_version()}; CPU seconds")
    run_neurogel(cases()["motile velocity"][0], 16, 1e-4)      # compile the kernel
    for name, (prob, what) in cases().items():
        print(f"\n== {name} at t = {prob.t_end:g}  (target relative error {TARGET:g})")
        print(f"{'N':>5} {'explicit s':>12} {'BDF s':>9} {'neurogel s':>10} {'expl/ng':>9} "
              f"{'BDF/ng':>7} {'err expl':>9} {'err BDF':>9} {'err ng':>9} {'ng us/N':>8} "
              f"{'rtol BDF':>8} {'rtol ng':>8}")
        for n in sizes:
            ref = getattr(run_neurogel(prob, n, 1e-11)[1], what)
            for rtol in RTOLS:
                t_ng, res = run_neurogel(prob, n, rtol)
                err_ng = abs(getattr(res, what) - ref) / abs(ref)
                if err_ng <= TARGET:
                    break
            # best of five (neurogel) and of three (BDF): CPU times on this shared host vary
            # by up to 30 % from run to run
            t_ng = min([t_ng] + [run_neurogel(prob, n, rtol)[0] for _ in range(4)])
            rtol_ng = rtol
            for rtol in RTOLS:
                t_bdf, val = run_bdf(prob, n, rtol, what)
                err_bdf = abs(val - ref) / abs(ref)
                if err_bdf <= TARGET:
                    break
            if t_bdf < 30.0:
                t_bdf = min([t_bdf] + [run_bdf(prob, n, rtol, what)[0] for _ in range(2)])
            t_ex, val_ex, extrap, steps = run_explicit(prob, n, what, budget_s=WINDOW)
            err_ex = abs(val_ex - ref) / abs(ref) if not extrap else math.nan
            mark = "*" if extrap else " "
            print(f"{n:>5} {t_ex:>11.3g}{mark} {t_bdf:>9.3g} {t_ng:>10.3g} {t_ex / t_ng:>9.3g} "
                  f"{t_bdf / t_ng:>7.3g} {err_ex:>9.2g} {err_bdf:>9.2g} {err_ng:>9.2g} "
                  f"{t_ng / n * 1e6:>8.3g} {rtol:>8.0e} {rtol_ng:>8.0e}")
            if extrap:
                print(f"      * explicit timed over {WINDOW:g} s and extrapolated to "
                      f"{steps:.3g} steps")


if __name__ == "__main__":
    main()
