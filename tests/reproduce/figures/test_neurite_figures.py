"""Figures 6-8 and the towing figure: registered, drawn quickly, full-model states with the
meta-model beside them, contours, dose paths and legends."""

from __future__ import annotations

import json

import numpy as np
import pytest

from neurogel.parameters import PAPER_DEFAULTS
from neurogel.reproduce.figures import FIGURES
from neurogel.reproduce.figures.neurite_phase import PhaseAxes, nice_levels, phase_sweep


@pytest.mark.parametrize("name", ["fig6", "fig7", "fig8", "towing"])
def test_registered_and_drawn_quickly(name, quick_figure):
    spec = FIGURES[name]
    fig = quick_figure(name)
    axes = [ax for ax in fig.get_axes() if ax.get_label() != "<colorbar>"]
    assert len(axes) == 2 and spec.caption
    if name == "towing":
        assert "F_mu = 7.07 pN" in axes[0].get_title()
        return
    for ax in axes:
        assert "[1]" in ax.get_xlabel() and "[1]" in ax.get_ylabel()  # unit on every axis
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert "untreated" in labels and "state boundary, meta-model" in labels
        assert any("dose" in lab for lab in labels)


def test_fig8_panels_in_the_paper_order(quick_figure):
    fig = quick_figure("fig8")
    a, b = fig.get_axes()[:2]
    assert a.get_title().startswith("(a) adhesion and contractility") and "Q_c" in a.get_ylabel()
    assert b.get_title().startswith("(b)") and "v_p" in b.get_ylabel()


def test_full_model_sweep_gives_the_whole_neurite_states():
    plane = PhaseAxes("vp", np.array([0.05, 0.14, 0.3]), "Qc", np.array([0.3]))
    full = phase_sweep(PAPER_DEFAULTS, plane, "full", workers=1)
    meta = phase_sweep(PAPER_DEFAULTS, plane, "metamodel", workers=1)
    assert [str(s) for s in full.state.values[0]] == ["collapse", "static", "motile"]
    assert [str(s) for s in meta.state.values[0]] == ["collapse", "static", "motile"]
    v_full, v_meta = float(full.velocity.values[0, 2]), float(meta.velocity.values[0, 2])
    assert 0 < v_full < v_meta  # the meta-model is faster at eps = 1e-3


def test_contour_levels_cover_the_range():
    assert nice_levels(np.array([0.05, 2.0, np.inf])) == [0.1, 0.3, 1.0]
    assert nice_levels(np.array([0.004, 40.0])) == [0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0]
    assert nice_levels(np.array([np.nan, 1.0])) == []


def test_phase_sweep_resumes_its_store(tmp_path):
    plane = PhaseAxes("vp", np.array([0.05, 0.3]), "Qc", np.array([0.1, 0.3]))
    store = tmp_path / "plane.zarr"
    first = phase_sweep(PAPER_DEFAULTS, plane, "full", store=store, workers=1)
    again = phase_sweep(PAPER_DEFAULTS, plane, "full", store=store, workers=1)
    assert store.is_dir()
    assert (np.asarray(first.state.values, dtype=object)
            == np.asarray(again.state.values, dtype=object)).all()
    assert json.loads(again.attrs["sweep_spec"])["method"] == "neurite-full"
