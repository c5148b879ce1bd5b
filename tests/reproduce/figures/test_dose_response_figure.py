"""The dose-response figure: one panel per drug, titles from the located state changes."""

from __future__ import annotations

import numpy as np

from neurogel.neurite.dose_response import dose_response
from neurogel.treatments import drug_names


def test_one_panel_per_drug_with_the_located_changes(quick_figure):
    fig = quick_figure("dose_response")
    titles = [ax.get_title() for ax in fig.get_axes() if ax.get_title()]
    assert [t.split(":")[0] for t in titles] == drug_names()
    cyto = dose_response("cytochalasin", doses=np.linspace(0, 1, 21))
    dose = float(cyto.change_dose.sel(route="full")[0])
    assert f"cytochalasin: changes at dose {dose:.3g}" in titles
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert {"velocity, full model", "velocity, meta-model", "static length, full model",
            "change of state, meta-model"} <= set(labels)
