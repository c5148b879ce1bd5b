"""Grid and point-list specifications: parsing, validation before work, and blocks."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from neurogel.parameters import Dimensionless, ParameterError
from neurogel.sweep.grid import Axis, Grid, Points, parse_axis, phase_grid, read_points


def test_parse_linear_log_and_list():
    lin = parse_axis("Q=-0.02:0.06:41")
    assert lin.scale == "linear" and len(lin) == 41
    assert lin.values[0] == -0.02 and lin.values[-1] == 0.06
    np.testing.assert_allclose(np.diff(lin.values), 0.002, rtol=1e-9)
    log = parse_axis("eps=1e-3:10:21:log")
    assert log.scale == "log" and log.values[0] == 1e-3 and log.values[-1] == 10.0
    np.testing.assert_allclose(np.diff(np.log10(log.values)), 0.2, rtol=1e-9)
    assert parse_axis("w=0.1, 0.3").values == (0.1, 0.3)
    assert parse_axis("a=0.5").values == (0.5,)


@pytest.mark.parametrize("text, fragment", [
    ("Q", "NAME=START:STOP:N"),
    ("zeta=0:1:3", "unknown parameter 'zeta'"),
    ("Q=0:1", "NAME=START:STOP:N"),
    ("Q=0:1:x", "N an integer"),
    ("Q=0:1:0", "N must be >= 1"),
    ("eps=0:1:3:log", "START > 0"),
    ("Q=0:1:3:cubic", "NAME=START:STOP:N"),
    ("Q=a,b", "cannot read 'a'"),
    ("Q=1,1", "repeated values"),
    ("Q=1:1:3", "must differ"),
])
def test_parse_errors_name_the_problem(text, fragment):
    with pytest.raises(ParameterError, match=fragment):
        parse_axis(text)


def test_invalid_point_refused_at_construction():
    with pytest.raises(ParameterError, match="'w'"):
        Grid(Dimensionless(), (parse_axis("w=0.5:1.5:3"),))
    with pytest.raises(ParameterError, match="swept once"):
        Grid(Dimensionless(), (parse_axis("Q=0,1"), parse_axis("Q=2,3")))
    with pytest.raises(ParameterError, match="at least one axis"):
        Grid(Dimensionless(), ())
    with pytest.raises(ParameterError, match="'eps'"):
        Points(Dimensionless(), {"eps": (1.0, -1.0)})
    with pytest.raises(ParameterError, match="equal length"):
        Points(Dimensionless(), {"eps": (1.0, 2.0), "Q": (0.0,)})


def test_grid_points_and_coordinates():
    g = Grid(Dimensionless(Qmu=0.0), (parse_axis("Q=0:0.1:3"), parse_axis("eps=1e-3:1:4:log")))
    assert g.dims == ("Q", "eps") and g.shape == (3, 4) and g.size == 12
    p = g.params((1, 3))
    assert p.Q == pytest.approx(0.05) and p.eps == 1.0 and p.Qmu == 0.0
    coords = g.coords()
    assert coords["eps"][2] == {"scale": "log", "units": "1", "long_name": "group eps"}
    sub = g.block(((1, 3), (2, 4)))
    assert sub.shape == (2, 2) and sub.params((0, 0)) == g.params((1, 2))


def test_default_chunks_keep_load_rows_whole():
    g = Grid(Dimensionless(), (parse_axis("eps=1e-3:10:100:log"), parse_axis("Q=0:0.1:200")))
    assert g.default_chunks(256) == (1, 200)
    g2 = Grid(Dimensionless(), (parse_axis("Q=0:0.1:20"), parse_axis("eps=1e-3:10:100:log")))
    assert g2.default_chunks(256) == (20, 12)
    assert g2.default_chunks(5) == (5, 1)


@settings(max_examples=40, deadline=None)
@given(shape=st.lists(st.integers(1, 7), min_size=1, max_size=3),
       target=st.integers(1, 50))
def test_blocks_partition_the_grid(shape, target):
    names = ["Q", "eps", "w"][: len(shape)]
    axes = tuple(Axis(n, tuple(0.1 + 0.1 * i for i in range(k)))
                 for n, k in zip(names, shape, strict=True))
    g = Grid(Dimensionless(), axes)
    seen = np.zeros(g.shape, dtype=int)
    chunks = g.default_chunks(target)
    for region in g.blocks(chunks):
        seen[tuple(slice(a, b) for a, b in region)] += 1
        assert all(b - a <= c for (a, b), c in zip(region, chunks, strict=True))
    assert (seen == 1).all()


def test_points_from_csv(tmp_path):
    f = tmp_path / "pts.csv"
    f.write_text("Q,eps\n0.01,0.001\n0.05,1\n")
    pts = read_points(f, Dimensionless(Qmu=0.0))
    assert pts.shape == (2,) and pts.params((1,)).eps == 1.0
    assert pts.block(((1, 2),)).params((0,)) == pts.params((1,))
    assert set(pts.coords()) == {"point", "Q", "eps"}
    (tmp_path / "bad.csv").write_text("Q\nx\n")
    with pytest.raises(ParameterError, match="non-numeric"):
        read_points(tmp_path / "bad.csv", Dimensionless())
    with pytest.raises(ParameterError, match="does not exist"):
        read_points(tmp_path / "none.csv", Dimensionless())


def test_phase_grid_on_the_closed_form_eps0_plane():
    """States of the eps -> 0 limit over (Q, Qmu): collapse below Qmu, motile from
    Qs0 = (Qmu + f0 Qc)/(1 + f0) on (Eq. eq_thresh_static), static between."""
    base = Dimensionless(w=0.2, a=0.1, Qc=0.3)
    f0 = 0.2 / (1.1 * 0.8)
    Q, Qmu = np.linspace(-0.05, 0.15, 9), np.array([-0.02, 0.0, 0.03, 0.06])
    calls = []

    def state(q, qmu):
        calls.append((q, qmu))
        if qmu == 0.06 and q > 0.1:
            return None  # an invalid point keeps the fill values
        q_s = (qmu + f0 * base.Qc) / (1 + f0)
        return {"state": 0 if q <= qmu else (2 if q >= q_s else 1), "Q_s": q_s}

    ds = phase_grid(state, ("Q", Q), ("Qmu", Qmu), {"state": (np.int8, -1),
                                                      "Q_s": (float, np.nan)},
                    attrs={"method": "eps0"})
    assert ds["state"].dims == ("y", "x") and ds["state"].dtype == np.int8
    assert ds.x.attrs["name"] == "Q" and ds.y.attrs["name"] == "Qmu"
    assert ds.attrs == {"method": "eps0"}
    assert calls[:2] == [(Q[0], Qmu[0]), (Q[1], Qmu[0])]  # y rows outer, x inner
    qq, mm = np.meshgrid(Q, Qmu)
    q_s = (mm + f0 * 0.3) / (1 + f0)
    expected = np.where(qq <= mm, 0, np.where(qq >= q_s, 2, 1))
    invalid = (mm == 0.06) & (qq > 0.1)
    np.testing.assert_array_equal(ds["state"].values, np.where(invalid, -1, expected))
    np.testing.assert_allclose(ds["Q_s"].values[~invalid], q_s[~invalid], rtol=1e-15)
    assert np.isnan(ds["Q_s"].values[invalid]).all()
    assert {0, 1, 2} <= set(ds["state"].values.ravel().tolist())


def test_phase_grid_refuses_empty_or_2d_axes():
    with pytest.raises(ParameterError, match="'Q' and 'eps' must be non-empty 1-D"):
        phase_grid(lambda x, y: {}, ("Q", []), ("eps", [1.0]), {})
    with pytest.raises(ParameterError, match="1-D"):
        phase_grid(lambda x, y: {}, ("Q", [1.0]), ("eps", np.ones((2, 2))), {})
