"""Calibration: fit chosen physical parameters to observations, with their uncertainties.

The fitted parameters and their bounds are a :class:`~neurogel.uq.space.ParameterSpace`
(its base holds every other parameter).  The fit works on the unit cube ``u`` of that space,
so that a ``log-uniform`` parameter is fitted in its logarithm and a ``uniform`` one linearly.

Least squares
    :func:`fit` minimises ``sum_k ((prediction_k - value_k) / sigma_k)^2`` by
    ``scipy.optimize.least_squares`` (trust-region reflective, inside the bounds), started
    from the best of a scrambled Sobol' scan of the bounds (the velocity is flat, zero, on
    the static side of the threshold, so a local start can be stuck).  The covariance is
    ``(J^T J)^-1`` in ``u``, scaled by the reduced chi-square when the observations carry no
    sigma, and mapped to physical units by the derivative of ``u -> x`` (delta method).
    Parameters that the data cannot separate (a singular ``J^T J``) get infinite standard
    deviations and ``identifiable = False``; a parameter ending on a bound is named in the
    message.

MCMC
    :func:`posterior` samples ``p(u | data) ~ exp(-chi^2/2)`` with the prior of the space
    (uniform or log-uniform inside the bounds) by the affine-invariant ensemble sampler of
    emcee, seeded; with unknown sigma the least-squares estimate is used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import xarray as xr
from scipy.optimize import least_squares
from scipy.stats import qmc

from ..parameters import ParameterError
from ..results import MESSAGES, SolverResult, Status, provenance
from ..routes import DEFAULT_ROUTE
from .forward import predict
from .groups import dimensionless_columns
from .model import check_route
from .observations import Observations
from .space import ParameterSpace

__all__ = ["START_ROUTE", "CalibrationProblem", "FitResult", "default_walkers", "fit", "posterior"]

#: The route whose fit, from a scan of the bounds, starts the fit of any other route (its
#: closed forms make the scan cheap): an approximation used only as a starting point.
START_ROUTE = "metamodel"


@dataclass(frozen=True)
class CalibrationProblem:
    """Fitted parameters (with bounds and scale), observations and the model route (by
    default the full model; an approximation by name).

    Examples
    --------
    >>> space = ParameterSpace.from_specs(["sigma_mu=-90Pa:90Pa"])
    >>> obs = Observations.from_rows([("neurite_velocity", None, 10.0, 1.0)])
    >>> res = fit(CalibrationProblem(space, obs, "metamodel"))
    >>> round(res.value("sigma_mu"), 2), round(res.groups["Qmu"], 4), res.route
    (-4.75, -0.0158, 'metamodel')
    """

    space: ParameterSpace
    observations: Observations
    route: str = DEFAULT_ROUTE

    def __post_init__(self) -> None:
        check_route(self.route)
        n, m = self.space.dimension, self.observations.size
        if not self.observations.has_sigma and m <= n:
            raise ParameterError(
                f"{m} observation(s) without sigma cannot fit {n} parameter(s) and estimate "
                "the noise: give a sigma column or more observations"
            )

    def predict_unit(self, u: np.ndarray) -> np.ndarray:
        """Predictions at the unit-cube point ``u``."""
        x = self.space.from_unit(np.asarray(u, dtype=float)[None, :])[0]
        return predict(self.space, x, self.observations, self.route)

    def residuals(self, u: np.ndarray) -> np.ndarray:
        """Normalised residuals ``(prediction - value) / sigma`` (non-finite off the model)."""
        obs = self.observations
        with np.errstate(invalid="ignore"):
            return (self.predict_unit(u) - obs.value) / obs.sigma

    def chi2(self, u: np.ndarray) -> float:
        """Sum of squared residuals; ``inf`` where the model predicts no finite value."""
        r = self.residuals(u)
        return float(r @ r) if np.all(np.isfinite(r)) else math.inf

    def dx_du(self, u: np.ndarray) -> np.ndarray:
        """Derivative of each physical parameter with respect to its unit coordinate."""
        x = self.space.from_unit(np.asarray(u, dtype=float)[None, :])[0]
        return np.array([(r.high - r.low) if r.distribution == "uniform"
                         else x[j] * math.log(r.high / r.low)
                         for j, r in enumerate(self.space.ranges)])


@dataclass(frozen=True)
class FitResult(SolverResult):
    """Best-fit values with their standard deviations, correlations and fit statistics.

    ``unit`` is the optimum on the unit cube, ``sigma_scale`` the factor applied to the
    covariance (the reduced chi-square's root without sigma, 1 otherwise), ``route`` the
    route of the predictions, ``groups`` the dimensionless groups at the optimum.
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    values: np.ndarray
    std: np.ndarray
    covariance: np.ndarray
    unit: np.ndarray
    chi2: float
    dof: int
    sigma_scale: float
    predictions: np.ndarray
    residuals: np.ndarray
    identifiable: bool
    status: Status
    message: str
    nfev: int
    route: str
    groups: dict[str, float] = field(default_factory=dict)

    @property
    def correlation(self) -> np.ndarray:
        """Correlation matrix of the fitted parameters (NaN where not identifiable)."""
        d = np.sqrt(np.diag(self.covariance))
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.covariance / np.outer(d, d)

    def value(self, name: str) -> float:
        """Best-fit value of ``name``."""
        return float(self.values[self._index(name)])

    def stddev(self, name: str) -> float:
        """Standard deviation of ``name``."""
        return float(self.std[self._index(name)])

    def interval(self, name: str, level: float = 0.95) -> tuple[float, float]:
        """Central ``level`` confidence interval of ``name``: value -/+ z std (normal z).

        Examples
        --------
        >>> space = ParameterSpace.from_specs(["sigma_mu=-90Pa:90Pa"])
        >>> obs = Observations.from_rows([("neurite_velocity", None, 10.0, 1.0)])
        >>> lo, hi = fit(CalibrationProblem(space, obs)).interval("sigma_mu")  # full model
        >>> lo < -60.1 < hi
        True
        """
        if not 0.0 < level < 1.0:
            raise ParameterError(f"level must lie in (0, 1), got {level!r}")
        from scipy.stats import norm

        z = float(norm.ppf(0.5 + level / 2.0))
        v, s = self.value(name), self.stddev(name)
        return v - z * s, v + z * s

    def _index(self, name: str) -> int:
        if name not in self.names:
            raise ParameterError(f"{name!r} was not fitted; fitted parameters are "
                                 f"{list(self.names)}")
        return self.names.index(name)

    def to_dataset(self, obs: Observations) -> xr.Dataset:
        """The fit as a dataset over ``parameter`` (and ``observation`` for the residuals)."""
        corr = np.where(np.isfinite(self.correlation), self.correlation, np.nan)
        return xr.Dataset(
            {"value": ("parameter", self.values,
                       {"long_name": "fitted value, in the unit of parameter_unit"}),
             "std": ("parameter", self.std,
                     {"long_name": "standard deviation, in the unit of parameter_unit"}),
             "correlation": (("parameter", "parameter_2"), corr,
                             {"units": "1", "long_name": "correlation of the estimates"}),
             "observed": ("observation", obs.value), "sigma": ("observation", obs.sigma),
             "predicted": ("observation", self.predictions),
             "residual": ("observation", self.residuals,
                          {"units": "1", "long_name": "(predicted - observed) / sigma"}),
             "observable": ("observation", list(obs.observable)),
             "force_pN": ("observation", obs.force_pN,
                          {"units": "pN", "long_name": "tip force of the observation"})},
            coords={"parameter": list(self.names), "parameter_2": list(self.names),
                    "parameter_unit": ("parameter", list(self.units),
                                       {"long_name": "unit of the parameter (Table I)"}),
                    "observation_unit": ("observation", list(obs.units),
                                         {"long_name": "unit of the observable"})},
            attrs=provenance(route=self.route, chi2=self.chi2, dof=self.dof,
                             sigma_scale=self.sigma_scale,
                             identifiable=int(self.identifiable), status=int(self.status),
                             message=self.message, nfev=self.nfev,
                             **{f"group_{k}": v for k, v in self.groups.items()}))


def _starts(problem: CalibrationProblem, n_starts: int, seed: int) -> list[np.ndarray]:
    """The best points of a Sobol' scan of the unit cube, by chi-square (finite ones first)."""
    d = problem.space.dimension
    U = qmc.Sobol(d, scramble=True, seed=seed).random(max(n_starts, 1))
    U = np.clip(U, 1e-6, 1 - 1e-6)
    costs = np.array([problem.chi2(u) for u in U])
    order = np.argsort(costs)
    return [U[i] for i in order[:3] if math.isfinite(costs[i])]


def _covariance(jac: np.ndarray, scale: float) -> tuple[np.ndarray, bool]:
    _, s, vt = np.linalg.svd(jac, full_matrices=False)
    d = jac.shape[1]
    if s.size < d or s[-1] <= 1e-8 * max(s[0], 1e-300):
        return np.full((d, d), np.inf), False
    cov = (vt.T / s**2) @ vt
    return cov * scale**2, True


def fit(problem: CalibrationProblem, *, n_starts: int = 32, seed: int = 0,
        x0: np.ndarray | None = None, diff_step: float | None = None) -> FitResult:
    """Least-squares fit of ``problem`` with parameter uncertainties from the Jacobian.

    Parameters
    ----------
    problem : CalibrationProblem
        Parameters, observations and route.
    n_starts : int
        Points of the Sobol' scan that picks the starting points (the best three are run).
    seed : int
        Seed of the scan.
    x0 : array, optional
        A starting point in physical units instead of the scan.  For a
        :class:`CalibrationProblem` of a route other than :data:`START_ROUTE` the default
        start is the optimum of :data:`START_ROUTE`'s fit (a scan of free-boundary solves is
        costly); the optimum returned is the fitted route's.
    diff_step : float, optional
        Relative step of the finite-difference Jacobian (``scipy.optimize.least_squares``);
        ``None`` leaves scipy's default (machine precision based), right for closed forms;
        a time-dependent model with tolerance ``rtol`` needs about ``sqrt(rtol)``.

    Returns
    -------
    FitResult
        ``status`` is negative, with a message, when no starting point gives finite
        predictions, the optimiser fails, or the data do not determine a parameter
        (:attr:`~neurogel.results.Status.UNDETERMINED`: a singular Jacobian, e.g. a zero
        column, or a standard deviation that is not finite); the message names them.
    """
    space, obs = problem.space, problem.observations
    if x0 is None and isinstance(problem, CalibrationProblem) \
            and problem.route != START_ROUTE:
        meta = fit(CalibrationProblem(space, obs, START_ROUTE), n_starts=n_starts, seed=seed)
        x0 = meta.values if meta.success or meta.status is Status.UNDETERMINED else None
    if x0 is not None:
        x0 = np.asarray(x0, dtype=float)
        u0 = np.array([r.to_unit(np.array([v]))[0] for r, v in zip(space.ranges, x0,
                                                                     strict=True)])
        if not np.all((u0 > 0) & (u0 < 1)):
            raise ParameterError(f"x0 {x0.tolist()} lies outside the bounds {space.to_dict()}")
        starts = [u0] if math.isfinite(problem.chi2(u0)) else []
    else:
        if isinstance(n_starts, bool) or not isinstance(n_starts, int) or n_starts < 1:
            raise ParameterError(f"n_starts must be an integer >= 1, got {n_starts!r}")
        starts = _starts(problem, n_starts, seed)
    d = space.dimension
    if not starts:
        nan = np.full(d, np.nan)
        return FitResult(space.names, tuple(r.unit for r in space.ranges), nan, nan,
                         np.full((d, d), np.nan), nan, math.inf, obs.size - d, math.nan,
                         np.full(obs.size, np.nan), np.full(obs.size, np.nan), False,
                         Status.NO_SOLUTION,
                         "no starting point inside the bounds gives finite predictions", 0,
                         problem.route)
    best, nfev = None, 0
    for u in starts:
        r = least_squares(problem.residuals, u, bounds=(0.0, 1.0), method="trf",
                          x_scale="jac", xtol=1e-12, ftol=1e-12, gtol=1e-12,
                          diff_step=diff_step)
        nfev += r.nfev
        if best is None or r.cost < best.cost:
            best = r
    dof = obs.size - d
    chi2 = 2.0 * float(best.cost)
    scale = 1.0 if obs.has_sigma else math.sqrt(chi2 / dof)
    cov_u, identifiable = _covariance(best.jac, scale)
    D = problem.dx_du(best.x)
    cov = cov_u * np.outer(D, D) if identifiable else cov_u
    x = space.from_unit(best.x[None, :])[0]
    std = np.sqrt(np.diag(cov))
    undetermined = [n for n, s in zip(space.names, std, strict=True) if not math.isfinite(s)]
    if best.status <= 0:
        status, message = Status.MAX_ITERATIONS, MESSAGES[Status.MAX_ITERATIONS]
    elif undetermined:
        status = Status.UNDETERMINED
        message = (f"the data do not determine {undetermined} ("
                   + ("singular Jacobian" if not identifiable else "covariance not finite")
                   + "): their standard deviations are not finite; fit fewer parameters or "
                   "add observations")
    else:
        status, message = Status.SUCCESS, MESSAGES[Status.SUCCESS]
    at_bound = [n for n, u in zip(space.names, best.x, strict=True) if min(u, 1 - u) < 1e-6]
    if at_bound:
        message += (f" Parameter(s) {at_bound} ended on a bound of the fit: the optimum may lie "
                    "outside it and the standard deviations do not apply; widen the bounds.")
    g = dimensionless_columns(space, x[None, :])
    return FitResult(space.names, tuple(r.unit for r in space.ranges), x,
                     std, cov, best.x, chi2, dof, scale,
                     problem.predict_unit(best.x), best.fun, identifiable, status, message, nfev,
                     problem.route, {k: float(v[0]) for k, v in g.items()})


def default_walkers(dimension: int) -> int:
    """Walkers of :func:`posterior` by default: ``max(4 d, 16)`` for ``d`` fitted parameters."""
    return max(4 * dimension, 16)


def posterior(
    problem: CalibrationProblem, best: FitResult, *, n_walkers: int | None = None,
    n_steps: int = 2000, burn: int = 500, seed: int = 0,
) -> xr.Dataset:
    """Posterior sample by MCMC (emcee), started around the least-squares optimum ``best``.

    Returns
    -------
    xarray.Dataset
        ``samples`` (draw, parameter) in physical units after ``burn`` steps of each of the
        ``n_walkers`` walkers; ``mean``, ``std`` and the 2.5/50/97.5 % ``quantile`` per
        parameter; attributes ``acceptance_fraction`` and the autocorrelation times
        ``tau_<name>`` (steps).
    """
    import emcee

    if not best.success or not np.all(np.isfinite(best.unit)):
        raise ParameterError("posterior needs a successful least-squares fit to start from")
    d = problem.space.dimension
    n_walkers = n_walkers or default_walkers(d)
    for name, v in (("n_walkers", n_walkers), ("n_steps", n_steps), ("burn", burn)):
        if isinstance(v, bool) or not isinstance(v, int) or v < 0:
            raise ParameterError(f"{name} must be a non-negative integer, got {v!r}")
    if n_walkers < 2 * d or burn >= n_steps:
        raise ParameterError(f"need n_walkers >= {2 * d} and burn < n_steps, got "
                             f"n_walkers={n_walkers}, burn={burn}, n_steps={n_steps}")
    noise = best.sigma_scale if not problem.observations.has_sigma else 1.0

    def log_prob(u: np.ndarray) -> float:
        if np.any(u <= 0.0) or np.any(u >= 1.0):
            return -math.inf
        return -0.5 * problem.chi2(u) / noise**2

    rng = np.random.default_rng(seed)
    spread = np.where(np.isfinite(np.diag(best.covariance)),
                      np.sqrt(np.abs(np.diag(best.covariance))) / np.abs(problem.dx_du(best.unit)),
                      0.05)
    spread = np.clip(spread, 1e-6, 0.05)
    start = np.clip(best.unit + 0.5 * spread * rng.standard_normal((n_walkers, d)),
                    1e-9, 1 - 1e-9)
    sampler = emcee.EnsembleSampler(n_walkers, d, log_prob)
    sampler.random_state = np.random.RandomState(seed).get_state()
    sampler.run_mcmc(start, n_steps, progress=False)
    U = sampler.get_chain(discard=burn, flat=True)
    X = problem.space.from_unit(U)
    tau = sampler.get_autocorr_time(quiet=True, discard=burn)
    q = np.quantile(X, [0.025, 0.5, 0.975], axis=0)
    attrs = provenance(method="emcee affine-invariant ensemble", route=problem.route,
                       n_walkers=n_walkers,
                       n_steps=n_steps, burn=burn, seed=seed,
                       acceptance_fraction=float(np.mean(sampler.acceptance_fraction)),
                       **{f"tau_{n}": float(t) for n, t in zip(problem.space.names, tau,
                                                               strict=True)})
    return xr.Dataset(
        {"samples": (("draw", "parameter"), X), "mean": ("parameter", X.mean(axis=0)),
         "std": ("parameter", X.std(axis=0, ddof=1)),
         "quantile": (("q", "parameter"), q)},
        coords={"parameter": list(problem.space.names),
                "parameter_unit": ("parameter", [r.unit for r in problem.space.ranges],
                                   {"long_name": "unit of the parameter (Table I)"}),
                "q": ("q", [0.025, 0.5, 0.975], {"units": "1", "long_name": "quantile level"})},
        attrs=attrs)
