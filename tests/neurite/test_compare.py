"""Meta-model against the full model (steady coupled): state, length and velocity at a few
points; the stalling thresholds against eps."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.neurite.compare import (
    compare_routes,
    comparison_points,
    threshold_comparison,
    to_dataset,
)
from neurogel.parameters import PAPER_DEFAULTS, PAPER_TEXT
from neurogel.results import State


@pytest.fixture(scope="module")
def comparisons():
    pts = comparison_points()
    keep = ["eps=1 Qmu=0.05", "eps=1 Qmu=0.03", "eps=1 Qmu=-0.02", "eps=0.001 Qmu=-0.02"]
    return {c.label: c for c in compare_routes({k: pts[k] for k in keep})}


def test_states_agree_across_the_three_regimes(comparisons):
    assert all(c.same_state for c in comparisons.values())
    assert comparisons["eps=1 Qmu=0.05"].full.state is State.COLLAPSE
    assert comparisons["eps=1 Qmu=0.03"].full.state is State.STATIC


def test_static_lengths_differ_by_less_than_a_fifth(comparisons):
    r = comparisons["eps=1 Qmu=0.03"].ratio("length")
    assert 1.0 < r < 1.2


def test_metamodel_velocity_hardly_depends_on_eps_unlike_the_full_model(comparisons):
    slow, fast = comparisons["eps=0.001 Qmu=-0.02"], comparisons["eps=1 Qmu=-0.02"]
    meta_gain = fast.metamodel.velocity / slow.metamodel.velocity
    full_gain = fast.full.velocity / slow.full.velocity
    assert meta_gain < 1.2 and full_gain > 5.0
    assert 0.1 < slow.ratio("velocity") < 0.3  # meta-model ~6x too fast at eps = 1e-3
    assert 1.4 < fast.ratio("velocity") < 2.0  # ~1.7x too slow at eps = 1


def test_the_metamodel_column_is_the_metamodel_asked_for_by_name(comparisons):
    assert {c.metamodel.method for c in comparisons.values()} == {"metamodel"}
    assert {c.full.method for c in comparisons.values()} == {"full"}


def test_each_row_gives_the_deciding_difference_or_why_there_is_none(comparisons):
    """A static point compares lengths, a motile one velocities, a collapse neither: no row
    prints a NaN ratio, and no simulation column when none ran."""
    static, motile = comparisons["eps=1 Qmu=0.03"], comparisons["eps=1 Qmu=-0.02"]
    d = static.difference
    assert d.quantity == "length"
    assert d.relative_difference == pytest.approx(static.metamodel.length / static.full.length
                                                  - 1, rel=1e-12)
    assert f"meta vs full: length {100 * d.relative_difference:+.3g} %" in static.row()
    d = motile.difference
    assert d.quantity == "velocity"
    assert d.relative_difference == pytest.approx(motile.metamodel.velocity
                                                  / motile.full.velocity - 1, rel=1e-12)
    assert "meta vs full: velocity" in motile.row()
    collapse = comparisons["eps=1 Qmu=0.05"].row()
    assert "meta vs full: n/a: both collapse: no length or velocity to compare" in collapse
    for c in comparisons.values():
        assert "nan" not in c.row() and "sim:" not in c.row()


def test_dataset_of_the_comparison(comparisons):
    ds = to_dataset(list(comparisons.values()))
    assert list(ds.state_full.values) == [c.full.state.value for c in comparisons.values()]
    assert "neurogel_version" in ds.attrs and "state_simulation" not in ds
    assert ds.attrs["route"] == "metamodel, full"
    rel = ds.relative_difference_metamodel_from_full.sel(point="eps=1 Qmu=0.03")
    assert float(rel) == comparisons["eps=1 Qmu=0.03"].difference.relative_difference
    assert str(ds.not_compared_because.sel(point="eps=1 Qmu=0.05").values).startswith("both")


def test_thresholds_agree_to_one_percent():
    ds = threshold_comparison(PAPER_DEFAULTS, np.array([1e-3, 1.0]))
    assert np.all(ds.status.values >= 0)
    rel = np.abs(ds.Q_s_full - ds.Q_s_metamodel) / ds.Q_s_full
    assert np.all(rel < 0.01)


def test_high_taxol_slows_the_full_model_strongly():
    """eps down 100x: the full-model velocity falls ~10x, the meta-model's hardly at all."""
    from neurogel.neurite.trends import motile_reference, run_trends

    refs = {"motile reference": motile_reference()}
    full = run_trends("full", references=refs, keys=["taxol high"], n_doses=3)[0]
    meta = run_trends("metamodel", references=refs, keys=["taxol high"], n_doses=3)[0]
    assert full.verdict == meta.verdict == "reproduced"
    ratio = lambda r: r.outcomes[1].state.velocity / r.outcomes[0].state.velocity  # noqa: E731
    assert ratio(full) < 0.2 and ratio(meta) > 0.99


def test_grid_comparison_summary():
    from neurogel.neurite.compare import compare_grid, summarize_grid

    ds = compare_grid(PAPER_TEXT, ("eps", np.array([1e-3, 1.0])),
                      ("Qmu", np.array([0.05, 0.03, -0.02])))
    s = summarize_grid(ds)
    assert s["points"] == 6 and s["agree_fraction"] == 1.0 and s["failed_full"] == 0
    assert ds.velocity_ratio.sel(x=1e-3, y=-0.02) == pytest.approx(0.169, abs=0.01)
    assert ds.velocity_ratio.sel(x=1.0, y=-0.02) == pytest.approx(1.715, abs=0.02)
    assert np.isnan(ds.velocity_ratio.sel(x=1.0, y=0.03))  # static: no velocity to compare
    assert 1.0 < float(ds.length_ratio.sel(x=1e-3, y=0.03)) < 1.2


def test_motility_boundary_is_q_gc_equals_full_threshold():
    from neurogel.axoplasm.steady import stalling_threshold
    from neurogel.neurite.compare import motility_boundary
    from neurogel.parameters import ParameterError

    p = PAPER_TEXT
    qmu = motility_boundary(p, "eps", np.array([1e-3]))[0]
    assert stalling_threshold(p.replace(Qmu=qmu)).Q_s == pytest.approx(p.Q_gc, abs=1e-6)
    qc = motility_boundary(p, "vp", np.array([0.14]), "Qc")[0]
    assert stalling_threshold(p.replace(Qc=qc)).Q_s == pytest.approx(p.Q_gc, abs=1e-6)
    vp = motility_boundary(p, "a", np.array([0.1]), "vp")[0]
    assert p.replace(vp=vp).Q_gc == pytest.approx(stalling_threshold(p).Q_s, rel=1e-12)
    # with Qc < Qmu the threshold lies below Qmu: the boundary would sit in the collapse region
    assert np.isnan(motility_boundary(p, "Qc", np.array([0.01]), "Qmu"))
    with pytest.raises(ParameterError, match="y_name"):
        motility_boundary(p, "a", np.array([0.1]), "w")
