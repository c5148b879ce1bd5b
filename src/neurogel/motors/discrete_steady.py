"""Static states of the finite-volume scheme itself, found by Newton's method.

Setting the time derivatives of :class:`.dae.DAEForm` to zero with ``dl/dt = lam = 0`` leaves
``3N + 1`` equations (cell balances of microtubules and motors, cell stresses, and the Stefan
condition ``v(l) - (1 - w)(log rho)'(l) = 0``) for the ``3N + 1`` unknowns ``U, C, sigma, l``.
Their solution is the long-time limit of :func:`.simulate.simulate` on the same grid, free of
any time-stepping error, which is what the spatial convergence order is measured on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.sparse.linalg import splu

from ..parameters import Dimensionless
from ..results import MESSAGES, SolverResult, Status
from .dae import DAEForm
from .discretisation import DensityOutOfRange, Discretisation
from .parameters import MotorParameters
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
    dae = DAEForm(Discretisation(params, motors, int(n_cells)))
    y = dae.disc.centres
    s = guess.x / guess.length
    rho = np.interp(y, s, guess.rho)
    c = np.interp(y, s, guess.c)
    z = dae.from_state(dae.disc.pack(rho, c, guess.length))
    z[-1] = 0.0
    keep = np.ones(z.size, dtype=bool)
    keep[-1] = False          # lam = 0 is imposed, not solved for
    rows = np.ones(z.size, dtype=bool)
    rows[-2] = False          # dl/dt = lam is then trivially satisfied
    nan = np.full(1, math.nan)
    for it in range(1, max_iter + 1):
        try:
            r = dae.residual(z)
            J = dae.jacobian(z, r)[rows][:, keep].tocsc()
            dz = splu(J).solve(-r[rows])
        except (DensityOutOfRange, RuntimeError) as exc:
            msg = f"{MESSAGES[Status.CONVERGENCE_FAILURE]} ({exc})"
            return DiscreteStatic(math.nan, Status.CONVERGENCE_FAILURE, msg, nan, nan, nan,
                                  it, math.nan)
        z[keep] += dz
        if np.max(np.abs(dz) / np.maximum(np.abs(z[keep]), 1.0)) < tol:
            rho_f, c_f, sig, length, _ = dae._split(z)
            res = float(np.max(np.abs(dae.residual(z)[rows])))
            return DiscreteStatic(float(length), Status.SUCCESS, MESSAGES[Status.SUCCESS],
                                  rho_f, c_f, sig, it, res)
    msg = f"{MESSAGES[Status.MAX_ITERATIONS]} ({max_iter} Newton iterations)"
    return DiscreteStatic(math.nan, Status.MAX_ITERATIONS, msg, nan, nan, nan, max_iter,
                          math.nan)
