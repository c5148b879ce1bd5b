"""A towing protocol: a force staircase in pN, the elongation rate in um/h, and its threshold.

The growth cone is lifted and the tip is towed with a force that steps up every 2 h.  Below
the growth threshold F_s the neurite elongates elastically and stops; above it, it grows at
a rate that rises linearly with the force (the paper's towing claims, Sec. II and Fig. 3(c)).
The rate of each plateau is measured from the simulated length over its last half hour, a
line is fitted to the growing plateaus, and its zero is compared with F_s from the steady
full route (:func:`neurogel.neurite.towing.thresholds`).

Parameters: Table I, but E_tau = 5000 Pa s (eps = 0.2, below Table I's range): with the
faster microtubule turnover each plateau reaches its steady rate within 2 h (with Table I's
E_tau this takes days).

Run:  python examples/towing_protocol.py [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np

from neurogel import PhysicalParameters
from neurogel.neurite.protocol_run import run_protocol
from neurogel.neurite.protocols import Event, Protocol
from neurogel.neurite.towing import thresholds, tow

PLATEAU_H = 2.0


def main(quick: bool) -> None:
    phys = PhysicalParameters(E_tau="5000 Pa*s")
    p = phys.to_dimensionless()
    thr = thresholds(p, "full", phys)
    print(f"thresholds (full route): F_mu = {thr.F_mu_pN:.2f} pN, F_s = {thr.F_s_pN:.2f} pN")

    forces = np.arange(10.0, 30.1, 5.0 if quick else 2.5)
    events = [Event.force(f"{F} pN", at=f"{PLATEAU_H * k} h") for k, F in
              enumerate(forces) if k > 0]
    protocol = Protocol(f"{PLATEAU_H * forces.size} h", events, base=phys,
                        initial_force=f"{forces[0]} pN", name="towing staircase")
    result = run_protocol(protocol, n_cells=32 if quick else 64, save_every="0.05 h")
    print(f"{protocol.name}: {len(events)} force steps; {result.message}")
    ds = result.dataset

    rates = []
    for k, F in enumerate(forces):
        end = PLATEAU_H * (k + 1)
        window = (ds.time.values > end - 0.5) & (ds.time.values <= end)
        rate = np.polyfit(ds.time.values[window], ds.length.values[window], 1)[0]
        steady = tow(p, float(F), "full", phys)
        rates.append(rate)
        length = ds.length.values[window][-1]
        print(f"  F = {F:5.1f} pN: elongation rate {rate:7.3f} um/h (steady {steady.state.value}"
              f" at {steady.velocity_um_per_h:6.3f} um/h), length {length:8.2f} um")
    rates = np.array(rates)
    growing = forces > thr.F_s_pN
    slope, intercept = np.polyfit(forces[growing], rates[growing], 1)
    line = slope * forces[growing] + intercept
    print(f"above F_s: rate = {slope:.3f} um/h per pN x (F - {-intercept / slope:.2f} pN), "
          f"largest departure from the line {np.max(np.abs(line - rates[growing])):.2g} um/h")
    print(f"threshold of the fitted line {-intercept / slope:.2f} pN vs F_s = {thr.F_s_pN:.2f} "
          "pN of the steady full route")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="five forces, 32 cells")
    main(parser.parse_args().quick)
