"""What the time-stepping engine needs of a model: ``M z' = f(z)``, banded with a border.

A model on the engine (the axoplasm, :class:`neurogel.axoplasm.discretization.Discretization`;
the three-field model with motors, :class:`neurogel.motors.discretization.MotorDiscretization`)
is its residual, its Jacobian structure and its boundary conditions.  The unknowns are
interleaved, ``per_cell`` of them for each of the ``N`` cells (``m = per_cell N`` band
unknowns), so that every cell row depends on the unknowns of its own and the neighbouring
cells only: a band of half-width ``half_band``.  A few border unknowns follow: the length
``l`` (index ``il``), the tip velocity ``V = dl/dt`` (``iV``), the integral of the
microtubule source ``S`` (``iS``), the tip load ``Q`` (``iQ``) and any further balance
integrals of the model.

:class:`BorderedBandModel` turns a declared structure into what the steppers of
:mod:`neurogel.axoplasm.integrator` use: the sparsity pattern, its column colouring, the
Jacobian by coloured forward differences (one residual per colour), the exact rows of the
linear balance integrals, the Newton matrix ``M - h gamma J`` and its bordered banded LU
(:mod:`neurogel.axoplasm.linalg`).  A subclass provides

* ``rhs(z)`` (and a readable numpy ``rhs_reference(z)`` beside a compiled one),
  ``admissible(z)``, ``remapped(z, mesh)`` (the state carried onto a new mesh),
  ``error_weights(y, rtol, atol)`` and ``fd_steps(z)`` (the difference increments);
* ``border_entries()`` when its border is not the engine's ``l, V, S, Q`` (the default
  gives their entries);
* ``exact_rows()``: the entries of the rows known exactly (linear balance integrals) and
  ``exact_values(fd_values)``, their values.

The band columns take ``2 half_band + 1`` colours (columns ``j`` and ``j + 2 half_band + 1``
never meet in one row), the border columns ``fd_border_columns`` one colour each; the
columns of the balance integrals are never perturbed (no residual depends on them).
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
from numpy.typing import NDArray
from scipy import sparse

from ..parameters import Dimensionless
from .grid import Mesh
from .linalg import BandLayout, BorderedLU
from .problem import TipCoupling

__all__ = ["BorderedBandModel"]

Array = NDArray[np.float64]
Entries = tuple[NDArray[np.int64], NDArray[np.int64]]


class BorderedBandModel(ABC):
    """Base of the models on the engine (see the module docstring).

    Subclasses set, in their constructor, the groups ``p``, ``N`` (cells), ``size``, the
    border indices ``il, iV, iS, iQ``, ``mass`` (1 on differential rows), ``differential``
    and ``coupling`` (if the load is not fixed), and the class attributes ``per_cell``,
    ``half_band``, ``n_border``, ``fd_border_columns`` (names of the border indices
    differenced one column each) and ``full_columns`` (those of them that every band row
    depends on).
    """

    per_cell: int = 2
    half_band: int = 2
    n_border: int = 4
    fd_border_columns: tuple[str, ...] = ("il", "iV", "iQ")
    full_columns: tuple[str, ...] = ("il", "iV")
    #: The condition that sets the tip load (``None``: the fixed load ``p.Q``).
    coupling: TipCoupling | None = None
    #: The travelling-wave form of the model (the axoplasm's, see
    #: :class:`~neurogel.axoplasm.discretization.Discretization`); False for the others.
    tip_frame: bool = False
    p: Dimensionless
    N: int
    size: int
    il: int
    iV: int
    iS: int
    iQ: int
    mass: Array
    differential: NDArray[np.bool_]
    _patterned: bool = False

    # ------------------------------------------------------------------ to provide
    @abstractmethod
    def rhs(self, z: Array) -> Array:
        """``f(z)``."""

    @abstractmethod
    def admissible(self, z: Array) -> str:
        """``""`` if ``z`` can be evaluated, else the reason (``"non-finite"``/``"density"``)."""

    @abstractmethod
    def remapped(self, z: Array, mesh: Mesh) -> tuple[BorderedBandModel, Array]:
        """The model on another mesh and ``z`` carried onto it (a regrid)."""

    @abstractmethod
    def error_weights(self, y: Array, rtol: float, atol: float) -> Array:
        """Weights of the local error norm at ``y`` (``inf`` for diagnostics)."""

    @abstractmethod
    def fd_steps(self, z: Array) -> Array:
        """Increments of the forward differences, one per unknown."""

    def border_entries(self) -> Entries:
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

    @abstractmethod
    def exact_rows(self) -> Entries:
        """``(rows, cols)`` of the entries known exactly."""

    @abstractmethod
    def exact_values(self, fd_values: Array) -> Array:
        """Values of :meth:`exact_rows` (may use the differenced entries ``fd_values``,
        ordered as ``_fd_rows, _fd_cols``)."""

    # ------------------------------------------------------------------ structure
    @property
    def band_size(self) -> int:
        """Number of band unknowns ``m = per_cell N``."""
        return self.per_cell * self.N

    def motor_field(self) -> tuple[float, float, float]:
        """``(D, tau_c, c_tip)`` of a motor field in the compiled residual (none here)."""
        return (np.inf, 0.0, 1.0)

    @property
    def balance_integrals(self) -> tuple[int, ...]:
        """Indices of the time integrals of balance terms (diagnostics: nothing depends on
        them, and they are not error-controlled)."""
        return (self.iS,)

    @property
    def n_colors(self) -> int:
        """Residual evaluations of one Jacobian (column groups)."""
        return 2 * self.half_band + 1 + len(self.fd_border_columns)

    def _pattern(self) -> None:
        """Build the sparsity pattern, colouring and band layout (once, when first needed:
        the compiled stepper does not use them)."""
        if self._patterned:
            return
        self._patterned = True
        band, size, kl = self.band_size, self.size, self.half_band
        rows, cols = [], []
        for off in range(-kl, kl + 1):
            i = np.arange(max(0, -off), min(band, band - off))
            rows.append(i)
            cols.append(i + off)
        for col in (getattr(self, name) for name in self.full_columns):
            rows.append(np.arange(band))
            cols.append(np.full(band, col))
        extra_r, extra_c = self.border_entries()
        fd_r = np.concatenate([*rows, extra_r]).astype(np.int64)
        fd_c = np.concatenate([*cols, extra_c]).astype(np.int64)
        ex_r, ex_c = self.exact_rows()
        self._fd_rows, self._fd_cols = fd_r, fd_c
        all_r = np.concatenate((fd_r, ex_r))
        all_c = np.concatenate((fd_c, ex_c))
        pattern = sparse.coo_matrix((np.arange(all_r.size, dtype=float) + 1.0, (all_r, all_c)),
                                    shape=(size, size)).tocsc()
        pattern.sort_indices()
        if pattern.nnz != all_r.size:
            raise ValueError("the declared Jacobian entries overlap")
        self._csc_indptr = pattern.indptr
        self._csc_indices = pattern.indices
        self._order = pattern.data.astype(np.int64) - 1          # position in (all_r, all_c)
        color = np.full(size, -1)
        color[:band] = np.arange(band) % (2 * kl + 1)
        for k, name in enumerate(self.fd_border_columns):
            color[getattr(self, name)] = 2 * kl + 1 + k
        self._color = color
        col_of = np.repeat(np.arange(size), np.diff(self._csc_indptr))
        diag_idx = np.nonzero(self._csc_indices == col_of)[0]     # one per column, in order
        if diag_idx.size != size:
            raise ValueError("every column of the Jacobian pattern needs its diagonal entry")
        self._mass_data = np.zeros(pattern.nnz)
        self._mass_data[diag_idx] = self.mass
        self._layout = BandLayout(self._csc_indptr, self._csc_indices, kl, self.n_border)

    # ------------------------------------------------------------------ Jacobian
    def jacobian(self, z: Array, f0: Array | None = None) -> sparse.csc_matrix:
        """Sparse ``df/dz`` by coloured forward differences (exact for the linear rows)."""
        self._pattern()
        if f0 is None:
            f0 = self.rhs(z)
        delta = self.fd_steps(z)
        diffs = np.empty((self.n_colors, self.size))
        for color in range(self.n_colors):
            cols = self._color == color
            zp = z.copy()
            zp[cols] += delta[cols]
            diffs[color] = self.rhs(zp) - f0
        fd_vals = diffs[self._color[self._fd_cols], self._fd_rows] / delta[self._fd_cols]
        values = np.concatenate((fd_vals, self.exact_values(fd_vals)))[self._order]
        return sparse.csc_matrix((values, self._csc_indices, self._csc_indptr),
                                 shape=(self.size, self.size))

    def newton_matrix(self, jac: sparse.csc_matrix, hd: float) -> sparse.csc_matrix:
        """``M - hd J`` on the Jacobian's pattern."""
        self._pattern()
        return sparse.csc_matrix((self._mass_data - hd * jac.data, self._csc_indices,
                                  self._csc_indptr), shape=(self.size, self.size))

    def newton_factor(self, jac: sparse.csc_matrix, hd: float) -> BorderedLU:
        """LU of ``M - hd J`` by the bordered banded elimination of
        :mod:`neurogel.axoplasm.linalg`."""
        self._pattern()
        return BorderedLU(self._layout, self._mass_data - hd * jac.data)
