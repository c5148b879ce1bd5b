"""Apply the drug treatments of Table II and check the paper's experimental trends (Sec. IV.C).

A treatment is a named, dosed transform of the dimensionless groups (dose in [0, 1], the
fraction of the drug's maximal effect); treatments compose in sequence.  The whole-neurite
state before and after follows from the three stall loads Qmu, Q_s and Q_gc; the
dose-response of low cytochalasin locates the dose where the default neurite collapses.

Run:  python examples/drug_treatments.py [--quick]
"""

from __future__ import annotations

import argparse
import math

from neurogel import PAPER_PHYSICAL, Dimensionless
from neurogel.neurite.dose_response import dose_response
from neurogel.neurite.trends import motile_reference, run_trends
from neurogel.neurite.whole import neurite_state
from neurogel.treatments import Treatment, apply_treatments, describe_drug, drug_names


def show(label: str, p: Dimensionless) -> None:
    s = neurite_state(p)  # the full model (the default route)
    um_per_h = PAPER_PHYSICAL.scales.velocity.to("um/h").magnitude
    print(f"  {label:34s} {s.state.value:9s} V = {s.velocity * um_per_h:6.2f} um/h  "
          f"(Qmu = {s.Q_mu:.3f}, Q_s = {s.Q_s:.4f}, Q_gc = {s.Q_gc:.4f})")


def main(quick: bool) -> None:
    # --- The drugs of Table II --------------------------------------------------------------
    print("drugs:", ", ".join(drug_names()))
    print(describe_drug("nocodazole"))

    # --- A reference neurite moving at 10 um/h, then treated -------------------------------
    ref = motile_reference()
    print(f"reference: Qmu = {ref.Qmu:.4f} (full-model neurite at 10 um/h)")
    show("untreated", ref)
    show("nocodazole 1.0", apply_treatments(ref, [Treatment("nocodazole", 1.0)]))
    show("nocodazole 1.0 then BDM 1.0", apply_treatments(
        ref, [Treatment("nocodazole", 1.0), Treatment("BDM", 1.0)]))
    show("blebbistatin 0.5", apply_treatments(ref, [Treatment("blebbistatin", 0.5)]))

    # --- Dose-response: where the default neurite changes state -----------------------------
    ds = dose_response("cytochalasin", doses=[0.0, 0.25, 0.5, 1.0])
    for route in ("full", "metamodel"):
        r = ds.sel(route=route)
        print(f"cytochalasin ({route}): " + "; ".join(
            f"{a} -> {b} at dose {d:.4g}" for d, a, b in zip(
                r.change_dose.values, r.change_from.values, r.change_to.values, strict=True)
            if math.isfinite(d)))

    # --- The trends of Sec. IV.C as executable checks, by the one verdict rule -------------
    keys = ["blebbistatin", "taxol low"] if quick else None
    for result in run_trends(keys=keys, n_doses=11 if quick else 41):
        print(result.report())


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="two trends, coarse dose scan")
    main(parser.parse_args().quick)
