"""The Panel page of the explorer: controls on the left, views on the right.

Every control change calls :meth:`ExplorerApp.update`, which evaluates the state by the
chosen route (the full model unless the meta-model is asked for by name,
:func:`neurogel.explorer.model.evaluate`) synchronously: the headline names the route, and an
approximation's says how far it is from the full model there.  The phase diagram by the same
route is filled row by row in a process of its own
(:class:`~neurogel.explorer.worker.DiagramProcess`), the rows drawn as they come, and dropped
as soon as a newer change supersedes it.  Drawing
replaces the data of the Bokeh sources.  A rejected input or a failed solve shows its
message and hides the pictures rather than drawing a wrong one.  The time-dependent run goes
to a :class:`~neurogel.explorer.simulation.SimulationJob` thread that a periodic callback
polls for progress and partial results; the Cancel button stops it.

Elements that the end-to-end tests read carry CSS classes ``ng-*`` and ``data-*`` attributes
with the full-precision values.
"""

from __future__ import annotations

import functools
import html
import math

import numpy as np
import panel as pn
from bokeh.models import ColumnDataSource, LogScale

from ..parameters import ParameterError, check_finite
from ..results import State
from ..routes import DEFAULT_ROUTE
from . import plots
from .controls import (
    DOSE_CONTROLS,
    FORCE_CONTROL,
    GROWTH_CONE,
    LOAD_MODES,
    PHYSICAL_CONTROLS,
    TIP_FORCE,
    ControlSpec,
)
from .model import HEADLINE_VALUE, ROUTE_LABELS, ROUTES, VIEWS, Evaluation, Inputs, evaluate
from .planes import PENDING, PhaseDiagram, RowStates, available_axes
from .simulation import BACKENDS, Backend, SimulationJob, SimulationOutcome, SimulationRequest
from .worker import DiagramProcess, drawings

__all__ = ["ExplorerApp", "create_app"]

_DEFAULT_PLANE = {"physical": ("physical:sigma_mu", "physical:chi_cbar"),
                  "dimensionless": ("group:Qmu", "group:Qc")}
_LOAD_NAMES = {"Q_mu": "Qμ microtubules", "Q_s": "Qs axoplasm", "Q_gc": "Qgc growth cone",
               "Q_tip": "tip load", "Q_applied": "applied load"}
_LOAD_SHORT = {"Q_mu": "Qμ", "Q_s": "Qs", "Q_gc": "Qgc", "Q_tip": "Qtip", "Q_applied": "Q"}
#: The options of the route select: the full model first (the default), then the
#: approximations by name.
_ROUTE_OPTIONS = {(f"{ROUTE_LABELS[r]} (default)" if k == 0 else
                   f"{ROUTE_LABELS[r]} (approximation)"): r for k, r in enumerate(ROUTES)}


def _slider(spec: ControlSpec, css: str) -> pn.widgets.EditableFloatSlider:
    return pn.widgets.EditableFloatSlider(
        label=spec.label, start=spec.start, end=spec.end, value=spec.value, step=spec.step,
        css_classes=[css], width=300)


def _positive(value: object, label: str) -> float:
    """``value`` as a finite positive float, or ParameterError naming the control."""
    x = check_finite(label, value)
    if not x > 0.0:
        raise ParameterError(f"{label} given an invalid value: {value!r}; allowed range is "
                             "(0, inf)")
    return x


def _fmt(value: float, unit: str) -> str:
    if math.isnan(value):
        return "—"
    if math.isinf(value):
        return "∞"
    return f"{value:.4g} {unit}".strip()


class ExplorerApp:
    """One page (one browser session): widgets, views and the current simulation job.

    Parameters
    ----------
    backends : mapping of str to callable, optional
        Simulation backends offered (default :data:`~neurogel.explorer.simulation.BACKENDS`).
    grid : int
        Points per axis of the phase diagram.
    """

    def __init__(self, backends: dict[str, Backend] | None = None, grid: int = 30) -> None:
        self.backends = dict(backends or BACKENDS)
        self.grid = grid
        self.job: SimulationJob | None = None
        self._poller: pn.io.callbacks.PeriodicCallback | None = None
        self.evaluation: Evaluation | None = None
        self._sim_scales = (1.0, 1.0, 1.0)  # h, um and um/h per unit, set when a run starts
        self._run = 0  # number of the latest run (data-run of its status, so a page can wait)
        self._phase_token = 0
        # what the diagrams of each (route, load) keep, drawn without a server
        self._row_states: dict[tuple[str, str], RowStates] = {}
        self._diagrams: DiagramProcess | None = None  # served: the diagrams' process
        self._build_widgets()
        self._build_views()
        self.update()

    # ------------------------------------------------------------------ construction
    def _build_widgets(self) -> None:
        self.view = pn.widgets.RadioButtonGroup(label="view", options=list(VIEWS),
                                                value="physical", css_classes=["ng-view"])
        self.load = pn.widgets.RadioButtonGroup(label="load", options=list(LOAD_MODES),
                                                value=GROWTH_CONE, css_classes=["ng-load"])
        self.route = pn.widgets.Select(label="route of the state and the diagram",
                                       options=_ROUTE_OPTIONS, value=ROUTES[0],
                                       css_classes=["ng-route"], width=300)
        self.force = _slider(FORCE_CONTROL, "ng-force")
        self.params = {c.name: _slider(c, f"ng-param-{c.name}") for c in PHYSICAL_CONTROLS}
        self.doses = {c.name: _slider(c, f"ng-dose-{c.name.replace(' ', '-')}")
                      for c in DOSE_CONTROLS}
        self.x_axis = pn.widgets.Select(label="x axis", css_classes=["ng-x-axis"], width=300)
        self.y_axis = pn.widgets.Select(label="y axis", css_classes=["ng-y-axis"], width=300)
        self._set_axis_options()
        self.l0 = pn.widgets.FloatInput(label="initial length l(0) [µm]", value=2.0, step=0.1,
                                        css_classes=["ng-l0"], width=145)
        self.duration = pn.widgets.FloatInput(label="duration [h]", value=24.0, step=1.0,
                                              css_classes=["ng-duration"], width=145)
        self.solver = pn.widgets.Select(label="model", options=list(self.backends),
                                        css_classes=["ng-solver"], width=300)
        self.start = pn.widgets.Button(label="Start simulation", color="primary",
                                       css_classes=["ng-start"])
        self.cancel = pn.widgets.Button(label="Cancel", color="warning", disabled=True,
                                        css_classes=["ng-cancel"])
        self.progress = pn.indicators.Progress(value=0, max=100, width=300,
                                               css_classes=["ng-progress"])
        self.start.on_click(self._on_start)
        self.cancel.on_click(self._on_cancel)
        watched = [self.view, self.load, self.route, self.force, self.x_axis, self.y_axis,
                   *self.params.values(), *self.doses.values()]
        for w in watched:
            w.param.watch(self._on_change, "value")

    def _build_views(self) -> None:
        self.message = pn.pane.HTML("", css_classes=["ng-message"], visible=False,
                                    sizing_mode="stretch_width")
        self.summary = pn.pane.HTML("", css_classes=["ng-summary"], sizing_mode="stretch_width")
        self.sim_status = pn.pane.HTML("", css_classes=["ng-sim-status"])
        self.plane_message = pn.pane.HTML("", visible=False, width=520)
        self.phase_status = pn.pane.HTML("", css_classes=["ng-phase-status-pane"], width=0,
                                         height=0, margin=0)
        self._phase_src = {code: ColumnDataSource(dict(left=[], right=[], bottom=[], top=[]))
                           for code in plots.CODE_COLOURS}
        self._point_src = ColumnDataSource(dict(x=[], y=[]))
        self.phase_pane = pn.pane.Bokeh(plots.phase_figure(self._phase_src, self._point_src))
        self._loads_src = ColumnDataSource(dict(x=[], y=[], name=[], colour=[]))
        self._bands_src = ColumnDataSource(dict(left=[], right=[], colour=[]))
        self.loads_pane = pn.pane.Bokeh(plots.loads_figure(self._bands_src, self._loads_src))
        self._track_src = ColumnDataSource(dict(t=[], l=[]))
        self._profile_src = ColumnDataSource(dict(x=[], rho=[], v_mu=[]))
        self.track_pane = pn.pane.Bokeh(plots.track_figure(self._track_src))
        self.track_box = pn.Column(self.track_pane, css_classes=["ng-track"])
        self.profile_pane = pn.pane.Bokeh(plots.profile_figure(self._profile_src))
        # visibility is toggled on containers: a Bokeh pane ties it to its figure
        self.phase_box = pn.Column(self.phase_pane, pn.pane.HTML(plots.LEGEND, width=520),
                                   css_classes=["ng-phase"])
        self.loads_box = pn.Column(self.loads_pane, css_classes=["ng-loads"])
        self.profile_box = pn.Column(self.profile_pane, visible=False,
                                     css_classes=["ng-profiles"])

    def _set_axis_options(self) -> None:
        axes = available_axes(self.view.value, self.load.value)
        options = {a.label: a.key for a in axes}
        keys = set(options.values())
        x, y = self.x_axis.value, self.y_axis.value
        dx, dy = _DEFAULT_PLANE[self.view.value]
        self.x_axis.options, self.y_axis.options = options, options
        self.x_axis.value = x if x in keys else dx
        self.y_axis.value = y if y in keys else dy

    # ------------------------------------------------------------------ inputs
    def inputs(self) -> Inputs:
        """The current control values as model inputs (SI units)."""
        physical = {c.name: c.to_si(self.params[c.name].value) for c in PHYSICAL_CONTROLS}
        doses = {c.name: float(self.doses[c.name].value) for c in DOSE_CONTROLS}
        return Inputs(physical, self.load.value, float(self.force.value), doses,
                      self.route.value)

    # ------------------------------------------------------------------ updates
    def _on_change(self, event: object) -> None:
        owner = getattr(event, "obj", None)
        if owner is self.view or owner is self.load:
            self._set_axis_options()
        self.force.visible = self.load.value == TIP_FORCE
        if owner in (self.view, self.x_axis, self.y_axis):  # display only: redraw the run
            if self.job is not None and self.job.partial is not None:
                self._draw_run(self.job.partial)
            if self.job is not None and self.job.outcome is not None:
                self.sim_status.object = self._outcome_html(self.job.outcome)
        else:  # the inputs changed: a run of the old inputs would be a wrong picture
            self._discard_run()
        self.update()

    def _discard_run(self) -> None:
        if self.job is None:
            return
        self.job.cancel()
        self.job = None
        if self._poller is not None:
            self._poller.stop()
            self._poller = None
        self._track_src.data = dict(t=[], l=[])
        self._profile_src.data = dict(x=[], rho=[], v_mu=[])
        self.profile_box.visible = False
        self.progress.value = 0
        self.cancel.disabled = True
        self.sim_status.object = ('<div class="ng-sim-state" data-phase="discarded">The inputs '
                                  'changed: the run was discarded; start a new one.</div>')

    def update(self) -> None:
        """Re-evaluate: the summary and the loads at once, the phase diagram in the
        diagrams' process, row by row, each batch of rows drawn when done unless a newer
        change superseded it (the work then stops at the next point)."""
        inputs = self.inputs()
        ev = evaluate(inputs)
        self.evaluation = ev
        self._phase_token += 1
        if self._diagrams is not None:  # the diagram of the inputs before is not wanted
            self._diagrams.supersede(self._phase_token)
        if not ev.ok:
            self._show_error(ev.message, "No answer" if ev.solver_failed else "Invalid input")
            return
        self.message.visible = False
        self.message.object = ""
        self.summary.object = self._summary_html(ev)
        self._draw_loads(ev)
        self.start.disabled = self.job is not None and self.job.running
        request = (inputs, self.x_axis.value, self.y_axis.value, self.view.value, self.grid)
        doc = pn.state.curdoc
        token = self._phase_token
        if doc is None or doc.session_context is None:  # no server: draw synchronously
            key = (inputs.route, inputs.load)
            states = self._row_states.setdefault(key, RowStates(*key))
            for d, rows in drawings(*request, states, lambda: token != self._phase_token):
                self._draw_phase(token, d, rows)
            return
        if self._diagrams is None:
            self._diagrams = DiagramProcess(
                lambda t, d, rows: doc.add_next_tick_callback(
                    functools.partial(self._draw_phase, t, d, rows)))
        diagrams = self._diagrams

        def start() -> None:
            if token == self._phase_token:
                diagrams.submit(token, *request)

        # the diagram starts once this change's headline has gone to the page
        doc.add_next_tick_callback(start)

    def _show_error(self, text: str, what: str) -> None:
        self.message.object = (f'<div class="ng-error" role="alert" style="color:#a50f15;'
                               f'font-weight:bold">{what}: {html.escape(text)}</div>')
        self.message.visible = True
        self.summary.object = ('<div class="ng-state" data-state="" data-valid="false">'
                               'state: — (no result for these inputs)</div>')
        for pane in (self.phase_box, self.loads_box, self.plane_message):
            pane.visible = False
        self.start.disabled = True

    def _summary_html(self, ev: Evaluation) -> str:
        assert ev.state is not None
        view = self.view.value
        q = ev.quantities(view)
        state = ev.state.state.value
        deciding = HEADLINE_VALUE.get(ev.state.state)
        shown = f" {_fmt(*q[deciding])}" if deciding else ""
        label = ROUTE_LABELS[ev.route]
        rows = [f'<div class="ng-state" data-state="{state}" data-valid="true" '
                f'data-route="{ev.route}" style="font-size:1.4em">state: <b>{state}</b>'
                f'{html.escape(shown)} ({label})</div>']
        if ev.comparison is not None:
            rows.append(self._comparison_html(ev))
        if ev.state.message:  # why undecided, or that a static state is unstable here
            rows.append(f'<div class="ng-state-note" style="color:#8c6d00">'
                        f'{html.escape(ev.state.message)}</div>')
        for key in ("length", "velocity"):
            value, unit = q[key]
            rows.append(f'<div class="ng-{key}" data-value="{value!r}" data-unit="{unit}">'
                        f'{key}: {_fmt(value, unit)}</div>')
        loads = " · ".join(f'<span class="ng-load-{k}" data-value="{q[k][0]!r}">'
                           f'{_LOAD_NAMES[k]} {_fmt(*q[k])}</span>' for k in ev.loads())
        rows.append(f"<div>{loads}</div>")
        p = ev.params
        assert p is not None
        rows.append('<div class="ng-groups" style="color:#555">treated groups: ' + ", ".join(
            f"{k} = {getattr(p, k):.4g}" for k in ("a", "eps", "w", "Qc", "Qmu", "vp"))
            + f", L/(2lc) = {p.gc_length_ratio:.4g}</div>")
        rows += [f'<div class="ng-warning" style="color:#8c6d00">note: {html.escape(w)}</div>'
                 for w in ev.warnings]
        return "\n".join(rows)

    def _comparison_html(self, ev: Evaluation) -> str:
        """How far the approximation's headline is from the full model at this point
        (:func:`neurogel.routes.difference_from_full`), or why that was not computed."""
        c = ev.comparison
        assert c is not None
        full, mine = ROUTE_LABELS[DEFAULT_ROUTE], ROUTE_LABELS[ev.route]
        gives = f"the {full} gives {c.full_state}" if c.full_state else ""
        if c.relative_difference is None:
            text = (f"{mine}, an approximation: {gives + '; ' if gives else ''}relative "
                    f"difference not computed: {c.reason}")
            return (f'<div class="ng-route-difference" data-computed="false" '
                    f'style="color:#8c6d00">{html.escape(text)}</div>')
        assert c.full_value is not None
        full_value = _fmt(*ev.shown(c.quantity, c.full_value, self.view.value))
        text = (f"{mine}, an approximation: {gives} {full_value} here; relative difference "
                f"of the {c.quantity} {100 * c.relative_difference:+.4g} %")
        return (f'<div class="ng-route-difference" data-computed="true" '
                f'data-quantity="{c.quantity}" data-difference="{c.relative_difference!r}" '
                f'data-reference-state="{c.full_state}" style="color:#8c6d00">'
                f'{html.escape(text)}</div>')

    def _draw_loads(self, ev: Evaluation) -> None:
        q = ev.quantities(self.view.value)
        names = list(ev.loads())
        xs = [q[k][0] for k in names]
        lo, hi = min(xs), max(xs)
        pad = 0.25 * (hi - lo) if hi > lo else max(abs(hi), 1.0) * 0.25
        start, end = lo - pad, hi + pad
        q_mu, q_s = q["Q_mu"][0], q["Q_s"][0]
        bands = [(start, min(q_mu, end), State.COLLAPSE), (q_mu, max(q_s, q_mu), State.STATIC),
                 (max(q_s, q_mu), end, State.MOTILE)]
        self._bands_src.data = dict(left=[b[0] for b in bands], right=[b[1] for b in bands],
                                    colour=[plots.STATE_COLOURS[b[2]] for b in bands])
        heights = [0.15 + 0.2 * i for i in range(len(names))]
        self._loads_src.data = dict(x=xs, y=heights, name=[_LOAD_SHORT[k] for k in names],
                                    colour=["#2b83ba"] * len(names))
        fig = self.loads_pane.object
        fig.x_range.start, fig.x_range.end = start, end
        unit = q["Q_mu"][1]
        fig.xaxis.axis_label = f"tip force [{unit}]" if unit else "load Q (dimensionless)"
        self.loads_box.visible = True

    def _draw_phase(self, token: int, d: PhaseDiagram | str, filled: int = 0) -> None:
        if token != self._phase_token:
            return
        if isinstance(d, str):  # the plane, not the inputs, is invalid: keep the state shown
            self.phase_box.visible = False
            self.plane_message.object = (f'<div class="ng-plane-error" role="alert" '
                                         f'style="color:#a50f15">Cannot draw this plane: '
                                         f'{html.escape(d)}</div>')
            self.plane_message.visible = True
            return
        self.plane_message.visible = False
        fig = self.phase_pane.object
        log_x, log_y = d.x_axis.log, d.y_axis.log
        if isinstance(fig.x_scale, LogScale) != log_x or isinstance(fig.y_scale,
                                                                    LogScale) != log_y:
            fig = plots.phase_figure(self._phase_src, self._point_src, log_x, log_y)
            self.phase_pane.object = fig
        xe, ye = plots.edges(d.x, log_x), plots.edges(d.y, log_y)
        for code, src in self._phase_src.items():
            jj, ii = (d.codes == code).nonzero()
            src.data = dict(left=xe[ii], right=xe[ii + 1], bottom=ye[jj], top=ye[jj + 1])
        self._point_src.data = dict(x=[d.x0], y=[d.y0])
        fig.xaxis.axis_label, fig.yaxis.axis_label = d.x_axis.label, d.y_axis.label
        ny, nx = d.codes.shape
        complete = not (d.codes == PENDING).any()
        what = "whole-neurite" if self.load.value == GROWTH_CONE else "towed axoplasm"
        progress = "" if complete else f", rows {filled} of {ny}"
        self.phase_pane.object.title.text = (f"{what} phase diagram, {ROUTE_LABELS[d.route]} "
                                             f"({nx} x {ny}{progress})")
        self.phase_box.visible = True
        self.phase_status.object = (f'<span class="ng-phase-status" data-token="{token}" '
                                    f'data-route="{d.route}" data-rows="{filled}" '
                                    f'data-complete="{str(complete).lower()}"></span>')

    # ------------------------------------------------------------------ simulation
    def _on_start(self, _event: object) -> None:
        ev = self.evaluation
        if ev is None or not ev.ok or (self.job is not None and self.job.running):
            return
        assert ev.params is not None and ev.state is not None and ev.physical is not None
        s = ev.physical.scales
        try:
            l0_um, hours = (_positive(w.value, w.label) for w in (self.l0, self.duration))
            request = SimulationRequest(
                ev.params.replace(Q=ev.state.Q_tip), l0=l0_um / s.length.to("um").magnitude,
                t_end=hours * 3600.0 / s.time.to("s").magnitude,
                growth_cone=ev.load == GROWTH_CONE)
        except ValueError as exc:
            self.sim_status.object = (f'<div class="ng-sim-error" style="color:#a50f15">'
                                      f'Invalid input: {html.escape(str(exc))}</div>')
            return
        self._sim_scales = (s.time.to("h").magnitude, s.length.to("um").magnitude,
                            s.velocity.to("um/h").magnitude)
        self.job = SimulationJob(request, self.backends[self.solver.value])
        self._run += 1
        self.job.start()
        self.start.disabled, self.cancel.disabled = True, False
        self.progress.value = 0
        self.sim_status.object = (f'<div class="ng-sim-state" data-phase="running" '
                                  f'data-run="{self._run}">running…</div>')
        self._poller = pn.state.add_periodic_callback(self._poll, period=200)

    def _on_cancel(self, _event: object) -> None:
        if self.job is not None:
            self.job.cancel()

    def _poll(self) -> None:
        job = self.job
        if job is None:  # discarded
            if self._poller is not None:
                self._poller.stop()
                self._poller = None
            return
        self.progress.value = int(round(100 * job.progress))
        if job.partial is not None:
            self._draw_run(job.partial)
        if job.running:
            return
        if self._poller is not None:
            self._poller.stop()
            self._poller = None
        self.start.disabled = not (self.evaluation is not None and self.evaluation.ok)
        self.cancel.disabled = True
        out = job.outcome
        if out is None:
            self.sim_status.object = (f'<div class="ng-sim-state" data-phase="failed" '
                                      f'data-run="{self._run}" style="color:#a50f15">'
                                      f'{html.escape(job.error)}</div>')
            return
        self.sim_status.object = self._outcome_html(out)

    def _outcome_html(self, out: SimulationOutcome) -> str:
        phase = "cancelled" if out.cancelled else "finished"
        physical = self.view.value == "physical"
        t_h, l_um, v_um_h = self._sim_scales if physical else (1.0, 1.0, 1.0)
        length, velocity = out.final_length * l_um, out.final_velocity * v_um_h
        t_end = float(out.t[-1]) * t_h if out.t.size else math.nan
        unit_l, unit_v, unit_t = ("µm", "µm/h", "h") if physical else ("", "", "")
        # the solver's message speaks in its own time unit eta/E: say what that is in hours
        scale = (f" (solver times in units of eta/E = {_fmt(self._sim_scales[0], 'h')})"
                 if physical else "")
        return (f'<div class="ng-sim-state" data-phase="{phase}" data-run="{self._run}" '
                f'data-state="{out.state.value}" '
                f'data-length="{length!r}" data-velocity="{velocity!r}">'
                f'{phase}: state <b>{out.state.value}</b> at t = {_fmt(t_end, unit_t)}, '
                f'l = {_fmt(length, unit_l)}, dl/dt = {_fmt(velocity, unit_v)}<br><small>'
                f'{html.escape(out.message)}{html.escape(scale)} '
                f'[{html.escape(out.backend)}]</small></div>')

    def _draw_run(self, out: SimulationOutcome) -> None:
        physical = self.view.value == "physical"
        t_h, l_um, v_um_h = self._sim_scales if physical else (1.0, 1.0, 1.0)
        self._track_src.data = dict(t=out.t * t_h, l=out.length * l_um)
        fig = self.track_pane.object
        fig.xaxis.axis_label = "t [h]" if physical else "t"
        fig.yaxis.axis_label = "l [µm]" if physical else "l"
        if out.x_rho is not None and out.rho is not None and out.v_mu is not None:
            v_mu = np.interp(out.x_rho, out.x_v, out.v_mu)
            self._profile_src.data = dict(x=out.x_rho * l_um, rho=out.rho, v_mu=v_mu * v_um_h)
            fig = self.profile_pane.object
            fig.xaxis.axis_label = "x [µm]" if physical else "x"
            fig.yaxis[0].axis_label = "ρ (1)" if physical else "ρ"
            fig.yaxis[1].axis_label = "vμ [µm/h]" if physical else "vμ"
            self.profile_box.visible = True
        else:
            self.profile_box.visible = False

    def close(self) -> None:
        """Stop the run and the diagrams' process (when the browser session ends)."""
        if self.job is not None:
            self.job.cancel()
        if self._poller is not None:
            self._poller.stop()
            self._poller = None
        if self._diagrams is not None:
            self._diagrams.close()
            self._diagrams = None

    # ------------------------------------------------------------------ layout
    def layout(self) -> pn.viewable.Viewable:
        """The page: three columns that wrap (a flex box) where the window is too narrow
        for them side by side, so that the page never scrolls sideways."""
        controls = pn.Column(
            "## neurogel explorer", self.view, self.route, "### load at the tip", self.load,
            self.force,
            "### Table I parameters", *self.params.values(),
            "### drug treatments (Table II)", *self.doses.values(), width=340)
        sim = pn.Column("### time-dependent run", self.solver, pn.Row(self.l0, self.duration),
                        pn.Row(self.start, self.cancel), self.progress, self.sim_status,
                        self.track_box, self.profile_box, width=540)
        views = pn.Column(self.message, self.summary, self.loads_box,
                          pn.Row(self.x_axis, self.y_axis), self.plane_message, self.phase_box,
                          self.phase_status, width=640)
        self.force.visible = self.load.value == TIP_FORCE
        return pn.FlexBox(controls, views, sim, flex_wrap="wrap", align_items="flex-start",
                          sizing_mode="stretch_width")


def create_app(backends: dict[str, Backend] | None = None) -> pn.viewable.Viewable:
    """A fresh page (called once per browser session by the server)."""
    app = ExplorerApp(backends)
    if pn.state.curdoc is not None and pn.state.curdoc.session_context is not None:
        pn.state.on_session_destroyed(lambda _ctx: app.close())
    return app.layout()
