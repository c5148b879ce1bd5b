"""A towing experiment in physical units: tip forces in pN, lengths in um, velocities in um/h.

With the growth cone lifted, a force F pulls the tip of a neurite of diameter d; the load is
Q = F / (E pi d^2 / 4).  Below F_mu = force(Qmu) the neurite retracts, between F_mu and
F_s = force(Q_s) it elongates elastically to a static length, above F_s it grows at a finite
velocity (the two thresholds of Fig. 3(c)).  The parameters come from Table I.

Run:  python examples/towing_experiment.py [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np

from neurogel import PhysicalParameters
from neurogel.neurite.towing import thresholds, tow_curve


def main(quick: bool) -> None:
    # --- Parameters: Table I, and a thicker neurite ----------------------------------------
    for diameter in ("1 um", "2 um"):
        phys = PhysicalParameters().replace(diameter=diameter)
        p = phys.to_dimensionless()
        t = thresholds(p, physical=phys)
        print(f"d = {diameter}: retraction below F_mu = {t.F_mu_pN:.2f} pN, growth above "
              f"F_s = {t.F_s_pN:.2f} pN (route {t.method})")

        # --- The response curve, as an xarray Dataset over the force ----------------------
        forces = np.linspace(0.5 * t.F_mu_pN, 2.0 * t.F_s_pN, 5 if quick else 25)
        ds = tow_curve(p, forces, physical=phys)
        for F, state, length, velocity in zip(forces, ds["state"].values,
                                              ds["length_um"].values,
                                              ds["velocity_um_per_h"].values, strict=True):
            print(f"  F = {F:6.2f} pN: {state:9s} length {length:8.3g} um, "
                  f"velocity {velocity:6.3g} um/h")

    # The eps -> 0 approximation, asked for by name, gives the static lengths of that limit
    # (no velocity is defined there):
    print(thresholds(PhysicalParameters().to_dimensionless(), method="eps0"))


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="five forces per diameter")
    main(parser.parse_args().quick)
