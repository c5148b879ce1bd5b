"""Uncertainty, sensitivity and calibration over the measured parameter ranges of Table I.

* :mod:`~neurogel.uq.space`: parameter spaces (ranges, uniform or log-uniform) and samples;
* :mod:`~neurogel.uq.groups`: the map to the dimensionless groups, vectorised over samples;
* :mod:`~neurogel.uq.model`: the quantities of interest of one parameter set;
* :mod:`~neurogel.uq.sample`, :mod:`~neurogel.uq.execute`: a sample as the list of points of
  a sweep, evaluated block by block through the sweep engine and store (resumable, local
  processes or Dask);
* :mod:`~neurogel.uq.propagate`: state probabilities and velocity / length distributions,
  with the intervals of :mod:`~neurogel.uq.stats`;
* :mod:`~neurogel.uq.sensitivity`: Sobol' indices;
* :mod:`~neurogel.uq.observations`, :mod:`~neurogel.uq.forward`,
  :mod:`~neurogel.uq.calibrate`: fits to measured data, least squares and MCMC;
* files are written in CF form by :func:`neurogel.cf.write_dataset`.
"""

from .calibrate import CalibrationProblem, FitResult, fit, posterior
from .execute import evaluate
from .observations import Observations, read_observations
from .propagate import Propagation, propagate, summarise
from .sensitivity import sobol_indices
from .space import ParameterSpace, Range, parse_range

__all__ = [
    "CalibrationProblem", "FitResult", "Observations", "ParameterSpace", "Propagation", "Range",
    "evaluate", "fit", "parse_range", "posterior", "propagate", "read_observations",
    "sobol_indices", "summarise",
]
