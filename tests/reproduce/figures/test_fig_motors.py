"""fig_motors is registered and draws its four panels quickly."""

from __future__ import annotations

from neurogel.reproduce.figures import FIGURES


def test_fig_motors_quick():
    spec = FIGURES["fig_motors"]
    fig = spec.make(True)
    assert len(fig.axes) == 4
    assert len(fig.axes[3].lines) == 5  # c(x) at five times of the pattern run
    assert "contractile" in spec.caption
    assert fig.axes[1].get_xscale() == "log"
