"""Fig. 5(b) from the time-dependent solver."""

from __future__ import annotations

import pytest

from neurogel.reproduce.figures import FIGURES
from neurogel.reproduce.figures.fig5b import phase_runs
from neurogel.results import State


@pytest.mark.slow
def test_fig5b_phases_and_drawing():
    runs = phase_runs(48)
    assert runs["static"].state is State.STATIC
    assert runs["motile"].state is State.MOTILE and runs["motile"].velocity > 0
    assert runs["collapse"].velocity < 0                       # retracting
    ds = runs["collapse"].to_xarray().isel(time=-1)
    assert float(ds.v_mu[1:].max()) < 0                        # backward flow everywhere
    fig = FIGURES["fig5b"].make(True)
    assert len(fig.axes) == 2
