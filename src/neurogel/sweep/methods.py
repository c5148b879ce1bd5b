"""The routes a sweep can run: those of :mod:`neurogel.routes` with a point evaluator.

A sweep calls a route's ``threshold(p)``, the stalling load ``Q_s``, which depends on every
group except ``Q`` (and the growth-cone groups), once per distinct ``(w, a, eps, Qc, Qmu)``
in a block, and passes it to ``point(p, threshold)`` at every point of that row, which is what
makes a large (Q, eps) sweep of the full model affordable.  The routes, their evaluators and
their results (:class:`~neurogel.routes.Threshold`, :class:`~neurogel.routes.PointResult`)
live in :mod:`neurogel.routes`; this module only selects the ones a sweep can use.
"""

from __future__ import annotations

from ..parameters import Dimensionless
from ..routes import ROUTES, PointResult, Route, Threshold, get_route

__all__ = ["METHODS", "PointResult", "Threshold", "get_method", "threshold_key"]

#: The routes with a point evaluator, by name.
METHODS: dict[str, Route] = {name: r for name, r in ROUTES.items() if r.offers("point")}


def threshold_key(p: Dimensionless) -> tuple[float, ...]:
    """The groups that ``Q_s`` depends on: ``(w, a, eps, Qc, Qmu)``."""
    return (p.w, p.a, p.eps, p.Qc, p.Qmu)


def get_method(name: str) -> Route:
    """The route called ``name`` if it offers a point evaluator.

    Raises
    ------
    ParameterError
        For an unknown name or a route without points, listing the valid ones.

    Examples
    --------
    >>> get_method("eps0").name
    'eps0'
    """
    return get_route(name, "point")
