"""The time-dependent axoplasm problem: a complete, immutable description of one run.

An :class:`AxoplasmProblem` holds the dimensionless groups, the initial length and density
and the time budget of the Cauchy problem of Eqs. Model_final_sim_nd,
Model_final_BC_sim_nd and Stefan_condition_nd; :class:`SolverOptions` holds the numerical
settings.  Both are frozen and validated on construction, so a run is fully described by
``(problem, options)`` and sweeps build new problems with :meth:`AxoplasmProblem.replace`.

The tip load is ``params.Q`` unless a :class:`TipCoupling` is given, in which case the load
``Q(t)`` is an extra unknown fixed at every instant by ``coupling.residual(Q, V, l) = 0``
with ``V = dl/dt``.  This is how the neurite is coupled to its growth cone: the growth cone
moves at ``V_gc(Q)`` (Sec. III), so ``residual = V_gc(Q) - V`` (see
:meth:`TipCoupling.growth_cone`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from ..analytic import growth_cone
from ..engine.options import METHODS, StepOptions
from ..parameters import Dimensionless, ParameterError, check_finite

if TYPE_CHECKING:
    from ..physical import PhysicalParameters

__all__ = ["AxoplasmProblem", "SolverOptions", "TipCoupling", "METHODS"]


DensityInit = Callable[[NDArray[np.float64]], NDArray[np.float64]]


@dataclass(frozen=True)
class TipCoupling:
    """An algebraic condition ``residual(Q, V, l) = 0`` that sets the tip load ``Q``.

    Parameters
    ----------
    residual : callable
        ``residual(Q, V, l) -> float``; smooth in ``Q`` and ``V``, with a non-zero derivative
        in ``Q`` along the run (the solver differentiates it numerically).
    name : str
        Label stored in the results.
    affine : tuple of 4 floats or None
        ``(c0, cQ, cV, cl)`` when ``residual = c0 + cQ Q + cV V + cl l`` (then the compiled
        stepper can run the coupled problem); build such a coupling with :meth:`affine_law`.

    Examples
    --------
    >>> c = TipCoupling.growth_cone(Dimensionless(a=0.1, vp=0.14))
    >>> c.residual(0.0, 0.07, 10.0)
    0.0
    """

    residual: Callable[[float, float, float], float]
    name: str = "custom"
    affine: tuple[float, float, float, float] | None = None

    @classmethod
    def affine_law(cls, c0: float, cQ: float, cV: float, cl: float,
                   name: str = "affine") -> TipCoupling:
        """The coupling ``c0 + cQ Q + cV V + cl l = 0`` (``cQ != 0``).

        Examples
        --------
        >>> TipCoupling.affine_law(1.0, -2.0, 0.0, 0.0).residual(0.5, 0.0, 1.0)
        0.0
        """
        coefficients = tuple(check_finite(k, v) for k, v in
                             (("c0", c0), ("cQ", cQ), ("cV", cV), ("cl", cl)))
        if coefficients[1] == 0.0:
            raise ParameterError("'cQ' must be non-zero: the law has to set the load Q")

        def residual(Q: float, V: float, length: float) -> float:
            return c0 + cQ * Q + cV * V + cl * length

        return cls(residual, name=name, affine=coefficients)  # type: ignore[arg-type]

    @classmethod
    def growth_cone(cls, params: Dimensionless) -> TipCoupling:
        """Coupling ``V_gc(Q) = dl/dt`` to the growth cone of Sec. III (Eq. velocity_cone):
        ``V_gc(Q) - V = vp/2 - Q / (2 sqrt(a) tanh(L/(2 l_c))) - V``, affine in ``Q, V``
        (:func:`neurogel.analytic.growth_cone.affine_coefficients`)."""
        c0, cQ, cV = growth_cone.affine_coefficients(params)
        return cls.affine_law(c0, cQ, cV, 0.0, name="growth_cone")


@dataclass(frozen=True)
class SolverOptions(StepOptions):
    """Numerical settings of :func:`neurogel.axoplasm.simulate`: the engine's
    :class:`~neurogel.engine.options.StepOptions` (``rtol``, ``atol``, ``regrid_factor``,
    ``uniform``, ``max_steps``, ``h0``, ``fixed_step``, ``method``, ``compiled``; the
    axoplasm's tip load must be fixed or affine for the compiled stepper) and the
    axoplasm's own.

    Parameters
    ----------
    n_cells : int
        Number of finite volumes, >= 8.
    static_tol, motile_tol : float
        Relative tolerances of the state decisions (see :mod:`neurogel.axoplasm.events`);
        defaults 1e-6 on the static length and 1e-3 on the motile velocity: a motile state
        is decided only when the error of its velocity extrapolated in time is below
        ``motile_tol / 2`` times the velocity (``SimulationResult.error`` adds the
        estimated spatial error).
    monitor_interval : float or None
        Time between state checks; ``None`` picks ``min(0.25/eps, t_end/40)``.
    collapse_length : float or None
        Collapse is reported when ``l`` falls below it; ``None`` picks
        ``1e-3 min(l0, sqrt(w/a))``.
    decide : bool
        Stop as soon as a state is decided (otherwise run to ``t_end``).
    polish : bool
        Decide a static state as soon as the run is in the linear neighbourhood of a stable
        steady state, by polishing its state to that steady state
        (:mod:`neurogel.axoplasm.polish`), and a motile state as soon as the trend of ``V``
        points at the travelling wave of the scheme (:mod:`neurogel.axoplasm.wave_polish`);
        ``False`` waits until the transient has decayed below ``static_tol`` or
        ``motile_tol`` (to watch the relaxation itself).
    """

    n_cells: int = 200
    static_tol: float = 1e-6
    motile_tol: float = 1e-3
    monitor_interval: float | None = None
    collapse_length: float | None = None
    decide: bool = True
    polish: bool = True

    def __post_init__(self) -> None:
        if isinstance(self.n_cells, bool) or not isinstance(self.n_cells, int | np.integer):
            raise ParameterError(f"option 'n_cells' must be an integer >= 8, got {self.n_cells!r}")
        if self.n_cells < 8:
            raise ParameterError(f"option 'n_cells' must be >= 8, got {self.n_cells!r}")
        super().__post_init__()
        for name in ("static_tol", "motile_tol"):
            value = check_finite(name, getattr(self, name))
            if not 0.0 < value < 0.1:
                raise ParameterError(
                    f"option {name!r} given an invalid value: {value!r}; allowed range is (0, 0.1)")
        for name in ("monitor_interval", "collapse_length"):
            value = getattr(self, name)
            if value is not None and not check_finite(name, value) > 0.0:
                raise ParameterError(f"option {name!r} must be positive or None, got {value!r}")

    def to_dict(self) -> dict[str, Any]:
        """Plain mapping (``None`` kept as the string ``"auto"``) for result attributes."""
        return {k: ("auto" if v is None else v) for k, v in self.__dict__.items()}


@dataclass(frozen=True)
class AxoplasmProblem:
    """The Cauchy problem of Eqs. Model_final_sim_nd-Stefan_condition_nd.

    Parameters
    ----------
    params : Dimensionless
        The groups ``w, a, eps, Q, Qc, Qmu``; ``Q`` is the tip load unless ``coupling``.
    l0 : float
        Initial length, > 0.
    t_end : float
        Time budget (dimensionless time ``eta/E``), > 0.
    rho0 : callable, array or None
        Initial density ``rho(x, 0)``: a function of ``x`` in [0, l0], or an array of cell
        averages on a uniform grid of [0, l0]; ``None`` means ``rho = 1``.  It must be
        positive and finite.
    coupling : TipCoupling or None
        Condition setting the tip load at each instant (module docstring).
    physical : PhysicalParameters or None
        Origin of ``params`` when built from physical values; results then carry physical
        units too.

    Examples
    --------
    >>> prob = AxoplasmProblem(Dimensionless(Q=0.05), l0=10.0, t_end=100.0)
    >>> prob.replace(l0=20.0).l0
    20.0
    >>> AxoplasmProblem(Dimensionless(), l0=-1.0, t_end=1.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    neurogel.parameters.ParameterError: problem 'l0' given an invalid value: -1.0; allowed ...
    """

    params: Dimensionless
    l0: float
    t_end: float
    rho0: DensityInit | NDArray[np.float64] | None = field(default=None, compare=False)
    coupling: TipCoupling | None = None
    physical: PhysicalParameters | None = field(default=None, compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.params, Dimensionless):
            raise ParameterError(
                f"problem 'params' must be a Dimensionless instance, got {type(self.params)!r}")
        for name in ("l0", "t_end"):
            value = check_finite(name, getattr(self, name))
            if not value > 0.0:
                raise ParameterError(f"problem {name!r} given an invalid value: "
                                     f"{getattr(self, name)!r}; allowed range is (0, inf)")
            object.__setattr__(self, name, value)
        if self.rho0 is not None and not callable(self.rho0):
            arr = np.asarray(self.rho0, dtype=float)
            if arr.ndim != 1 or arr.size < 2:
                raise ParameterError("problem 'rho0' must be a callable or a 1-d array of "
                                     f"at least 2 cell averages, got shape {arr.shape}")
            _check_density(arr)
            object.__setattr__(self, "rho0", arr)
        if self.coupling is not None and not isinstance(self.coupling, TipCoupling):
            raise ParameterError("problem 'coupling' must be a TipCoupling or None")

    def replace(self, **changes: Any) -> AxoplasmProblem:
        """Copy with some fields changed (validated again)."""
        return replace(self, **changes)

    @classmethod
    def from_physical(cls, physical: PhysicalParameters, l0: float, t_end: float,
                      **kw: Any) -> AxoplasmProblem:
        """Build from Table I values; ``l0`` and ``t_end`` are dimensionless."""
        return cls(physical.to_dimensionless(), l0, t_end, physical=physical, **kw)

    @property
    def rest_load(self) -> float:
        """Tip load when the tip is at rest (``V = 0``): ``Q`` for a fixed load, the root of
        an affine coupling independent of ``l`` (``Q_gc`` for the growth cone), else ``nan``.

        Examples
        --------
        >>> p = Dimensionless()
        >>> cone = AxoplasmProblem(p, 1.0, 1.0, coupling=TipCoupling.growth_cone(p))
        >>> round(cone.rest_load - p.Q_gc, 12), AxoplasmProblem(p, 1.0, 1.0).rest_load == p.Q
        (0.0, True)
        """
        if self.coupling is None:
            return float(self.params.Q)
        if self.coupling.affine is not None and self.coupling.affine[3] == 0.0:
            c0, cQ, _, _ = self.coupling.affine
            return -c0 / cQ
        return math.nan

    def initial_density(self, x: NDArray[np.float64]) -> NDArray[np.float64]:
        """Initial density at the points ``x`` of [0, l0] (validated positive and finite)."""
        if self.rho0 is None:
            out = np.ones_like(x)
        elif callable(self.rho0):
            out = np.asarray(self.rho0(x), dtype=float) * np.ones_like(x)
        else:
            arr = np.asarray(self.rho0)
            centers = (np.arange(arr.size) + 0.5) / arr.size * self.l0
            out = np.interp(x, centers, arr)
        _check_density(out)
        return out


def _check_density(values: NDArray[np.float64]) -> None:
    if not np.all(np.isfinite(values)) or np.any(values <= 0.0):
        raise ParameterError("problem 'rho0' must be positive and finite everywhere; "
                             f"allowed range is (0, inf), got min {np.min(values)!r}")


def default_collapse_length(problem: AxoplasmProblem) -> float:
    """``1e-3 min(l0, sqrt(w/a))``: well below any resolved static length."""
    return 1e-3 * min(problem.l0, problem.params.velocity_layer_width)


def tip_layer(params: Dimensionless) -> float:
    """The narrower of the two tip layers, the scale the graded mesh resolves."""
    return min(params.velocity_layer_width, params.density_layer_width)

