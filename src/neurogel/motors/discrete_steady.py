"""Static states of the engine's finite-volume scheme itself, found by Newton's method.

Setting the time derivatives of the model (:func:`.simulate.motor_model`) to zero with
``dl/dt = V = 0`` leaves, for the unknowns ``rho_hat, c_hat, v, l, Q``, the cell balances of
microtubules and motors, the momentum rows, the Stefan condition
``v(l) - (1 - w)(log rho)'(l) = 0`` and the load row ``Q = params.Q``; the rows of ``l``
(``dl/dt = V``) and of the balance integrals drop out.  The Newton matrix is the model's
Jacobian restricted to those rows and columns.  The solution is the long-time limit of
:func:`.simulate.simulate` on the same grid, free of any time-stepping error, which is what
the spatial convergence order is measured on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse.linalg import splu

from ..engine.protocol import BorderedBandModel
from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, Status
from .parameters import MotorParameters
from .simulate import cell_fields, initial_state, motor_model
from .steady import StaticState

__all__ = ["DiscreteStatic", "discrete_static"]


@dataclass(frozen=True)
class DiscreteStatic(SolverResult):
    """Static state of the scheme on ``n_cells`` cells: length, cell fields, status."""

    length: float
    status: Status
    message: str
    rho: np.ndarray
    c: np.ndarray
    sigma: np.ndarray
    iterations: int
    residual: float


def _masks(model: BorderedBandModel) -> tuple[np.ndarray, np.ndarray]:
    """(rows solved, unknowns solved): without ``dl/dt = V`` and the balance integrals."""
    diagnostics = list(model.balance_integrals)
    rows = np.ones(model.size, dtype=bool)
    rows[[model.il, *diagnostics]] = False
    cols = np.ones(model.size, dtype=bool)
    cols[[model.iV, *diagnostics]] = False
    return rows, cols


def discrete_static(params: Dimensionless, motors: MotorParameters, n_cells: int,
                    guess: StaticState, tol: float = 1e-12, max_iter: int = 30
                    ) -> DiscreteStatic:
    """Newton solution of the discrete static equations, started from a continuous state.

    Parameters
    ----------
    params, motors : Dimensionless, MotorParameters
        Model groups.
    n_cells : int
        Grid size.
    guess : StaticState
        A static state of :func:`.steady.static_state` (interpolated onto the cells).
    tol : float
        Convergence on the max-norm of the Newton update relative to the unknowns.

    Examples
    --------
    >>> from neurogel.motors.steady import static_state
    >>> p, m = Dimensionless(eps=0.1, Q=0.04), MotorParameters(D=1.0, tau_c=1.0)
    >>> st = static_state(p, m)
    >>> ds = discrete_static(p, m, 40, st)
    >>> ds.success, abs(ds.length / st.length - 1) < 1e-3
    (True, True)
    """
    if isinstance(n_cells, bool) or int(n_cells) != n_cells or n_cells < 4:
        raise ValueError(f"parameter 'n_cells' given {n_cells!r}; allowed values are "
                         "integers >= 4")
    if not guess.success:
        raise ValueError("parameter 'guess' must be a successful StaticState")
    model = motor_model(params, motors, int(n_cells))
    s = guess.x / guess.length
    y = model.mesh.centers
    z = initial_state(model, np.interp(y, s, guess.rho), np.interp(y, s, guess.c),
                      guess.length)
    vf = np.interp(model.mesh.faces[1:], s, guess.v)
    z[model.per_cell - 1:model.band_size:model.per_cell] = vf
    rows, cols = _masks(model)
    nan = np.full(1, math.nan)
    for it in range(1, max_iter + 1):
        reason = model.admissible(z)
        if reason:
            msg = f"{MESSAGES[Status.CONVERGENCE_FAILURE]} (Newton left the domain: {reason})"
            return DiscreteStatic(math.nan, Status.CONVERGENCE_FAILURE, msg, nan, nan, nan,
                                  it, math.nan)
        f = model.rhs(z)
        J = model.jacobian(z, f).tocsr()[rows][:, cols].tocsc()
        try:
            dz = splu(J).solve(-f[rows])
        except RuntimeError as exc:
            msg = f"{MESSAGES[Status.CONVERGENCE_FAILURE]} ({exc})"
            return DiscreteStatic(math.nan, Status.CONVERGENCE_FAILURE, msg, nan, nan, nan,
                                  it, math.nan)
        z[cols] += dz
        if np.max(np.abs(dz) / np.maximum(np.abs(z[cols]), 1.0)) < tol:
            fields = cell_fields(model, z)
            res = float(np.max(np.abs(model.rhs(z)[rows])))
            return DiscreteStatic(fields["length"], Status.SUCCESS, MESSAGES[Status.SUCCESS],
                                  fields["rho"], fields["c"], fields["sigma"], it, res)
    msg = f"{MESSAGES[Status.MAX_ITERATIONS]} ({max_iter} Newton iterations)"
    return DiscreteStatic(math.nan, Status.MAX_ITERATIONS, msg, nan, nan, nan, max_iter,
                          math.nan)
