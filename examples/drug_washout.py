"""Drug wash-in / wash-out time-lapses: blebbistatin and nocodazole on a static neurite.

Two protocol files (examples/protocols/*.toml) apply a drug of Table II at 2 h and wash it
out at 6 h.  Blebbistatin (myosin II inhibited, Qc down) starts a static neurite moving, as
in the paper's Sec. V; nocodazole (microtubules depolymerised, Qmu up) makes it retract to a
shorter static length; after the wash-out it grows back.  The drug plateaus are compared
with the steady states that the full route gives for the treated parameters.

Run:  python examples/drug_washout.py [--quick] [--out FOLDER]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from neurogel.axoplasm import SolverOptions
from neurogel.neurite.protocol_file import read_protocol
from neurogel.neurite.protocol_plot import plot_protocol
from neurogel.neurite.protocol_run import run_protocol
from neurogel.neurite.whole import solve_neurite_full

HERE = Path(__file__).resolve().parent / "protocols"


def main(quick: bool, out: Path | None) -> None:
    for name in ("blebbistatin_washout", "nocodazole_washout"):
        spec = read_protocol(HERE / f"{name}.toml")
        options = SolverOptions(**{**spec.options.__dict__,
                                   "n_cells": 24 if quick else spec.options.n_cells})
        result = run_protocol(spec.protocol, options, **spec.run)
        ds = result.dataset
        print(f"{spec.protocol.name}: {result.message}")
        for t in (0.0, 2.0, 4.0, 6.0, 8.0, 12.0):
            row = ds.sel(time=t)
            print(f"  t = {t:4.1f} h: length {float(row.length):7.3f} um, velocity "
                  f"{float(row.velocity):7.3f} um/h, tip force {float(row.tip_force):6.2f} pN")
        # the drug plateau against the steady state of the treated parameters
        treated = spec.protocol.segments()[1]
        steady = solve_neurite_full(treated.params).state
        s = treated.physical.scales
        late = ds.sel(time=5.9)   # the end of the drug plateau
        under = "  at 5.9 h, under the drug:"
        if steady.state.value == "motile":
            print(f"{under} velocity {float(late.velocity):.3f} um/h; the full route's motile "
                  f"state moves at {steady.velocity * s.velocity.magnitude:.3f} um/h")
        else:
            print(f"{under} length {float(late.length):.3f} um; the full route's "
                  f"{steady.state.value} length is {steady.length * s.length.magnitude:.3f} um")
        print(f"  {int(np.sum(ds.state.values == 3))} of {ds.time.size} saved states are "
              "transients (undecided)")
        if out is not None:
            ds.to_netcdf(out / f"{name}.nc", engine="h5netcdf")
            plot_protocol(ds).savefig(out / f"{name}.png", dpi=110)
            print(f"  wrote {out / name}.nc and .png")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a coarse mesh (24 cells)")
    parser.add_argument("--out", type=Path, default=None, help="folder for .nc and .png")
    args = parser.parse_args()
    main(args.quick, args.out)
