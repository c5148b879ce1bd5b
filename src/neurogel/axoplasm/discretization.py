"""Finite-volume semi-discretisation of Eqs. eq:evol:matter and eq:evol:momentum (Appendix B).

Unknowns, interleaved so that the Jacobian is banded with a border, ``z`` of size ``2N + 4``:

    z[0:2N:2] = rho_hat_i   cell averages of rho_hat = l rho              (differential)
    z[1:2N:2] = v_k         cortical velocity at faces k = 1..N (v_0 = 0)  (algebraic)
    z[2N]     = l           length                                         (differential)
    z[2N + 1] = V           tip velocity dl/dt, Eq. eq:BC:evol:1:sigma     (algebraic)
    z[2N + 2] = S           integral of the source, int eps (l - int rho_hat) dt (differential)
    z[2N + 3] = Q           tip load (fixed, or set by a TipCoupling)      (algebraic)

and the system is ``M z' = f(z)`` with ``M = diag(1 on differential rows, 0 elsewhere)``.

Matter (Eq. eq:evol:matter), cell ``i`` of width ``h_i``:
``rho_hat_i' = -(G_{i+1/2} - G_{i-1/2}) / h_i + eps (l - rho_hat_i)`` with the y-flux
``G = [rho_hat (v - y V) - ((1 - w)/l) d_y rho_hat] / l`` evaluated by the Scharfetter-Gummel
(exponentially fitted) formula, second order and positivity preserving at any cell Peclet
number.  ``G = 0`` at ``y = 0`` (symmetry) and at ``y = 1``: the Stefan condition is exactly
the no-flux condition in the moving frame, so ``d/dt sum h_i rho_hat_i = eps (l - sum h_i
rho_hat_i)`` holds to round-off and ``sum h_i rho_hat_i - S`` is a linear invariant.

Momentum (Eq. eq:evol:momentum), integrated over the dual cell of face ``k`` (between cell
centres; half a cell at the tip, where ``v' = Q - Qc``):
``w [v'(c_{k+1}) - v'(c_k)] - a int v dx = (1 - w)[log rho(c_{k+1}) - log rho(c_k)]``,
i.e. the balance ``sigma' = a v`` of the total stress.  ``rho`` at the tip is
``exp(Qmu - Q)`` (Eq. eq:BC:evol:1:v).

Stefan (Eq. eq:BC:evol:1:sigma): ``V = v(1) - (1 - w) d_y rho_hat / (l rho_hat)`` at ``y = 1``,
the derivative taken from the quadratic whose averages over the last two cells are theirs
and whose tip value is ``l exp(Qmu - Q)`` (second order).

:meth:`Discretization.rhs_reference` is the readable numpy reference of the compiled
:meth:`Discretization.rhs` (:mod:`neurogel.axoplasm.kernels`); the Jacobian
is obtained by column-coloured finite differences (5 colours for the band, one column each
for ``l``, ``V`` and ``Q``) plus the exact, linear row of ``S``: the Python stepper's, and
the independent check of the exact Jacobian the compiled step loop uses
(:func:`neurogel.axoplasm.kernels.rhs_jacobian_kernel`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..engine.protocol import BorderedBandModel, CompiledKernels
from ..parameters import Dimensionless
from . import kernels
from .grid import Mesh, remap
from .kernels import positive_finite, rhs_kernel
from .problem import TipCoupling

__all__ = ["Discretization", "TipBorder", "bernoulli", "affine_load_row"]

Array = NDArray[np.float64]


def bernoulli(z: Array) -> Array:
    """``B(z) = z / (exp(z) - 1)`` without overflow or cancellation (``B(0) = 1``).

    Examples
    --------
    >>> bernoulli(np.array([0.0, -800.0])).tolist()
    [1.0, 800.0]
    """
    az = np.minimum(np.abs(z), 600.0)
    small = az < 1e-5
    safe = np.where(small, 1.0, az)
    b = np.where(small, 1.0 - 0.5 * az + az * az / 12.0, safe / np.expm1(safe))
    return np.where(z >= 0.0, b, b + np.abs(z))


class TipBorder(BorderedBandModel):
    """A model with the axoplasm's tip border: after the ``per_cell N`` band unknowns (the
    last one the tip velocity ``v_N``), the length ``l``, the tip velocity ``V = dl/dt``, the
    integral ``S`` of the microtubule source and the tip load ``Q`` (indices ``il, iV, iS,
    iQ``), then any further balance integrals.  The axoplasm and the three-field model
    share it (and the compiled kernels of its rows, :mod:`neurogel.axoplasm.kernels`)."""

    fd_border_columns: tuple[str, ...] = ("il", "iV", "iQ")
    full_columns: tuple[str, ...] = ("il", "iV")
    #: The condition that sets the tip load (``None``: the fixed load ``p.Q``).
    coupling: TipCoupling | None = None
    #: The travelling-wave form of the model (the axoplasm's, see :class:`Discretization`).
    tip_frame: bool = False
    p: Dimensionless
    iS: int
    iQ: int
    h: Array
    y: Array
    dc: Array
    dual: Array
    c: Array
    tip_weights: tuple[float, float]

    @property
    def balance_integrals(self) -> tuple[int, ...]:
        """Indices of the time integrals of balance terms (diagnostics: nothing depends on
        them, and they are not error-controlled)."""
        return (self.iS,)

    def border_entries(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """``(rows, cols)`` filled by differences outside the band and the full columns: the
        tip momentum row (the last band row) in ``Q``; the Stefan row in the last two
        densities, the tip velocity, ``l``, ``V`` and ``Q``; the rows ``dl/dt = V`` and of the
        load."""
        m, p = self.band_size, self.per_cell
        il, iV, iQ = self.il, self.iV, self.iQ
        extra = [(m - 1, iQ)]
        extra += [(iV, c) for c in (m - 2 * p, m - p, m - 1, il, iV, iQ)]
        extra += [(il, iV), (il, il)]
        extra += [(iQ, c) for c in (iQ, iV, il)]
        return np.array([e[0] for e in extra]), np.array([e[1] for e in extra])

    def tip_data(self) -> tuple[Array, NDArray[np.int64], Array] | None:
        """``(geo, dims, par)`` of the compiled kernels of :mod:`neurogel.axoplasm.kernels`
        (``None`` when the tip load is not fixed or affine)."""
        coefficients = affine_load_row(self)
        if coefficients is None:
            return None
        p = self.p
        geo = np.concatenate((self.h, self.y, self.dc, self.dual, self.tip_weights,
                              [1.0 - self.c[-1]]))
        par = np.array([p.w, p.a, p.eps, p.Qc, p.Qmu, *coefficients, float(self.tip_frame),
                        p.velocity_layer_width])
        return geo, np.array([self.N, self.per_cell], dtype=np.int64), par

    def uncompiled_reason(self) -> str:
        """The compiled kernels need a fixed or affine tip load."""
        return "its compiled kernels need a fixed or affine tip load"


def affine_load_row(disc: TipBorder) -> tuple[float, float, float, float] | None:
    """``(c0, cQ, cV, cl)`` of the tip-load row ``f_Q = c0 + cQ Q + cV V + cl l``, or
    ``None`` when it is not affine."""
    if disc.coupling is None:
        return (disc.p.Q, -1.0, 0.0, 0.0)
    return disc.coupling.affine


class Discretization(TipBorder):
    """Residual ``f(z)`` and Jacobian of ``M z' = f(z)`` on a fixed :class:`Mesh`.

    Parameters
    ----------
    params : Dimensionless
        Model groups (``Q`` is the fixed load unless ``coupling`` is given).
    mesh : Mesh
        Cells in ``y``.
    coupling : TipCoupling or None
        Algebraic condition for the load (see :mod:`neurogel.axoplasm.problem`).
    tip_frame : bool
        The travelling-wave form: the mesh translates with the tip at ``V`` instead of
        stretching with the neurite (mesh points at ``y V``), so the ``y``-flux is
        ``rho_hat (v - V) / l`` minus diffusion, the material leaves through the base face
        at the upwind density, and ``l`` and ``S`` are frozen (their rows are zero).  A zero
        of ``f`` is then a wave of the scheme moving at ``V`` on a domain of length ``l``
        (:mod:`neurogel.axoplasm.wave_polish`).
    """

    per_cell = 2
    half_band = 2
    n_border = 4

    def __init__(self, params: Dimensionless, mesh: Mesh,
                 coupling: TipCoupling | None = None, tip_frame: bool = False) -> None:
        self.p = params
        self.mesh = mesh
        self.coupling = coupling
        self.tip_frame = tip_frame
        n = mesh.n
        self.N = n
        self.size = 2 * n + 4
        self.il, self.iV, self.iS, self.iQ = 2 * n, 2 * n + 1, 2 * n + 2, 2 * n + 3
        self.h = mesh.widths
        self.c = mesh.centers
        self.y = mesh.faces
        self.dc = np.diff(self.c)                            # centre spacing, faces 1..N-1
        self.dual = np.append(self.dc, 1.0 - self.c[-1])     # dual-cell widths, faces 1..N
        self.tip_weights = _tip_derivative_weights(mesh)
        self.mass = np.zeros(self.size)
        self.mass[0:2 * n:2] = 1.0
        self.mass[[self.il, self.iS]] = 1.0
        self.differential = self.mass > 0.0

    # ------------------------------------------------------------------ unknowns
    def split(self, z: Array) -> tuple[Array, Array, float, float, float]:
        """``(rho_hat, v_faces (N+1, with v_0 = 0), l, V, Q)`` from ``z``."""
        n = self.N
        vf = np.empty(n + 1)
        vf[0] = 0.0
        vf[1:] = z[1:2 * n:2]
        return z[0:2 * n:2], vf, z[self.il], z[self.iV], z[self.iQ]

    def pack(self, rho_hat: Array, v: Array, length: float, V: float, S: float,
             Q: float) -> Array:
        """Inverse of :meth:`split` (``v`` on faces 1..N)."""
        z = np.empty(self.size)
        z[0:2 * self.N:2] = rho_hat
        z[1:2 * self.N:2] = v
        z[[self.il, self.iV, self.iS, self.iQ]] = length, V, S, Q
        return z

    def remapped(self, z: Array, mesh: Mesh) -> tuple[Discretization, Array]:
        """The model on ``mesh`` and ``z`` carried onto it: ``rho_hat`` by the conservative
        remap with the known tip value ``l exp(Qmu - Q)``, ``v`` interpolated, the border
        unknowns kept (the algebraic ones are to be solved for again)."""
        r, vf, length, V, Q = self.split(z)
        new = Discretization(self.p, mesh, self.coupling, self.tip_frame)
        r_tip = length * math.exp(self.p.Qmu - Q)
        zn = new.pack(remap(r, self.mesh, mesh, r_tip), np.interp(mesh.faces[1:], self.y, vf),
                      length, V, z[self.iS], Q)
        return new, zn

    def admissible(self, z: Array) -> str:
        """``""`` if ``z`` can be evaluated, else the reason (``"non-finite"``/``"density"``)."""
        check = positive_finite(z, self.N)
        if check:
            return "non-finite" if check == 1 else "density"
        tip = z[self.il] * math.exp(min(self.p.Qmu - z[self.iQ], 700.0))
        if not 1e-300 < tip < 1e300:
            return "density"
        return ""

    # ------------------------------------------------------------------ residual
    def stefan_velocity(self, r: Array, v_tip: float, length: float, Q: float) -> float:
        """Right-hand side of Eq. eq:BC:evol:1:sigma from the tip reconstruction."""
        p = self.p
        r_tip = length * math.exp(p.Qmu - Q)
        wa, wb = self.tip_weights
        dr = wa * (r[-1] - r_tip) + wb * (r[-2] - r_tip)
        return v_tip - (1.0 - p.w) * dr / (length * r_tip)

    def rhs(self, z: Array) -> Array:
        """``f(z)`` by the compiled kernel; ``z`` must be :meth:`admissible`."""
        p = self.p
        f = np.empty(self.size)
        stefan = rhs_kernel(z, self.h, self.y, self.dc, self.dual, *self.tip_weights,
                            p.w, p.a, p.eps, p.Qc, p.Qmu, float(self.tip_frame), f)
        self._border(z, f, stefan)
        return f

    def _border(self, z: Array, f: Array, stefan: float) -> None:
        """Rows of ``V``, ``l``, ``S`` and ``Q`` given the Stefan velocity."""
        p = self.p
        length, V, Q = z[self.il], z[self.iV], z[self.iQ]
        f[self.iV] = stefan - V
        if self.tip_frame:
            f[self.il] = f[self.iS] = 0.0
        else:
            f[self.il] = V
            f[self.iS] = p.eps * (length - float(np.dot(self.h, z[0:2 * self.N:2])))
        if self.coupling is None:
            f[self.iQ] = p.Q - Q
        else:
            f[self.iQ] = self.coupling.residual(Q, V, length)

    def rhs_reference(self, z: Array) -> Array:
        """``f(z)`` in plain numpy (the readable reference of the kernel)."""
        p = self.p
        n = self.N
        r, vf, length, V, Q = self.split(z)
        f = np.empty(self.size)
        # matter: Scharfetter-Gummel fluxes on the interior faces 1..N-1
        D = (1.0 - p.w) / length
        mesh_velocity = V if self.tip_frame else self.y[1:-1] * V
        drift = vf[1:-1] - mesh_velocity
        pe = drift * self.dc / D
        flux = np.zeros(n + 1)
        if self.tip_frame:
            flux[0] = -V * r[0] / length                     # outflow at the base
        flux[1:-1] = D / self.dc * (bernoulli(-pe) * r[:-1] - bernoulli(pe) * r[1:]) / length
        f[0:2 * n:2] = -np.diff(flux) / self.h + p.eps * (length - r)
        # momentum on the dual cells of faces 1..N, divided by their x-width
        logr = np.log(r)
        dv = np.diff(vf) / (length * self.h)                 # v' at cell centres
        grad_v = np.append(dv[1:], Q - p.Qc) - dv
        log_tip = math.log(length) + p.Qmu - Q
        grad_log = np.append(np.diff(logr), log_tip - logr[-1])
        dual_x = length * self.dual
        f[1:2 * n:2] = (p.w * grad_v - p.a * vf[1:] * dual_x - (1.0 - p.w) * grad_log) / dual_x
        self._border(z, f, self.stefan_velocity(r, vf[-1], length, Q))
        return f

    # ------------------------------------------------------------------ Jacobian
    def error_weights(self, y: Array, rtol: float, atol: float) -> Array:
        """Error weights ``atol_k + rtol |y_k|`` in the natural scale of each unknown."""
        n = self.N
        length = abs(y[self.il])
        wgt = rtol * np.abs(y)
        wgt[0:2 * n:2] += atol * length                 # rho_hat = l rho
        v_scale = max(float(np.max(np.abs(y[1:2 * n:2]))), abs(y[self.iV]), 1e-12)
        wgt[1:2 * n:2] = rtol * v_scale + atol * v_scale
        wgt[self.iV] += atol * v_scale + atol
        wgt[self.il] += atol * self.p.velocity_layer_width
        wgt[self.iS] = math.inf                          # a diagnostic, not controlled
        wgt[self.iQ] += atol
        return wgt

    def fd_steps(self, z: Array) -> Array:
        """Difference increments: relative, floored by each unknown's typical size."""
        scale = np.abs(z)
        r_typ = max(float(np.max(np.abs(z[0:2 * self.N:2]))), 1e-300)
        v_typ = max(float(np.max(np.abs(z[1:2 * self.N:2]))), abs(z[self.iV]), 1e-2)
        typ = np.empty(self.size)
        typ[0:2 * self.N:2] = 1e-3 * r_typ
        typ[1:2 * self.N:2] = v_typ
        typ[[self.il, self.iV, self.iS, self.iQ]] = z[self.il], v_typ, 1.0, 1.0
        # velocities enter through large flux differences: a larger relative step there
        delta = 1.5e-8 * np.maximum(scale, typ)
        delta[1:2 * self.N:2] *= 100.0
        delta[self.iV] *= 100.0
        return delta

    def exact_rows(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """The ``S`` row: linear in the densities and ``l``, plus its diagonal."""
        cols = np.concatenate((np.arange(0, 2 * self.N, 2), [self.il, self.iS]))
        return np.full(cols.size, self.iS), cols

    def exact_values(self, fd_values: Array) -> Array:
        """``d f_S / d rho_hat_i = -eps h_i``, ``d f_S / dl = eps``, ``d f_S / dS = 0``
        (all zero in the :attr:`tip_frame`, where ``S`` is frozen)."""
        eps = 0.0 if self.tip_frame else self.p.eps
        return np.concatenate((-eps * self.h, [eps, 0.0]))

    def compiled_kernels(self) -> CompiledKernels | None:
        """The exact compiled residual and Jacobian of :mod:`neurogel.axoplasm.kernels`
        (``None`` when the tip load is not fixed or affine)."""
        data = self.tip_data()
        if data is None:
            return None
        return CompiledKernels(kernels.residual, kernels.jacobian, kernels.admissible,
                               kernels.error_weights, *data)

    # ------------------------------------------------------------------ derived fields
    def fields(self, z: Array) -> dict[str, Array | float]:
        """Physical fields: ``x`` of cells and faces, ``rho``, ``v``, ``v_mu``, ``sigma``.

        ``v_mu = v - (1 - w)(log rho)'`` on the faces (0 at ``x = 0``, ``V`` at the tip) and
        ``sigma(x) = Q - a int_x^l v`` (trapezoidal rule from the tip).
        """
        p = self.p
        r, vf, length, V, Q = self.split(z)
        rho = r / length
        logr = np.log(r)
        vmu = np.empty(self.N + 1)
        vmu[0] = 0.0
        vmu[1:-1] = vf[1:-1] - (1.0 - p.w) * np.diff(logr) / (length * self.dc)
        vmu[-1] = self.stefan_velocity(r, vf[-1], length, Q)
        seg = 0.5 * p.a * length * self.h * (vf[1:] + vf[:-1])
        sigma = Q - np.concatenate((np.cumsum(seg[::-1])[::-1], [0.0]))
        return {"x_cell": length * self.c, "x_face": length * self.y, "rho": rho, "v": vf,
                "v_mu": vmu, "sigma": sigma, "length": length, "velocity": V, "Q": Q,
                "mass": float(np.dot(self.h, r))}


def _tip_derivative_weights(mesh: Mesh) -> tuple[float, float]:
    """Weights ``(wa, wb)`` with ``p'(1) = wa (r_N - r_tip) + wb (r_{N-1} - r_tip)``.

    ``p(y) = r_tip + alpha (y - 1) + beta (y - 1)^2`` has the averages ``r_N``, ``r_{N-1}``
    over the last two cells; ``alpha = p'(1)``.
    """
    f = mesh.faces
    rows = []
    for lo, hi in ((f[-2], f[-1]), (f[-3], f[-2])):
        a, b = lo - 1.0, hi - 1.0
        rows.append([(a + b) / 2.0, (b**3 - a**3) / (3.0 * (b - a))])
    inv = np.linalg.inv(np.array(rows))
    return float(inv[0, 0]), float(inv[0, 1])
