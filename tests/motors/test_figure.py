"""fig_motors is registered and draws its three panels quickly."""

from __future__ import annotations

from neurogel.figures import FIGURES


def test_fig_motors_quick():
    spec = FIGURES["fig_motors"]
    fig = spec.make(True)
    assert len(fig.axes) == 3
    assert "contractile" in spec.caption
    assert fig.axes[1].get_xscale() == "log"
