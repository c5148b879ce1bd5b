"""Planes of Figs. 6-8 continued along their rows give the answers of the points solved alone.

The reference is :class:`~neurogel.neurite.plane.NeuriteStates` with ``continued=False``:
every point by :func:`~neurogel.neurite.whole.solve_neurite_full` from its own first
iterates (the threshold once per distinct axoplasm).  The continued plane
(:class:`~neurogel.neurite.plane_rows.PlaneRow` along the last axis of each block) must give
the same states, statuses and messages, and thresholds, lengths and velocities equal to the
solvers' tolerance.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from neurogel.analytic import growth_cone
from neurogel.axoplasm.collocation import SteadySystem
from neurogel.neurite.plane import NeuriteStates
from neurogel.neurite.plane_rows import PlaneRow
from neurogel.parameters import PAPER_DEFAULTS
from neurogel.routes import full_threshold
from neurogel.sweep import Axis, Grid, run_sweep

#: Relative agreement asked of thresholds and static lengths (the Newton tolerance is 1e-9
#: on the step relative to 1 + max|z|; the answers agree to about 1e-10).
RTOL = 1e-8

#: Absolute floor of the comparisons of thresholds and velocities, which pass through 0 in
#: these planes (a relative bound would ask more than the tolerance gives there).
ATOL = 1e-10

FIELDS = ("state", "status", "message")


def plane(x: tuple[str, np.ndarray], y: tuple[str, np.ndarray]) -> Grid:
    """The grid that :func:`neurogel.neurite.plane.sweep_plane` sweeps (rows along ``x``)."""
    (xn, xv), (yn, yv) = x, y
    return Grid(PAPER_DEFAULTS, (Axis(yn, tuple(float(v) for v in yv)),
                                 Axis(xn, tuple(float(v) for v in xv))))


def assert_same(continued: dict, alone: dict) -> None:
    for name in FIELDS:
        assert np.array_equal(continued[name], alone[name]), name
    for name, rtol in (("Q_s", RTOL), ("length", RTOL), ("velocity", RTOL)):
        np.testing.assert_allclose(continued[name].astype(float), alone[name].astype(float),
                                   rtol=rtol, atol=ATOL, equal_nan=True, err_msg=name)


def states(out: dict) -> set[str]:
    return set(out["state"].ravel().tolist())


#: One small plane per kind of row of Figs. 6-8: eps (log-spaced, Fig. 6a), Qc (Fig. 6b;
#: Fig. 8 across), a (log-spaced, Fig. 8), vp (Fig. 7: the growth cone only, one axoplasm
#: per row) and Qmu (the other axis of Fig. 6).
PLANES = {
    "eps": (("eps", np.logspace(-5, 1, 9)), ("Qmu", np.array([-0.05, 0.0, 0.05]))),
    "Qc": (("Qc", np.linspace(0.0, 0.5, 9)), ("Qmu", np.array([-0.05, 0.0, 0.05]))),
    "a": (("a", np.logspace(np.log10(5e-3), 1.0, 9)), ("Qc", np.array([0.05, 0.3, 0.5]))),
    "a-vp": (("a", np.logspace(np.log10(5e-3), 1.0, 9)), ("vp", np.array([0.05, 0.3]))),
    "vp": (("vp", np.linspace(0.0, 0.3, 9)), ("Qc", np.array([0.05, 0.3, 0.5]))),
    "Qmu": (("Qmu", np.linspace(-0.06, 0.1, 9)), ("eps", np.array([1e-3, 1.0]))),
}


@pytest.mark.parametrize("axes", PLANES.values(), ids=PLANES.keys())
def test_a_continued_plane_gives_the_answers_of_the_points_alone(axes):
    g = plane(*axes)
    continued = NeuriteStates("full").evaluate(g)
    alone = NeuriteStates("full", continued=False).evaluate(g)
    assert_same(continued, alone)
    assert "failed" not in states(continued) and len(states(continued)) >= 2


def test_rows_across_both_state_boundaries():
    """Rows along Qmu through ``Q_gc = Q_mu`` (collapse at and above it) and along Qc through
    ``Q_gc = Q_s`` (static above, motile below), with points 1e-6 to 1e-3 from each."""
    p = PAPER_DEFAULTS
    offsets = np.array([-1e-3, -1e-4, -1e-5, -1e-6, 1e-6, 1e-5, 1e-4, 1e-3])
    collapse = plane(("Qmu", p.Q_gc + offsets), ("eps", np.array([1e-3, 0.1])))
    qc_star = brentq(lambda qc: full_threshold(p.replace(Qc=qc)).Q_s - p.Q_gc, 0.05, 0.5,
                     xtol=1e-12)
    stall = plane(("Qc", qc_star + offsets), ("Qmu", np.array([p.Qmu])))
    for g, expected in ((collapse, {"collapse", "static"}), (stall, {"static", "motile"})):
        continued = NeuriteStates("full").evaluate(g)
        assert_same(continued, NeuriteStates("full", continued=False).evaluate(g))
        assert states(continued) == expected


def test_shuffled_rows_and_partial_blocks_give_the_same_answers():
    """A row in random order (far neighbours: predictions fail, the point solver takes over)
    and blocks that cut the rows into pieces change nothing."""
    eps = np.random.default_rng(7).permutation(np.logspace(-4, 1, 10))
    shuffled = plane(("eps", eps), ("Qmu", np.array([-0.04, 0.03])))
    assert_same(NeuriteStates("full").evaluate(shuffled),
                NeuriteStates("full", continued=False).evaluate(shuffled))
    g = plane(("Qc", np.linspace(0.0, 0.5, 10)), ("Qmu", np.array([-0.05, 0.0, 0.05])))
    pieces = run_sweep(g, NeuriteStates("full"), None, workers=1, chunks=(2, 4)).store
    assert pieces is not None
    ds = pieces.open_dataset()
    alone = NeuriteStates("full", continued=False).evaluate(g)
    assert_same({name: ds[name].values for name in (*FIELDS, "Q_s", "length", "velocity")},
                alone)


@pytest.mark.parametrize("how", ["singular", "raises"])
def test_a_failed_point_in_a_row_restarts_its_neighbours(monkeypatch, how):
    """A point whose every solve fails (a singular Jacobian) or whose solver raises is
    ``failed`` on both paths, with the same status and message, and the points after it in
    its row are solved as well as alone."""
    bad = 1e-2
    factorise = SteadySystem.factorise

    def failing(self, z):
        if math.isclose(self.p.eps, bad):
            if how == "raises":
                raise FloatingPointError("injected")
            return None
        return factorise(self, z)

    monkeypatch.setattr(SteadySystem, "factorise", failing)
    g = plane(("eps", np.logspace(-4, 0, 9)), ("Qmu", np.array([-0.05, 0.0])))
    continued = NeuriteStates("full").evaluate(g)
    assert_same(continued, NeuriteStates("full", continued=False).evaluate(g))
    column = list(np.logspace(-4, 0, 9)).index(bad)
    assert set(continued["state"][:, column]) == {"failed"}
    assert "failed" not in states({"state": np.delete(continued["state"], column, axis=1)})


def test_a_continued_plane_halves_the_factorisations(collocation_calls):
    """Cost counters, not timings: over an eps-Qmu plane like Fig. 6(a), where every point
    has its own axoplasm, the continued points factorise the Jacobian at most 2.2 times each
    and at most 0.6 times as often as the points alone, and evaluate the residual at most
    0.6 times as often."""
    calls = collocation_calls("factorise", "residual")
    g = plane(("eps", np.logspace(-6, 1, 16)), ("Qmu", np.linspace(-0.06, 0.1, 4)))
    NeuriteStates("full").evaluate(g)
    continued = dict(calls)
    NeuriteStates("full", continued=False).evaluate(g)
    alone = {name: calls[name] - continued[name] for name in calls}
    assert continued["factorise"] <= 2.2 * g.size
    assert continued["factorise"] <= 0.6 * alone["factorise"]
    assert continued["residual"] <= 0.6 * alone["residual"]


def test_thresholds_reuse_the_factorisation_of_their_mesh(collocation_calls):
    """Rows of collapsed points (``Q_gc < Q_mu``: only the threshold is solved).  Along Qc
    (the mesh unchanged) the continued thresholds start from the last factorisation: far
    fewer factorisations than points.  Along eps (a new mesh at every point) the first row
    factorises once per point, the next row, on the same meshes, hardly at all."""
    calls = collocation_calls("factorise")
    p = PAPER_DEFAULTS.replace(Qmu=0.1)
    eps = np.logspace(-5, 1, 12)
    rows = {"Qc": [[p.replace(Qc=float(v)) for v in np.linspace(0.1, 0.5, 12)]],
            "eps": [[p.replace(eps=float(v), Qmu=qmu) for v in eps] for qmu in (0.1, 0.11)]}
    most = {"Qc": [0.5], "eps": [1.0, 0.2]}
    for name, points in rows.items():
        row, shared = PlaneRow(name), {}
        for line, bound in zip(points, most[name], strict=True):
            before = calls["factorise"]
            got = [row.solve(q, shared) for q in line]
            assert {r.state.state.value for r in got} == {"collapse"}
            assert calls["factorise"] - before <= bound * len(line) + 1
            want = [full_threshold(q).Q_s for q in line]
            np.testing.assert_allclose([r.state.Q_s for r in got], want, rtol=RTOL,
                                       atol=ATOL)


def test_alone_is_a_setting_of_the_store():
    assert NeuriteStates("full").settings() == {}
    assert NeuriteStates("full", continued=False).settings() == {"continued": False}


def test_the_static_state_at_the_stall_load_is_that_of_the_cone():
    """The continued static states are at ``Q = Q_gc``: their lengths grow with Q_gc along a
    row of vp (one axoplasm), as the static branch ``l_s(Q)`` does."""
    vp = np.linspace(0.1, 0.17, 6)
    out = NeuriteStates("full").evaluate(plane(("vp", vp), ("Qc", np.array([0.3]))))
    static = out["state"][0] == "static"
    assert static.sum() >= 3
    assert np.all(np.diff(out["length"][0][static].astype(float)) > 0)
    assert np.allclose(out["Q_gc"][0], [growth_cone.stall_load(PAPER_DEFAULTS.replace(vp=v))
                                        for v in vp])


def test_one_process_sweeps_blocks_of_whole_rows(tmp_path):
    """On one process a plane's blocks hold as many whole rows as a block may (1024 points),
    not the sixteen blocks at least that keep several processes busy: most rows then
    continue from the row above."""
    import xarray as xr

    from neurogel.limits import CHUNK_POINTS
    from neurogel.neurite.plane import sweep_plane

    store = tmp_path / "plane.zarr"
    sweep_plane(PAPER_DEFAULTS, ("vp", np.linspace(0.05, 0.3, 40)),
                ("Qc", np.linspace(0.1, 0.5, 30)), "metamodel", store=store, workers=1)
    assert xr.open_zarr(store).state.encoding["chunks"] == (CHUNK_POINTS // 40, 40)


def test_a_path_needs_the_coordinate_of_each_point():
    """Without an axis the coordinate of a point along the path is given with it."""
    row = PlaneRow(None)
    with pytest.raises(ValueError, match="finite coordinate"):
        row.solve(PAPER_DEFAULTS, {})
    with pytest.raises(ValueError, match="finite coordinate"):
        row.solve(PAPER_DEFAULTS, {}, at=math.nan)
