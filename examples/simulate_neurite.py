"""Simulate the free-boundary problem: collapse, static and motile axoplasm (Appendix B).

A neurite of initial length l0 with uniform density is integrated in time (finite volumes in
y = x/l, Eqs. eq:evol:matter and eq:evol:momentum) under a fixed tip load Q below Qmu,
between the thresholds, and above Q_s; the solver stops once the state is decided.  A
second run couples the tip to the growth cone (Sec. III), so that the load is set at every
instant by V_gc(Q) = dl/dt.

Run:  python examples/simulate_neurite.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from neurogel import Dimensionless
from neurogel.analytic import metamodel
from neurogel.axoplasm import (
    AxoplasmProblem,
    SolverOptions,
    TipCoupling,
    simulate,
    solve_static,
    write_dataset,
)


def main(quick: bool, out: Path) -> None:
    # --- Parameters: a faster turnover than the paper's eps = 1e-3 keeps the runs short ----
    p = Dimensionless(eps=0.05)
    options = SolverOptions(n_cells=40 if quick else 120)
    print(f"Qmu = {p.Qmu:g}, meta-model Q_s = {metamodel.threshold(p):.4f}")

    # --- Problem and solver, one run per load -------------------------------------------
    for Q in (0.0, 0.04, 0.1):
        problem = AxoplasmProblem(p.replace(Q=Q), l0=10.0, t_end=20000.0)
        res = simulate(problem, options)
        print(f"Q = {Q:5.3f}: {res.state.value:9s} l = {res.length:8.4f}  "
              f"V = {res.velocity:+.4f}  t = {res.t_final:7.1f}  [{res.status.name}] "
              f"{res.message}")
    # The long-time limit of the static run against the steady solver (Eq. static_syst):
    print(f"steady solver at Q = 0.04: l = {solve_static(p.replace(Q=0.04)).length:.4f}")

    # --- The whole neurite: tip load set by the growth cone ------------------------------
    pulled = p.replace(vp=0.3)
    problem = AxoplasmProblem(pulled, l0=10.0, t_end=20000.0,
                              coupling=TipCoupling.growth_cone(pulled))
    res = simulate(problem, options)
    ds = res.to_xarray()
    print(f"growth cone (vp = 0.3): {res.state.value}, V = {res.velocity:.4f}, tip load "
          f"Q = {float(ds['Q'][-1]):.4f}")
    out.mkdir(parents=True, exist_ok=True)
    path = write_dataset(ds, out / "simulation.zarr")
    print(f"wrote {path} ({ds.sizes['time']} saved times)")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="coarser mesh")
    parser.add_argument("--out", type=Path, default=Path("examples-output"))
    args = parser.parse_args()
    main(args.quick, args.out)
