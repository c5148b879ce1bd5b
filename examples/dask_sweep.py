"""Run a sweep on a Dask cluster: a LocalCluster here, or any scheduler by its address.

Each block of the sweep is one Dask task; the calling process alone writes the finished
blocks to the zarr store, so the sweep resumes after an interruption and a worker that dies
has its tasks rescheduled.  Point ``--scheduler tcp://host:8786`` at a running cluster (for
example one started with ``dask scheduler`` and ``dask worker``) to use it instead.

Run:  python examples/dask_sweep.py [--quick] [--out DIR] [--scheduler ADDRESS]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from neurogel import Dimensionless
from neurogel.sweep import Grid, parse_axis, run_sweep


def main(quick: bool, out: Path, scheduler: str | None) -> None:
    # --- Parameters: the state of the axoplasm over the tip load Q and eps ------------------
    grid = Grid(Dimensionless(), (parse_axis(f"Q=-0.01:0.08:{8 if quick else 91}"),
                                  parse_axis(f"eps=1e-3:10:{4 if quick else 41}:log")))
    store = out / f"dask_sweep{'_quick' if quick else ''}.zarr"

    # --- Run on the cluster ---------------------------------------------------------------
    workers = 1 if quick else 2
    where = {"scheduler": scheduler} if scheduler else {"dask_workers": workers}
    summary = run_sweep(grid, "metamodel", store, chunk_points=8, **where)
    print(f"{summary.total} points on {scheduler or f'a {workers}-worker LocalCluster'}: computed "
          f"{summary.computed}, resumed {summary.resumed}, states {dict(summary.counts)}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 8 x 4 grid")
    parser.add_argument("--out", type=Path, default=Path("examples-output"))
    parser.add_argument("--scheduler", default=None, help="tcp://host:port of a scheduler")
    args = parser.parse_args()
    main(args.quick, args.out, args.scheduler)
