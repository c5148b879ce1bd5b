"""Build the (Q, eps) phase diagram of the axoplasm (Fig. 5(a)) and resume it.

The sweep writes every finished block to a zarr store; running the script again (or after
an interruption) computes only the points that are missing.  The full route solves the
steady problems at every point (static state or travelling wave, with the stall threshold
Q_s(eps) found once per eps); the meta-model is the paper's dashed line.

Run:  python examples/phase_diagram.py [--quick] [--out DIR] [--route full|metamodel]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from neurogel import Dimensionless
from neurogel.sweep import Grid, open_dataset, parse_axis, run_sweep


def main(quick: bool, out: Path, method: str) -> None:
    # --- Parameters (a = 0.1, w = 0.1, Qc - Qmu = 0.3) -------------------------------------
    base = Dimensionless(a=0.1, w=0.1, Qc=0.3, Qmu=0.0)
    n_q, n_eps = (6, 3) if quick else (41, 13)
    grid = Grid(base, (parse_axis(f"Q=-0.01:0.05:{n_q}"), parse_axis(f"eps=1e-3:10:{n_eps}:log")))
    store = out / f"phase_{method}{'_quick' if quick else ''}.zarr"

    # --- Sweep, then sweep again: the second run finds everything in the store --------------
    first = run_sweep(grid, method, store, workers=1)
    print(f"first run: computed {first.computed}, resumed {first.resumed}, "
          f"states {dict(first.counts)}")
    again = run_sweep(grid, method, store, workers=1)
    print(f"second run: computed {again.computed}, resumed {again.resumed}")

    # --- Read the store as an xarray Dataset --------------------------------------------------
    ds = open_dataset(store)
    print(ds["state"].sel(eps=ds.eps[0]).values)
    print(f"store {store}: variables {sorted(ds.data_vars)}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 6 x 3 grid")
    parser.add_argument("--out", type=Path, default=Path("examples-output"))
    parser.add_argument("--route", default="full",
                        choices=["full", "simulation", "metamodel", "eps0"])
    args = parser.parse_args()
    main(args.quick, args.out, args.route)
