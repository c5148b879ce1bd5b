"""The page's logic without a browser: widgets -> library values, errors, runs."""

from __future__ import annotations

import re

import numpy as np
import pytest

pytest.importorskip("panel")

from neurogel.analytic.neurite import neurite_state_metamodel  # noqa: E402
from neurogel.explorer.app import ExplorerApp  # noqa: E402
from neurogel.explorer.controls import (  # noqa: E402
    DOSE_CONTROLS,
    FORCE_CONTROL,
    PHYSICAL_CONTROLS,
)
from neurogel.explorer.simulation import front_backend  # noqa: E402
from neurogel.neurite.whole import solve_neurite_full  # noqa: E402
from neurogel.physical import PAPER_PHYSICAL  # noqa: E402
from neurogel.results import State  # noqa: E402
from neurogel.treatments import treat  # noqa: E402


def _attr(html: str, cls: str, attr: str) -> str:
    m = re.search(rf'class="{cls}"[^>]*?{attr}="([^"]*)"', html)
    assert m, (cls, attr, html)
    return m.group(1)


@pytest.fixture(scope="module")
def _app():
    app = ExplorerApp(grid=6)  # building the widgets costs about a second: build once
    app.layout()
    yield app
    app.close()


@pytest.fixture
def page(_app):
    """The module's page, put back to its defaults before each test."""
    _app.view.value, _app.load.value = "physical", "growth cone"
    for c in PHYSICAL_CONTROLS:
        _app.params[c.name].value = c.value
    for c in DOSE_CONTROLS:
        _app.doses[c.name].value = c.value
    _app.force.value = FORCE_CONTROL.value
    _app.route.value = "full"
    _app.solver.value = "free boundary"
    _app.duration.value = 24.0
    _app._discard_run()
    assert _app.evaluation is not None and _app.evaluation.ok and _app.job is None
    return _app


def _headline(html: str) -> str:
    m = re.search(r'class="ng-state"[^>]*>(.*?)</div>', html)
    assert m, html
    return re.sub("<[^>]+>", "", m.group(1))


def test_dose_change_shows_the_full_model_state_and_velocity_named_in_the_headline(page):
    page.doses["blebbistatin"].value = 0.8
    expected = solve_neurite_full(treat(PAPER_PHYSICAL.to_dimensionless(),
                                        "blebbistatin", 0.8)).state
    html = page.summary.object
    assert _attr(html, "ng-state", "data-state") == expected.state.value == "motile"
    assert _attr(html, "ng-state", "data-route") == "full"
    v = float(_attr(html, "ng-velocity", "data-value"))
    velocity = expected.velocity * PAPER_PHYSICAL.scales.velocity.magnitude
    assert v == pytest.approx(velocity, rel=1e-13)
    assert _headline(html) == f"state: motile {velocity:.4g} µm/h (full model)"
    assert "ng-route-difference" not in html  # the full model is not compared with itself
    assert page.phase_box.visible and page.loads_box.visible
    assert page.phase_pane.object.title.text == "whole-neurite phase diagram, full model (6 x 6)"


def test_the_meta_model_is_chosen_by_name_and_shows_its_difference_from_the_full_model(page):
    page.route.value = "metamodel"
    p = PAPER_PHYSICAL.to_dimensionless()
    meta, full = neurite_state_metamodel(p), solve_neurite_full(p).state
    html = page.summary.object
    um = PAPER_PHYSICAL.scales.length.magnitude
    assert _attr(html, "ng-state", "data-route") == "metamodel"
    assert _headline(html) == f"state: static {meta.length * um:.4g} µm (meta-model)"
    assert _attr(html, "ng-route-difference", "data-quantity") == "length"
    difference = meta.length / full.length - 1.0
    assert float(_attr(html, "ng-route-difference", "data-difference")) == pytest.approx(
        difference, rel=1e-13)
    assert (f"the full model gives static {full.length * um:.4g} µm here; relative difference "
            f"of the length {100 * difference:+.4g} %") in html
    assert "meta-model" in page.phase_pane.object.title.text
    page.route.value = "full"
    assert "ng-route-difference" not in page.summary.object


def test_invalid_value_shows_its_message_and_hides_the_pictures(page):
    page.params["w"].value = 1.3
    assert page.message.visible and "allowed range is (0, 1)" in page.message.object
    assert _attr(page.summary.object, "ng-state", "data-valid") == "false"
    assert not page.phase_box.visible and not page.loads_box.visible and page.start.disabled
    page.params["w"].value = 0.1
    assert not page.message.visible and page.phase_box.visible and not page.start.disabled


def test_view_switch_changes_units_and_axes(page):
    assert _attr(page.summary.object, "ng-length", "data-unit") == "µm"
    page.view.value = "dimensionless"
    assert _attr(page.summary.object, "ng-length", "data-unit") == ""
    assert page.x_axis.value == "group:Qmu" and page.y_axis.value == "group:Qc"
    page.y_axis.value = "group:eps"
    assert type(page.phase_pane.object.y_scale).__name__ == "LogScale"


def test_tip_force_mode_shows_the_force_and_the_towed_state(page):
    assert not page.force.visible
    page.load.value = "tip force"
    page.force.value = 30.0
    assert page.force.visible
    assert _attr(page.summary.object, "ng-state", "data-state") == "motile"
    assert float(_attr(page.summary.object, "ng-load-Q_applied", "data-value")) == \
        pytest.approx(30.0, rel=1e-12)
    assert "force:force" in page.x_axis.options.values()


def test_simulation_runs_in_the_background_and_reports(page):
    page.solver.value = "front law"
    page.duration.value = 24.0
    page._on_start(None)
    assert page.job is not None and page.start.disabled and not page.cancel.disabled
    assert page.job.wait(30.0)
    page._poll()
    assert _attr(page.sim_status.object, "ng-sim-state", "data-phase") == "finished"
    assert page.progress.value == 100 and page.cancel.disabled and not page.start.disabled
    assert len(page._track_src.data["t"]) > 1
    assert not page.profile_box.visible  # the front law has no profiles
    if page.view.value == "physical":   # times in hours, with the solver's unit named
        assert " h, l = " in page.sim_status.object
        assert "solver times in units of eta/E = " in page.sim_status.object


def test_free_boundary_run_shows_the_profiles(page):
    page.duration.value = 0.005  # hours
    page._on_start(None)
    assert page.job is not None and page.job.wait(120.0)
    page._poll()
    out = page.job.outcome
    assert out is not None and out.rho is not None and page.profile_box.visible
    um = PAPER_PHYSICAL.scales.length.magnitude
    assert page._profile_src.data["x"] == pytest.approx(out.x_rho * um, rel=1e-14)
    assert page._profile_src.data["rho"] == pytest.approx(out.rho, rel=1e-14)


def test_injected_backends_are_offered():
    app = ExplorerApp(backends={"front only": front_backend}, grid=4)
    assert app.solver.options == ["front only"]
    app.close()


def test_changing_an_input_discards_the_run_but_a_view_change_keeps_it(page):
    page.solver.value = "front law"
    page._on_start(None)
    assert page.job is not None and page.job.wait(30.0)
    page._poll()
    page.view.value = "dimensionless"  # display only
    assert _attr(page.sim_status.object, "ng-sim-state", "data-phase") == "finished"
    page.doses["taxol"].value = 0.4  # a new input: the old run is no longer its picture
    assert page.job is None and len(page._track_src.data["t"]) == 0
    assert _attr(page.sim_status.object, "ng-sim-state", "data-phase") == "discarded"


def test_invalid_run_inputs_show_a_message_and_start_nothing(page):
    page.l0.value = -1.0
    page._on_start(None)
    assert page.job is None
    assert "initial length l(0) [µm] given an invalid value: -1.0" in page.sim_status.object
    page.l0.value = 2.0


def test_an_impossible_plane_keeps_the_state_and_says_why(page):
    page.y_axis.value = page.x_axis.value
    assert _attr(page.summary.object, "ng-state", "data-valid") == "true"
    assert page.plane_message.visible and "must differ" in page.plane_message.object
    assert not page.phase_box.visible
    page.y_axis.value = "physical:chi_cbar"
    assert page.phase_box.visible and not page.plane_message.visible


def test_the_diagram_is_drawn_row_by_row_and_a_newer_change_stops_it(page, monkeypatch):
    from neurogel.explorer import worker
    from neurogel.explorer.planes import PENDING, RowStates, phase_diagram

    monkeypatch.setattr(worker, "DRAW_EVERY", 0.0)  # every row drawn
    request = (page.inputs(), page.x_axis.value, page.y_axis.value, page.view.value)
    states = RowStates("full", "growth cone")
    drawings = list(worker.drawings(*request, page.grid, states, lambda: False))
    assert [rows for _, rows in drawings] == list(range(1, page.grid + 1))
    for d, rows in drawings:  # each drawing holds its rows, and only those
        assert not (d.codes[:rows] == PENDING).any() and (d.codes[rows:] == PENDING).all()
    final = drawings[-1][0]
    assert final.route == "full"
    np.testing.assert_array_equal(final.codes, phase_diagram(*request, n=page.grid).codes)
    superseded = []
    rows = worker.drawings(*request, page.grid, states, lambda: bool(superseded))
    next(rows)
    superseded.append(True)  # a newer change: the work stops
    assert list(rows) == []


def test_the_diagrams_process_draws_the_latest_request_row_by_row():
    """Served, the diagrams are filled in a process of their own: every drawing of the
    latest request comes back (the first row, ..., the complete diagram) with its token, and
    none of a request superseded before it started."""
    import queue as queue_module

    from neurogel.explorer.model import Inputs
    from neurogel.explorer.planes import PENDING, phase_diagram
    from neurogel.explorer.worker import DiagramProcess

    got: queue_module.Queue = queue_module.Queue()
    process = DiagramProcess(lambda token, d, rows: got.put((token, d, rows)))
    try:
        request = (Inputs(), "group:Qmu", "group:Qc", "dimensionless", 8)
        process.submit(1, *request)
        process.submit(2, *request)  # supersedes the first before it is filled
        drawings = []
        while not drawings or drawings[-1][2] < 8:
            drawings.append(got.get(timeout=120.0))
    finally:
        process.close()
    assert {token for token, _, _ in drawings} == {2}
    assert drawings[0][2] == 1 and (drawings[0][1].codes[1:] == PENDING).all()
    np.testing.assert_array_equal(drawings[-1][1].codes, phase_diagram(*request).codes)


def test_a_difference_not_computed_is_said_so(page):
    """Where the full model fails, the approximation's page says its difference was not
    computed, and why, instead of giving a number."""
    import dataclasses

    from neurogel.routes import difference_from_full

    page.route.value = "metamodel"
    ev = page.evaluation
    failed = dataclasses.replace(ev.state, state=State.FAILED, message="wave solver diverged")
    c = difference_from_full("metamodel", ev.state, lambda name: failed)
    html = page._comparison_html(dataclasses.replace(ev, comparison=c))
    assert _attr(html, "ng-route-difference", "data-computed") == "false"
    assert ("relative difference not computed: the full model&#x27;s solve failed: wave "
            "solver diverged") in html
    assert "data-difference" not in html
