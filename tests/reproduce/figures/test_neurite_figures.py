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


def _full_contour_sets(ax):
    from matplotlib.contour import ContourSet

    return [c for c in ax.collections
            if isinstance(c, ContourSet) and str(c.get_gid()).endswith("full model")]


def _visible_levels(ax, cs) -> list[float]:
    """Levels of ``cs`` with a line inside the view."""
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    out = []
    for level, path in zip(cs.levels, cs.get_paths(), strict=True):
        v = path.vertices
        if len(v) and ((v[:, 0] > x0) & (v[:, 0] < x1) & (v[:, 1] > y0) & (v[:, 1] < y1)).any():
            out.append(float(level))
    return out


@pytest.mark.parametrize("name, panels", [("fig6", [0]), ("fig8", [0, 1])])
def test_every_contour_level_is_labelled_on_the_log_axes(name, panels, quick_figure):
    """Each level of the full model's velocity and length contours drawn in a panel with a
    log eps or a axis has at least one label, inside the axes, lying on a gap of its own line
    and turned along it (or, where its line has no room, upright beside it), with no other
    line through it unless it has a ground of its own."""
    from neurogel.plotting import _renderer
    from neurogel.reproduce.figures.contour_labels import BESIDE, label_box_hits

    fig = quick_figure(name)
    renderer = _renderer(fig)
    for k in panels:
        ax = fig.axes[k]
        assert ax.get_xscale() == "log"
        sets = _full_contour_sets(ax)
        assert {c.get_gid() for c in sets} >= {"velocity, full model"}
        for cs in sets:
            unit = "um/h" if cs.get_gid().startswith("velocity") else "um"
            texts = [t.get_text() for t in cs.labelTexts]
            levels = _visible_levels(ax, cs)
            assert levels
            for level in levels:
                assert texts.count(f"{level:g} {unit}") >= 1, (cs.get_gid(), level, texts)
            box = ax.get_window_extent(renderer)
            for text in cs.labelTexts:
                level = float(text.get_text().split()[0])
                ext = text.get_window_extent(renderer)
                assert box.x0 <= ext.x0 and ext.x1 <= box.x1 and box.y0 <= ext.y0 <= box.y1
                c = ax.transData.transform(text.get_position())
                own = ax.transData.transform(cs.get_paths()[list(cs.levels).index(level)]
                                             .vertices)
                d = np.hypot(*(own - c).T)
                if text.get_gid() == BESIDE:   # no room on its line: upright beside it
                    assert d.min() < 2 * (ext.width + ext.height), "beside its own line"
                    continue
                half = 0.5 * ext.width if abs(np.cos(np.radians(text.get_rotation()))) > 0.7 \
                    else 0.5 * ext.height
                assert d.min() > 0.5 * half, "the label sits in a gap cut at its place"
                j = int(np.argmin(d))   # an end of the gap: the chord across the gap,
                across = np.einsum("ij,j->i", own - c, own[j] - c) < 0
                if across.any():        # or, at the end of a line, its last segment
                    k = np.flatnonzero(across)[np.argmin(d[across])]
                else:
                    k = j + 1 if j + 1 < len(own) and d[j + 1] > d[j] else j - 1
                line = np.degrees(np.arctan2(*(own[k] - own[j])[::-1])) % 180
                turn = text.get_rotation() % 180
                assert min(abs(line - turn), 180 - abs(line - turn)) < 20, (line, turn)
                assert (label_box_hits(ax, text, cs, level) == 0
                        or text.get_bbox_patch() is not None)


def _distance(points: np.ndarray, lines: list[np.ndarray]) -> np.ndarray:
    """Distance of each point to the nearest segment of ``lines``."""
    best = np.full(len(points), np.inf)
    for line in lines:
        a, b = line[:-1], line[1:]
        d = b - a
        t = np.clip(np.einsum("pij,ij->pi", points[:, None] - a, d)
                    / np.maximum((d * d).sum(1), 1e-300), 0.0, 1.0)
        near = a + t[..., None] * d
        best = np.minimum(best, np.hypot(*(points[:, None] - near).transpose(2, 0, 1)).min(1))
    return best


def test_boundary_lines_are_drawn_exactly_where_the_states_differ():
    """Q_gc = y, Q_mu = 0.5, Q_s = x + 0.001 on a 21 x 21 grid: along each line Q_gc = load
    the drawn part is where the state rule gives different states on its two sides (away
    from the triple point by a grid cell): the line Q_gc = Q_s above Q_mu (static | motile)
    and the line Q_gc = Q_mu right of Q_s (collapse | static), and, where Q_s < Q_mu, the
    part the rule makes a boundary, nothing more."""
    import xarray as xr

    from neurogel.reproduce.figures.neurite_phase import boundary_lines, separates

    x = y = np.linspace(0.0, 1.0, 21)
    X, Y = np.meshgrid(x, y)
    ds = xr.Dataset({"Q_gc": (("y", "x"), Y), "Q_mu": (("y", "x"), 0.5 + 0 * X),
                     "Q_s": (("y", "x"), X + 1e-3)})
    lines = boundary_lines(x, y, ds)
    t = np.linspace(0.0, 0.999, 400)
    samples = {"Q_s": np.column_stack([t, t + 1e-3]), "Q_mu": np.column_stack([t, 0.5 + 0 * t])}
    for load, pts in samples.items():
        q_mu, q_s = 0.5 + 0 * t, pts[:, 0] + 1e-3
        boundary = separates(q_mu, q_s, q_s if load == "Q_s" else q_mu)
        drawn = _distance(pts, lines[load]) < 1e-9
        clear = np.hypot(pts[:, 0] - 0.5, pts[:, 1] - 0.5) > 0.05
        assert (drawn == boundary)[clear].all(), load
    above = samples["Q_s"][:, 1] > 0.55
    assert (_distance(samples["Q_s"][above], lines["Q_s"]) < 1e-9).all()
    right = samples["Q_mu"][:, 0] > 0.55
    assert (_distance(samples["Q_mu"][right], lines["Q_mu"]) < 1e-9).all()


@pytest.mark.parametrize("name, panel, plane", [
    ("fig6", 1, ("Qc", np.linspace(0.0, 0.5, 15), "Qmu", np.linspace(-0.06, 0.1, 15))),
    ("fig8", 0, ("a", np.logspace(np.log10(5e-3), 1, 15), "Qc", np.linspace(0.0, 0.5, 15))),
])
def test_drawn_boundaries_separate_states(name, panel, plane, quick_figure):
    """The drawn boundaries of Figs. 6(b) and 8(a), both routes: at every vertex (but the ends
    cut at the triple point) the state rule, with the loads of the panel's sweep interpolated
    there, gives different states on the two sides of the line, so no Q_gc = Q_s line runs
    inside the collapse."""
    from scipy.interpolate import RegularGridInterpolator

    from neurogel.reproduce.figures.neurite_phase import separates

    ax = quick_figure(name).axes[panel]
    axes = PhaseAxes(*plane, x_log=plane[0] == "a")
    for route, tag in (("full", "full model"), ("metamodel", "meta-model")):
        ds = phase_sweep(PAPER_DEFAULTS, axes, route, workers=1)
        at = {k: RegularGridInterpolator((axes.y_values, axes.x_values),
                                         ds[k].values.astype(float))
              for k in ("Q_gc", "Q_mu", "Q_s")}
        for load in ("Q_mu", "Q_s"):
            lines = [np.column_stack(ln.get_data()) for ln in ax.lines
                     if ln.get_gid() == f"boundary {load}, {tag}"]
            assert lines or load == "Q_mu", (tag, load)
            for line in lines:
                inner = line[1:-1][:, ::-1]
                if len(inner):
                    assert separates(at["Q_mu"](inner), at["Q_s"](inner),
                                     at[load](inner)).all(), (tag, load)
