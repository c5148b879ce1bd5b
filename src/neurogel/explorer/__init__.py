"""Interactive explorer of the neurite model in the browser (``neurogel explore``).

The package is split so that everything except the page itself is plain, testable Python:

:mod:`~neurogel.explorer.controls`
    the controls (Table I parameters with units and ranges, the load, the drug doses);
:mod:`~neurogel.explorer.model`
    control values -> validated parameters -> whole-neurite or towed state by a route (the
    full model unless the meta-model is asked for), in both views;
:mod:`~neurogel.explorer.planes`
    the phase diagram in a chosen plane of parameters, groups or doses, by the page's route;
:mod:`~neurogel.explorer.worker`
    the diagrams of a served page, filled row by row in a process of their own;
:mod:`~neurogel.explorer.simulation`
    a cancellable time-dependent run in a worker thread, with progress;
:mod:`~neurogel.explorer.plots`, :mod:`~neurogel.explorer.app` and
:mod:`~neurogel.explorer.server`
    the Bokeh figures, the Panel page and the local web server (imported only when serving).
"""

from __future__ import annotations

__all__: list[str] = []
