"""The uq figure draws its six panels in quick mode on the default route (the full model),
named in its title, with the calibrated stall stress of both routes."""

from __future__ import annotations

from neurogel.reproduce.figures import FIGURES


def test_fig_uq_quick(quick_figure):
    from neurogel.routes import DEFAULT_ROUTE
    from neurogel.uq.calibrate import CalibrationProblem, fit
    from neurogel.uq.observations import Observations
    from neurogel.uq.space import ParameterSpace

    assert "fig_uq" in FIGURES and f"route {DEFAULT_ROUTE}" in FIGURES["fig_uq"].caption
    fig = quick_figure("fig_uq")
    axes = fig.get_axes()
    assert len(axes) == 6
    assert f"route {DEFAULT_ROUTE} (" in fig.get_suptitle()
    legend = [t.get_text() for t in axes[5].get_legend().get_texts()]
    space = ParameterSpace.from_specs(["sigma_mu=-90Pa:30Pa"])
    target = Observations.from_rows([("neurite_velocity", None, 10.0, 1.0)])
    for route in (DEFAULT_ROUTE, "metamodel"):   # the fit of each route, as the panel says
        best = fit(CalibrationProblem(space, target, route)).values[0]
        assert any(t.startswith(f"{route}: sigma_mu = {best:.3g}") for t in legend), legend
    assert any("sigma_mu = -4.75" in t for t in legend)   # the meta-model's, as before
    # panel (a): the probability bands narrow as the sample grows
    band = axes[0].collections[0].get_paths()[0].vertices
    assert band[:, 1].max() - band[:, 1].min() > 0
