"""Parameter sweeps at scale: grids, per-point methods and block evaluators, a resumable zarr
store, execution on local processes or Dask, the phase boundaries of the (Q, eps) diagram
(Fig. 5(a)), and the one routine of every 2-D phase grid (:func:`phase_grid`).

>>> from neurogel.sweep import Grid, parse_axis, METHODS
>>> sorted(METHODS)
['eps0', 'full', 'metamodel', 'simulation']
"""

from .engine import SweepSummary, run_sweep, summarize
from .grid import Axis, Grid, Points, parse_axis, phase_grid, read_points
from .lock import StoreLocked, store_lock
from .methods import METHODS, get_method
from .store import StoreError, open_dataset, open_store

__all__ = [
    "METHODS", "Axis", "Grid", "Points", "StoreError", "StoreLocked", "SweepSummary",
    "get_method", "open_dataset", "open_store", "parse_axis", "phase_grid", "read_points",
    "run_sweep", "store_lock", "summarize",
]
