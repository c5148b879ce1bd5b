"""Whole-neurite states over a plane of two groups, by the sweep engine.

:class:`NeuriteStates` is a block evaluator of :func:`neurogel.sweep.run_sweep`: at every point
of a block it computes the whole neurite (Sec. IV.A: the axoplasm coupled to the growth cone,
whose stall load sets the tip load, so ``p.Q`` is ignored) by the full model
(:func:`neurogel.neurite.whole.solve_neurite_full`, the stalling threshold computed once per
distinct ``(w, a, eps, Qc, Qmu)`` of the block, the points of each row continued from those
before it, :mod:`neurogel.neurite.plane_rows`) or by the meta-model.  Through the engine the
plane is resumable (a zarr store), runs on local processes or Dask, and a failed point is a
``failed`` state with the solver's status and message.  :func:`sweep_plane` sweeps one plane;
Figs. 6-8 are drawn from it.

Examples
--------
>>> ds = sweep_plane(Dimensionless(), ("vp", [0.05, 0.3]), ("Qc", [0.3]), "metamodel",
...                  workers=1)
>>> [str(s) for s in ds.state.values[0]]
['collapse', 'motile']
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..limits import CHUNK_POINTS
from ..parameters import Dimensionless, ParameterError
from ..results import MESSAGES, Status
from ..routes import DEFAULT_ROUTE, get_route, with_approximations

__all__ = ["ROUTES", "VARIABLES", "NeuriteStates", "sweep_plane"]

#: Routes of the whole neurite a plane can be swept by: the full model (the default) and
#: the meta-model.
ROUTES = with_approximations("neurite")


def _variables() -> dict[str, Any]:
    from ..sweep.store import VARIABLES as AXOPLASM

    return {**AXOPLASM, "state": (str, "", {"long_name": "state of the whole neurite",
                                            "values": AXOPLASM["state"][2]["values"]})}


#: Stored variables: those of the per-point sweeps, ``state`` being the whole neurite's.
VARIABLES: dict[str, Any] = _variables()


@dataclass(frozen=True)
class NeuriteStates:
    """Block evaluator of whole-neurite states by ``route`` (one of :data:`ROUTES`).

    By the full route the points of a grid block are continued along its rows (its last
    axis, :class:`~neurogel.neurite.plane_rows.PlaneRow`); ``continued=False`` solves every
    point alone instead (the threshold once per distinct axoplasm of the block), which gives
    the same states, and thresholds, lengths and velocities to the solvers' tolerance, at
    the cost of independent solves (the baseline of ``benchmarks/bench_plane.py``).
    """

    route: str
    continued: bool = True

    def __post_init__(self) -> None:
        if self.route not in ROUTES:
            raise ParameterError(f"route given an invalid value: {self.route!r}; valid routes "
                                 f"are {list(ROUTES)}")

    @property
    def name(self) -> str:
        """``neurite-full`` or ``neurite-metamodel`` (the store's method)."""
        return f"neurite-{self.route}"

    @property
    def variables(self) -> Mapping[str, Any]:
        """:data:`VARIABLES`."""
        return VARIABLES

    def settings(self) -> dict[str, Any]:
        """None beyond the route, or ``continued=False`` when points are solved alone."""
        return {} if self.continued else {"continued": False}

    def _alone(self, p: Dimensionless, thresholds: dict[tuple[float, ...], float]
               ) -> tuple[Any, Status, str]:
        if self.route != "full":  # a closed form: no threshold to share
            st = get_route(self.route, "neurite").neurite(p)  # type: ignore[misc]
            return st, Status.SUCCESS, MESSAGES[Status.SUCCESS]
        from ..routes import full_threshold
        from ..sweep.methods import threshold_key
        from .whole import solve_neurite_full

        key = threshold_key(p)
        if key not in thresholds:
            th = full_threshold(p)
            thresholds[key] = th.Q_s if th.status.success else math.nan
        q_s = thresholds[key]
        r = solve_neurite_full(p, Q_s=q_s if math.isfinite(q_s) else None)
        return r.state, r.status, r.message

    def _rows(self, block: Any) -> Any:
        """The :class:`~neurogel.neurite.plane_rows.PlaneRow` of a grid block by the full
        route (None: every point alone)."""
        from ..sweep.grid import Grid
        from .plane_rows import PlaneRow

        if not self.continued or self.route != "full" or not isinstance(block, Grid):
            return None

        return PlaneRow(block.axes[-1].name)

    def evaluate(self, block: Any) -> dict[str, np.ndarray]:
        """Every point of ``block``; a solver that raises gives a ``failed`` point."""
        shape = block.shape
        out = {name: np.empty(shape, dtype=object if dtype is str else dtype)
               for name, (dtype, _, _) in VARIABLES.items()}
        indices = list(np.ndindex(*shape))
        points = [block.params(ix) for ix in indices]
        row = self._rows(block)
        shared: dict[tuple[float, ...], Any] = {}  # the thresholds (and rows) of each axoplasm
        for ix, p in zip(indices, points, strict=True):
            t0 = time.perf_counter()
            try:
                if row is not None:
                    r = row.solve(p, shared)
                    st, status, message = r.state, r.status, r.message
                else:
                    st, status, message = self._alone(p, shared)
                values = (st.state.value, st.length, st.velocity, st.Q_mu, st.Q_s, st.Q_gc)
            except Exception as exc:  # a solver bug must not take the sweep down: record it
                status, message = (Status.CONVERGENCE_FAILURE,
                                   f"solver raised {type(exc).__name__}: {exc}")
                values = ("failed", math.nan, math.nan, p.Qmu, math.nan, p.Q_gc)
                if row is not None:  # its branches may be half updated: the next point starts
                    row.restart()
            for name, value in zip(("state", "length", "velocity", "Q_mu", "Q_s", "Q_gc"),
                                   values, strict=True):
                out[name][ix] = value
            out["status"][ix] = int(status)
            out["message"][ix] = message
            out["wall_time"][ix] = time.perf_counter() - t0
        return out


def sweep_plane(base: Dimensionless, x: tuple[str, Sequence[float] | np.ndarray],
                y: tuple[str, Sequence[float] | np.ndarray], route: str = DEFAULT_ROUTE,
                store: Path | None = None, workers: int | None = None,
                scheduler: str | None = None, dask_workers: int | None = None,
                continued: bool = True) -> xr.Dataset:
    """Whole-neurite states, lengths and velocities over the plane ``x`` by ``y``.

    Parameters
    ----------
    base : Dimensionless
        The other groups.
    x, y : (name, values)
        The two swept groups and their values.
    route : str
        One of :data:`ROUTES`: the full model by default, ``"metamodel"`` by name.
    store : Path, optional
        Zarr store to create or resume; by default the plane is kept in memory.
    workers : int, optional
        Local processes (default: all cores).
    scheduler, dask_workers : optional
        Run on the Dask scheduler at this address, or on a local Dask cluster of this many
        workers, instead (:func:`neurogel.sweep.run_sweep`).
    continued : bool
        Continue the points along the rows (:class:`NeuriteStates`); False solves every
        point alone (the baseline of ``benchmarks/bench_plane.py``).

    Returns
    -------
    xarray.Dataset
        The variables of :data:`VARIABLES` over ``(y, x)``, named after the groups, with the
        store's provenance attributes.
    """
    from ..sweep import Axis, Grid, open_dataset, run_sweep

    (xn, xv), (yn, yv) = x, y
    grid = Grid(base, (Axis(yn, tuple(float(v) for v in yv), "list"),
                       Axis(xn, tuple(float(v) for v in xv), "list")))
    run: dict[str, Any] = dict(workers=workers, scheduler=scheduler, dask_workers=dask_workers)
    if workers == 1 and scheduler is None and dask_workers is None:
        # one process: blocks of as many whole rows as a block holds (not the engine's
        # sixteen blocks at least, which keep several processes busy), so that most rows
        # continue from the row above (neurogel.neurite.plane_rows)
        nx = len(grid.axes[1])
        run["chunks"] = (max(1, min(len(grid.axes[0]), CHUNK_POINTS // nx)), nx)
    evaluator = NeuriteStates(route, continued)
    if store is not None:
        run_sweep(grid, evaluator, store, **run)
        return open_dataset(store).load()
    summary = run_sweep(grid, evaluator, None, **run)
    assert summary.store is not None  # a store in memory is handed back in the summary
    return summary.store.open_dataset()

