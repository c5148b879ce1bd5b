"""Uncertainty, sensitivity and calibration over the measured parameter ranges of Table I.

* :mod:`~neurogel.uq.space`: parameter spaces (ranges, uniform or log-uniform) and samples;
* :mod:`~neurogel.uq.model`: the quantities of interest of one parameter set;
* :mod:`~neurogel.uq.runner`: chunked evaluation, local processes or Dask, resumable zarr;
* :mod:`~neurogel.uq.propagate`: state probabilities and velocity / length distributions;
* :mod:`~neurogel.uq.stats`: the confidence intervals used by the summaries.
"""

from .propagate import Propagation, propagate, summarise
from .space import ParameterSpace, Range, parse_range

__all__ = ["ParameterSpace", "Range", "parse_range", "Propagation", "propagate", "summarise"]
