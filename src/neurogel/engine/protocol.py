"""What the time-stepping engine needs of a model: ``M z' = f(z)``, banded with a border.

A model on the engine (the axoplasm, :class:`neurogel.axoplasm.discretization.Discretization`;
the three-field model with motors, :class:`neurogel.motors.discretization.MotorDiscretization`;
any further one) is its residual, its Jacobian structure and its boundary conditions.  The
unknowns are interleaved, ``per_cell`` of them for each of the ``N`` cells (``m = per_cell N``
band unknowns), so that every cell row depends on the unknowns of its own and the
neighbouring cells only: a band of half-width ``half_band``.  ``n_border`` border unknowns
follow; two of them the engine reads by name: the length ``l`` of the domain (index ``il``:
the collapse and regrid tests) and its rate ``V = dl/dt`` (``iV``: the tip velocity the
controllers sample).  The engine knows nothing else of what the unknowns mean.

:class:`BorderedBandModel` turns a declared structure into what the steppers of
:mod:`neurogel.engine.stepper` and :mod:`neurogel.engine.compiled` use: the sparsity pattern,
its column colouring, the Jacobian by coloured forward differences (one residual per colour),
the exact rows of the linear balance integrals, the Newton matrix ``M - h gamma J`` and its
bordered banded LU (:mod:`neurogel.engine.linalg`), and the border layout of the compiled
factorisation (:meth:`BorderedBandModel.border_layout`).  A subclass provides

* ``rhs(z)`` (and a readable numpy ``rhs_reference(z)`` beside a compiled one),
  ``admissible(z)``, ``remapped(z, mesh)`` (the state carried onto a new mesh),
  ``error_weights(y, rtol, atol)`` and ``fd_steps(z)`` (the difference increments);
* ``border_entries()``: the Jacobian entries outside the band and the full columns;
* ``exact_rows()``: the entries of the rows known exactly (linear balance integrals) and
  ``exact_values(fd_values)``, their values;
* optionally ``compiled_kernels()``: its compiled residual, Jacobian, admissibility and
  error weights (:class:`CompiledKernels`), which the compiled stepper is built from.  A
  model that supplies none (the default) runs on the Python reference stepper.

The band columns take ``2 half_band + 1`` colours (columns ``j`` and ``j + 2 half_band + 1``
never meet in one row), the border columns ``fd_border_columns`` one colour each; the
columns of the balance integrals are never perturbed (no residual depends on them).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy import sparse

from .linalg import BandLayout, BorderedLU

__all__ = ["BorderedBandModel", "CompiledKernels", "BorderLayout"]

Array = NDArray[np.float64]
Entries = tuple[NDArray[np.int64], NDArray[np.int64]]


@dataclass(frozen=True)
class CompiledKernels:
    """A model's compiled functions and the data they read (numba dispatchers).

    The engine calls them through first-class function pointers of fixed signatures, so one
    compiled step loop serves every model and only the running model's kernels compile:

    * ``residual(z, geo, dims, par, out)``: ``out = f(z)``;
    * ``jacobian(z, f0, geo, dims, par, Jb, JB, JC, JD, work, zp)``: the Jacobian at ``z``
      (residual ``f0``) as the band ``Jb[r, c - r + kl]``, the border columns ``JB``
      (``m x nb``), rows ``JC`` (``nb x m``) and corner ``JD``; ``work`` and ``zp`` are
      scratch vectors of the size of ``z`` (exact, or differences of ``residual``);
    * ``admissible(z, geo, dims, par)``: 0 when ``z`` can be evaluated, 1 for non-finite
      values, 2 for a state out of the model's range (the reasons of :meth:`admissible`);
    * ``weights(y, geo, dims, par, rtol, atol, out)``: :meth:`error_weights`.

    Attributes
    ----------
    geo, par : ndarray of float
        The model's mesh and parameter data, passed through unchanged.
    dims : ndarray of int
        The model's integer data, passed through unchanged.
    jacobian_residuals : int
        Residual evaluations one ``jacobian`` call costs (0 for an exact Jacobian); counted
        as the reference stepper counts its coloured differences.
    """

    residual: Any
    jacobian: Any
    admissible: Any
    weights: Any
    geo: Array
    dims: NDArray[np.int64]
    par: Array
    jacobian_residuals: int = 0


@dataclass(frozen=True)
class BorderLayout:
    """Where the border meets the band: the columns of the bordered factorisation.

    ``columns`` are the border columns (offsets ``0 .. nb - 1``) with entries in the band
    rows; ``row_ptr``, ``row_cols`` list, for each border row ``i``, the band columns
    ``row_cols[row_ptr[i]:row_ptr[i + 1]]`` (ascending) where it has entries.
    """

    columns: NDArray[np.int64]
    row_ptr: NDArray[np.int64]
    row_cols: NDArray[np.int64]


class BorderedBandModel(ABC):
    """Base of the models on the engine (see the module docstring).

    Subclasses set, in their constructor, ``N`` (cells), ``size``, the border indices
    ``il`` and ``iV``, ``mass`` (1 on differential rows) and ``differential``, and the
    class attributes ``per_cell``,
    ``half_band``, ``n_border``, ``fd_border_columns`` (names of the border indices
    differenced one column each) and ``full_columns`` (those of them that every band row
    depends on).
    """

    per_cell: int
    half_band: int
    n_border: int
    fd_border_columns: tuple[str, ...]
    full_columns: tuple[str, ...]
    N: int
    size: int
    il: int
    iV: int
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
    def remapped(self, z: Array, mesh: Any) -> tuple[BorderedBandModel, Array]:
        """The model on another mesh and ``z`` carried onto it (a regrid)."""

    @abstractmethod
    def error_weights(self, y: Array, rtol: float, atol: float) -> Array:
        """Weights of the local error norm at ``y`` (``inf`` for diagnostics)."""

    @abstractmethod
    def fd_steps(self, z: Array) -> Array:
        """Increments of the forward differences, one per unknown."""

    @abstractmethod
    def border_entries(self) -> Entries:
        """``(rows, cols)`` filled by differences outside the band and the full columns."""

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

    def compiled_kernels(self) -> CompiledKernels | None:
        """The model's compiled kernels, or ``None`` (the default): then it runs on the
        Python reference stepper, never on another model's kernels."""
        return None

    def uncompiled_reason(self) -> str:
        """Why :meth:`compiled_kernels` is ``None`` (for the message of a compiled stepper
        asked for anyway)."""
        return "the model supplies none"

    def border_layout(self) -> BorderLayout:
        """The border's reach into the band, from the declared entries (see
        :class:`BorderLayout`).  The declared entries are a function of the model's class,
        its number of cells and its size (the compiled stepper keeps one layout for each)."""
        m, nb = self.band_size, self.n_border
        extra_r, extra_c = self.border_entries()
        ex_r, ex_c = self.exact_rows()
        rows = np.concatenate((extra_r, ex_r)).astype(np.int64)
        cols = np.concatenate((extra_c, ex_c)).astype(np.int64)
        full = np.array([getattr(self, name) - m for name in self.full_columns], np.int64)
        columns = np.unique(np.concatenate((full, cols[(rows < m) & (cols >= m)] - m)))
        lower = (rows >= m) & (cols < m)
        r, c = rows[lower] - m, cols[lower]
        order = np.lexsort((c, r))
        r, c = r[order], c[order]
        first = np.ones(r.size, dtype=bool)
        first[1:] = (r[1:] != r[:-1]) | (c[1:] != c[:-1])
        r, c = r[first], c[first]
        row_ptr = np.searchsorted(r, np.arange(nb + 1))
        return BorderLayout(columns.astype(np.int64), row_ptr.astype(np.int64),
                            c.astype(np.int64))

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
        :mod:`neurogel.engine.linalg`."""
        self._pattern()
        return BorderedLU(self._layout, self._mass_data - hd * jac.data)
