"""Propagate the parameter uncertainty of Table I to the state of the whole neurite.

The measured ranges of Table I (E, E tau, zeta_c, chi c, L) are sampled with a fixed seed;
each sample is mapped to the dimensionless groups and to the neurite state (full model).
The result is the probability of each state with its confidence interval, the distribution
of the velocity of the motile neurites, and the Sobol' indices saying which coefficient the
velocity depends on most.

Run:  python examples/uncertainty.py [--quick] [--out DIR]
"""

from __future__ import annotations

import argparse
from pathlib import Path

from neurogel.uq import ParameterSpace, propagate
from neurogel.uq.sensitivity import ranking, sobol_indices


def main(quick: bool, out: Path) -> None:
    # --- The parameter space: every measured range of Table I --------------------------------
    space = ParameterSpace.table_i()
    n = 256 if quick else 4096
    print("varying:", ", ".join(space.names))

    # --- Forward propagation, resumable in a zarr store -----------------------------------
    store = out / f"uq_{n}.zarr"
    res = propagate(space, n, seed=1, store=store)
    for state in ("collapse", "static", "motile"):
        e = res.probability(state)
        print(f"P({state:8s}) = {e.value:.3f}  [{e.low:.3f}, {e.high:.3f}]  (n = {e.n})")
    q = res.summary["velocity_quantile"].sel(bound="estimate")
    print("motile velocity quantiles (um/h):",
          ", ".join(f"{float(k):.2f}: {float(v):.3g}" for k, v in zip(q["quantile"], q.values,
                                                                      strict=True)))

    # --- Which coefficient matters: Sobol' total indices of the velocity --------------------
    indices = sobol_indices(space, 64 if quick else 1024, outputs=["velocity"], seed=1,
                            num_resamples=50 if quick else 200)
    for name, st in ranking(indices, "velocity"):
        print(f"  S_T(velocity, {name:8s}) = {st:.3f}")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="256 samples")
    parser.add_argument("--out", type=Path, default=Path("examples-output"))
    args = parser.parse_args()
    main(args.quick, args.out)
