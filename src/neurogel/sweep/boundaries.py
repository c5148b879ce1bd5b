"""Phase boundaries of the (Q, eps) diagram computed directly, and checked against a grid.

The axoplasm is collapsed for ``Q <= Q_mu``, static for ``Q_mu < Q < Q_s(eps)`` and motile
for ``Q >= Q_s(eps)`` (Fig. 5(a)).  ``Q_mu`` is the parameter ``Qmu``; ``Q_s`` depends on
``(w, a, eps, Qc, Qmu)`` only, so one threshold solve per ``eps`` gives the whole boundary,
far cheaper than classifying every cell.  Consecutive ``eps`` are solved in order, each solve
starting from its neighbour's root (the ``guess`` of every route's threshold evaluator,
:mod:`neurogel.routes`; continuation).

:func:`grid_boundary` reads the same boundary off a classified grid (the interval between the
last non-motile and the first motile load of each column), and :func:`fit_exponent` fits the
meta-model exponent ``m`` of ``eta_eff = (1 + eps)^(-m)`` (Eq. expan_phase, paper: m ~ 1/5)
to a computed ``Q_s(eps)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike
from scipy import optimize

from ..analytic import metamodel
from ..parameters import Dimensionless
from ..results import SolverResult, Status, classify, provenance
from ..routes import DEFAULT_ROUTE, get_route

__all__ = ["ExponentFit", "fit_exponent", "grid_boundary", "inconsistent_cells",
           "stalling_boundary"]


def stalling_boundary(base: Dimensionless, eps: ArrayLike, method: str = DEFAULT_ROUTE,
                      continued: bool = True) -> Any:
    """``Q_s(eps)`` and ``Q_mu`` at fixed ``(w, a, Qc, Qmu)``, one threshold solve per eps.

    Parameters
    ----------
    base : Dimensionless
        The fixed groups (``Q`` and ``eps`` are ignored).
    eps : array_like
        Positive viscosity ratios, traversed in increasing order for continuation.
    method : str
        Route whose threshold is used (:func:`neurogel.routes.route_names`, ``"threshold"``).
    continued : bool
        Start each solve from the root at the eps before it; ``False`` solves each eps from
        the route's own first guess, as a sweep solves the threshold of each of its rows.

    Returns
    -------
    xarray.Dataset
        ``Q_s``, ``status`` and ``message`` over ``eps``; ``Q_mu`` as a scalar variable.

    Examples
    --------
    >>> b = stalling_boundary(Dimensionless(), [1e-3, 1.0], method="metamodel")
    >>> bool((b.Q_s > b.Q_mu).all())
    True
    """
    import xarray as xr

    eps = np.asarray(eps, dtype=float)
    if eps.ndim != 1 or eps.size == 0 or not np.all(np.isfinite(eps)) or np.any(eps <= 0):
        raise ValueError(f"eps must be a non-empty 1-D array of positive values, got {eps!r}")
    order = np.argsort(eps)
    Q_s = np.full(eps.size, np.nan)
    status = np.zeros(eps.size, dtype=np.int8)
    message = np.empty(eps.size, dtype=object)
    threshold = get_route(method, "threshold").threshold
    guess: float | None = None
    for k in order:
        th = threshold(base.replace(eps=float(eps[k])), guess=guess)
        Q_s[k], status[k], message[k] = th.Q_s, int(th.status), th.message
        if th.status.success and continued:
            guess = th.Q_s
    return xr.Dataset(
        {"Q_s": ("eps", Q_s), "status": ("eps", status), "message": ("eps", message.astype(str)),
         "Q_mu": ((), base.Qmu)},
        coords={"eps": eps},
        attrs=provenance(method=method, **{k: v for k, v in base.to_dict().items()
                                           if k in ("w", "a", "Qc", "Qmu")}),
    )


def grid_boundary(ds: Any, dim: str = "Q") -> Any:
    """The stall load bracketed by a classified grid, for every column along ``dim``.

    Returns ``Q_s_lower`` (largest collapse/static load), ``Q_s_upper`` (smallest motile
    load; NaN when the column has no motile point) and ``n_failed`` per column.
    """
    import xarray as xr

    state = ds["state"].astype(object)
    q = ds[dim]
    motile = state == "motile"
    below = (state == "static") | (state == "collapse")
    lower = q.where(below).max(dim)
    upper = q.where(motile).min(dim)
    n_failed = (state == "failed").sum(dim)
    return xr.Dataset({"Q_s_lower": lower, "Q_s_upper": upper, "n_failed": n_failed})


def inconsistent_cells(ds: Any, dim: str = "Q") -> int:
    """Number of decided cells whose state contradicts their own ``Q_mu`` and ``Q_s``.

    A cell should have the state of the rule :func:`neurogel.results.classify` at its own
    loads (collapse for ``Q <= Q_mu``, static for ``Q_mu < Q < Q_s``, motile for
    ``Q >= Q_s``); failed and undecided cells are not counted.
    """
    import xarray as xr

    state = ds["state"].astype(object)
    rule = np.vectorize(lambda q_mu, q_s, q: classify(q_mu, q_s, q).value, otypes=[object])
    with np.errstate(invalid="ignore"):  # a failed cell's NaN loads; it is not counted
        expected = xr.apply_ufunc(rule, ds["Q_mu"], ds["Q_s"], ds[dim])
    decided = (state == "collapse") | (state == "static") | (state == "motile")
    return int((decided & (state != expected)).sum())


@dataclass(frozen=True)
class ExponentFit(SolverResult):
    """Least-squares meta-model exponent ``m`` and its root-mean-square residual in ``Q``."""

    m: float
    rms: float
    n_points: int
    status: Status
    message: str


def fit_exponent(base: Dimensionless, eps: ArrayLike, Q_s: ArrayLike,
                 n: float = metamodel.PAPER_N, bounds: tuple[float, float] = (0.0, 2.0),
                 ) -> ExponentFit:
    """Fit ``m`` of the meta-model threshold (Eqs. contra_phase, expan_phase) to ``Q_s(eps)``.

    Minimises ``sum (Q_s^meta(eps; n, m) - Q_s)^2`` over ``m`` in ``bounds`` with ``n``
    fixed (n = 2 recovers Qs0 as eps -> 0).  Non-finite ``Q_s`` are skipped.

    Examples
    --------
    >>> p = Dimensionless(Qmu=0.0)
    >>> e = np.logspace(-3, 1, 9)
    >>> Q = [metamodel.threshold(p.replace(eps=x), m=0.3) for x in e]
    >>> round(fit_exponent(p, e, Q).m, 6)
    0.3
    """
    eps = np.asarray(eps, dtype=float)
    Q_s = np.asarray(Q_s, dtype=float)
    if eps.shape != Q_s.shape:
        raise ValueError(f"eps and Q_s must have the same shape, got {eps.shape} and {Q_s.shape}")
    ok = np.isfinite(Q_s) & np.isfinite(eps) & (eps > 0)
    if ok.sum() < 2:
        return ExponentFit(math.nan, math.nan, int(ok.sum()), Status.NO_SOLUTION,
                           "fewer than two finite Q_s values to fit")
    e, target = eps[ok], Q_s[ok]

    def cost(m: float) -> float:
        model = np.array([metamodel.threshold(base.replace(eps=float(x)), n=n, m=m) for x in e])
        return float(np.sum((model - target) ** 2))

    res = optimize.minimize_scalar(cost, bounds=bounds, method="bounded",
                                   options={"xatol": 1e-10})
    status = Status.SUCCESS if res.success else Status.CONVERGENCE_FAILURE
    return ExponentFit(float(res.x), math.sqrt(cost(float(res.x)) / e.size), int(e.size),
                       status, str(res.message))
