"""Parameter sweeps at scale: grids, per-point methods, a resumable zarr store, execution on
local processes or Dask, and the phase boundaries of the (Q, eps) diagram (Fig. 5(a)).

>>> from neurogel.sweep import Grid, parse_axis, METHODS
>>> sorted(METHODS)
['eps0', 'full', 'metamodel', 'neurite-full', 'neurite-metamodel', 'simulate']
"""

from .engine import SweepSummary, run_sweep, summarize
from .grid import Axis, Grid, Points, parse_axis, read_points
from .methods import METHODS, MethodUnavailable, get_method
from .store import StoreError, open_dataset, open_store

__all__ = [
    "METHODS", "Axis", "Grid", "MethodUnavailable", "Points", "StoreError", "SweepSummary",
    "get_method", "open_dataset", "open_store", "parse_axis", "read_points", "run_sweep",
    "summarize",
]
