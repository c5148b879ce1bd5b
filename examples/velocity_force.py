"""Velocity-force relations of the axoplasm: the solid, fluid and general cases (Fig. 3).

Parameters: the paper's defaults (a = 0.1, eps = 1e-3, w = 0.1, Qc = 0.3, Qmu = 0.03).
Closed forms: the no-cortex travelling wave (w -> 0), the no-microtubule fluid (w -> 1) and
the meta-model of Sec. II.H with its two thresholds Qmu and Q_s.

Run:  python examples/velocity_force.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from neurogel import Dimensionless
from neurogel.analytic import fluid, metamodel, solid


def main(quick: bool, out: Path) -> None:
    # --- Parameters --------------------------------------------------------------------
    p = Dimensionless()
    loads = np.linspace(-0.05, 0.4, 10 if quick else 46)

    # --- The three velocity-force relations ---------------------------------------------
    v_solid = [solid.tip_velocity(p.a, p.eps, q, p.Qmu) for q in loads]
    v_fluid = [fluid.limiting_velocity(p.a, q, p.Qc) for q in loads]
    v_meta = [metamodel.motile_velocity(p.replace(Q=q)) for q in loads]
    print(f"thresholds: Qmu = {p.Qmu:g}, Q_s = {metamodel.threshold(p):.5f} (meta-model), "
          f"Qc = {p.Qc:g}")
    print(f"{'Q':>8} {'V solid':>10} {'V fluid':>10} {'V meta':>10}")
    for q, a, b, c in zip(loads, v_solid, v_fluid, v_meta, strict=True):
        print(f"{q:8.3f} {a:10.4f} {b:10.4f} {c:10.4f}")

    # --- Figure -------------------------------------------------------------------------
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(loads, v_solid, label="w -> 0 (solid)")
    ax.plot(loads, v_fluid, label="w -> 1 (fluid)")
    ax.plot(loads, v_meta, label="meta-model, w = 0.1")
    ax.axhline(0, color="k", lw=0.5)
    ax.set(xlabel="tip load Q", ylabel="tip velocity V")
    ax.legend(frameon=False)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "velocity_force.png", dpi=120, bbox_inches="tight")
    print(f"wrote {out / 'velocity_force.png'}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer points")
    parser.add_argument("--out", type=Path, default=Path("examples-output"))
    args = parser.parse_args()
    main(args.quick, args.out)
