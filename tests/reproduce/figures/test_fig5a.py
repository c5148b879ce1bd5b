"""Fig. 5(a): drawn from a full-model sweep, with the fitted meta-model exponent."""

from __future__ import annotations

import numpy as np

from neurogel.reproduce.figures import FIGURES, fig5a
from neurogel.sweep import open_dataset


def test_fig5a_is_registered_and_quick_draws(tmp_path):
    assert "fig5a" in FIGURES
    fig = FIGURES["fig5a"].make(True)
    (ax,) = fig.axes
    assert ax.get_yscale() == "log" and "fitted m" in ax.get_title()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"collapse", "static", "motile"} <= set(labels)


def test_phase_diagram_data_from_a_full_store(tmp_path):
    store = fig5a.compute_store(tmp_path / "f.zarr", 9, 3, workers=1)
    data = fig5a.phase_diagram_data(open_dataset(store))
    assert data.codes.shape == (3, 9) and data.log_eps
    names = list(fig5a.PHASES)
    state = open_dataset(store)["state"].transpose("eps", "Q").values.astype(object)
    assert (np.array(names, dtype=object)[data.codes] == state).all()
    assert np.all(np.isfinite(data.Q_s)) and np.all(np.diff(data.Q_s) < 0)
    assert 0.05 < data.m_fit < 0.6


def test_the_classified_grid_is_the_full_sweeps_phase_diagram(tmp_path):
    """make() classifies the grid by each row's threshold and the state rule, without the
    sweep's point solves: the states, thresholds and fitted exponent of a full-model sweep
    of the same grid, bit for bit (second method: the sweep engine, every point solved)."""
    stored = fig5a.phase_diagram_data(open_dataset(fig5a.compute_store(tmp_path / "f.zarr", 9,
                                                                       3, workers=1)))
    data = fig5a.classified_grid(9, 3)
    assert (data.codes == stored.codes).all() and np.array_equal(data.Q_s, stored.Q_s)
    assert np.array_equal(data.Q, stored.Q) and np.array_equal(data.eps, stored.eps)
    assert data.m_fit == stored.m_fit and data.log_eps == stored.log_eps
    assert np.array_equal(data.Q_s_meta, stored.Q_s_meta)
    present = {list(fig5a.PHASES)[c] for c in np.unique(data.codes)}
    assert {"collapse", "static", "motile"} <= present  # all three states on the grid


def test_title_quotes_the_reports_exponent():
    from neurogel.reproduce.paper_comparison import compare
    from neurogel.reproduce.paper_comparison.full_model import full_model_exponent

    fit, _ = full_model_exponent()
    row, = compare(keys=["meta-model exponent m"])
    title = FIGURES["fig5a"].make(True).axes[0].get_title()
    assert f"m = {fit.m:.3f}" in title and f"m = {fit.m:.3f}" in row.ours
