"""The time-dependent problem of the three-field model: complete, frozen and validated."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..engine.options import METHODS, check_step_options
from ..parameters import Dimensionless, ParameterError, check_finite
from .parameters import MotorParameters

__all__ = ["MotorProblem", "Profile"]

#: An initial profile: a function of the physical position ``x`` in ``[0, l0]``.
Profile = Callable[[NDArray[np.float64]], NDArray[np.float64]]


def _one(x: NDArray[np.float64]) -> NDArray[np.float64]:
    return np.ones_like(x)


@dataclass(frozen=True)
class MotorProblem:
    """Cauchy problem of Eqs. Model_final, Model_final_BC and Stefan_condition (scaled).

    Parameters
    ----------
    params : Dimensionless
        The groups w, a, eps, Q, Qc, Qmu of Eq. non_dim.
    motors : MotorParameters
        The motor groups D, tau_c, c_tip.
    l0 : float
        Initial length, > 0.
    t_end : float
        Final time, > 0.
    n_cells : int
        Number of finite volumes on ``y in [0, 1]``, >= 4.
    uniform : bool
        Uniform cells (default); ``False`` grades them towards the tip like the axoplasm's
        meshes (:func:`neurogel.axoplasm.grid.graded_mesh`) and rebuilds the mesh when ``l``
        has changed by ``regrid_factor``.
    regrid_factor : float
        Length ratio that triggers a regrid of a graded mesh, > 1 (``inf``: never).
    rho0, c0 : callable
        Initial microtubule density and motor concentration as functions of ``x``; they
        must be positive (density) and non-negative (motors) on ``[0, l0]``.
    t_eval : tuple of float, optional
        Output times in ``[0, t_end]`` (default: 51 equally spaced).
    rtol, atol, fixed_step, max_steps : float, float, float or None, int
        The engine's settings of the same names
        (:class:`neurogel.engine.options.StepOptions`, which checks them), with this model's
        defaults.
    collapse_length, l_max : float
        Lengths at which the run stops with a collapse or motile event (``collapse_length``
        as in :class:`neurogel.axoplasm.problem.SolverOptions`).
    static_tol : float
        The run stops as static when ``|dl/dt|`` and ``|d rho/dt|``, ``|dc/dt|`` are below it
        (0, the default: never).

    Examples
    --------
    >>> pb = MotorProblem(Dimensionless(Q=0.05), MotorParameters(), l0=1.0, t_end=10.0)
    >>> pb.replace(n_cells=40).n_cells
    40
    >>> MotorProblem(Dimensionless(), MotorParameters(), l0=-1.0, t_end=1.0)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    neurogel.parameters.ParameterError: parameter 'l0' given an invalid value: -1.0; ...
    """

    params: Dimensionless
    motors: MotorParameters
    l0: float
    t_end: float
    n_cells: int = 100
    uniform: bool = True
    regrid_factor: float = 1.1
    rho0: Profile = field(default=_one, compare=False)
    c0: Profile = field(default=_one, compare=False)
    t_eval: tuple[float, ...] | None = None
    rtol: float = 1e-6
    atol: float = 1e-9
    fixed_step: float | None = None
    collapse_length: float = 1e-3
    l_max: float = math.inf
    static_tol: float = 0.0
    max_steps: int = 100_000

    def __post_init__(self) -> None:
        if not isinstance(self.params, Dimensionless):
            raise ParameterError("parameter 'params' must be a Dimensionless instance")
        if not isinstance(self.motors, MotorParameters):
            raise ParameterError("parameter 'motors' must be a MotorParameters instance")
        for name in ("l0", "t_end"):
            self._positive(name)
        if isinstance(self.n_cells, bool) or int(self.n_cells) != self.n_cells \
                or self.n_cells < 4:
            raise ParameterError(f"parameter 'n_cells' given an invalid value: "
                                 f"{self.n_cells!r}; allowed values are integers >= 4")
        check_step_options(rtol=self.rtol, atol=self.atol, regrid_factor=self.regrid_factor,
                           max_steps=self.max_steps, h0=None, fixed_step=self.fixed_step,
                           method=METHODS[0])
        if not 0.0 <= check_finite("collapse_length", self.collapse_length) < self.l0:
            raise ParameterError(f"parameter 'collapse_length' given an invalid value: "
                                 f"{self.collapse_length!r}; allowed range is "
                                 f"[0, l0 = {self.l0:g})")
        if not self.l_max > self.l0:
            raise ParameterError(f"parameter 'l_max' given an invalid value: {self.l_max!r}; "
                                 f"allowed range is (l0 = {self.l0:g}, inf]")
        if check_finite("static_tol", self.static_tol) < 0.0:
            raise ParameterError(f"parameter 'static_tol' given an invalid value: "
                                 f"{self.static_tol!r}; allowed range is [0, inf)")
        if self.t_eval is not None:
            te = tuple(float(t) for t in self.t_eval)
            if not te or any(not 0.0 <= t <= self.t_end for t in te) or \
                    any(b <= a for a, b in zip(te, te[1:], strict=False)):
                raise ParameterError("parameter 't_eval' must be increasing times in "
                                     f"[0, t_end = {self.t_end:g}]")
            object.__setattr__(self, "t_eval", te)
        rho, c = self.initial_profiles()
        if not np.all(np.isfinite(rho)) or np.any(rho <= 0.0):
            raise ParameterError("parameter 'rho0' must be positive and finite on [0, l0]")
        if not np.all(np.isfinite(c)) or np.any(c < 0.0):
            raise ParameterError("parameter 'c0' must be non-negative and finite on [0, l0]")

    def _positive(self, name: str) -> None:
        value = check_finite(name, getattr(self, name))
        if not value > 0.0:
            raise ParameterError(f"parameter {name!r} given an invalid value: "
                                 f"{getattr(self, name)!r}; allowed range is (0, inf)")

    def initial_profiles(self, centers: NDArray[np.float64] | None = None
                         ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Initial values of ``rho`` and ``c`` at the cell centres ``centers`` in ``y``
        (uniform cells by default; ``c = 1`` when motors are homogeneous)."""
        y = (np.arange(self.n_cells) + 0.5) / self.n_cells if centers is None else centers
        x = np.asarray(y, dtype=float) * self.l0
        rho = np.broadcast_to(np.asarray(self.rho0(x), float), x.shape).copy()
        c = (np.ones_like(x) if self.motors.homogeneous else
             np.broadcast_to(np.asarray(self.c0(x), float), x.shape).copy())
        return rho, c

    @property
    def output_times(self) -> NDArray[np.float64]:
        """The times at which the solution is stored."""
        if self.t_eval is None:
            return np.linspace(0.0, self.t_end, 51)
        return np.asarray(self.t_eval)

    def replace(self, **changes: Any) -> MotorProblem:
        """Copy with some fields changed (validated again)."""
        return replace(self, **changes)
