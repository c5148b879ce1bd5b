"""The stalling threshold Q_s(eps) of the axoplasm by four routes (Secs. II.F-II.H).

* eps -> 0 closed form Qs0 (Eq. eq_thresh_static);
* the meta-model threshold (Eq. finite_length, n = 2, m = 1/5);
* the large-eps law (analytic.large_eps, derived in the errata);
* the full model: the load at which the travelling wave stops, V(Q_s) = 0, solved by
  collocation (a static state of infinite length is the wave of zero velocity).

Run:  python examples/stall_threshold.py [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np

from neurogel import Dimensionless
from neurogel.analytic import large_eps, metamodel, static_eps0
from neurogel.axoplasm import stalling_threshold


def main(quick: bool) -> None:
    # --- Parameters (Fig. 5(a): a = 0.1, w = 0.1, Qc - Qmu = 0.3) ----------------------------
    p = Dimensionless(a=0.1, w=0.1, Qc=0.3, Qmu=0.0)
    eps_values = np.logspace(-3, 2, 3 if quick else 11)
    print(f"Qs0 (eps -> 0) = {static_eps0.threshold(p):.6f}")

    # --- Solve --------------------------------------------------------------------------
    print(f"{'eps':>9} {'full':>10} {'meta-model':>11} {'large eps':>10}  status")
    for eps in eps_values:
        q = p.replace(eps=float(eps))
        full = stalling_threshold(q)
        shown = f"{full.Q_s:10.6f}" if full.success else f"{'failed':>10}"
        print(f"{eps:9.3g} {shown} {metamodel.threshold(q):11.6f} "
              f"{large_eps.threshold(q):10.6f}  {full.status.name}")
    # Qmu < Q_s < Qs0 at every eps, and Q_s -> Qmu as eps grows (Sec. II.G).


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="three values of eps")
    main(parser.parse_args().quick)
