"""A sample of a parameter space as the list of points of a sweep (:mod:`neurogel.sweep`).

A :class:`Sample` holds the sampled values ``X`` (shape ``(n, d)``, Table I units, columns
in the order of ``space.names``) and the description of their space, and offers the grid
interface of :mod:`neurogel.sweep.grid` that the sweep engine and store use (it is a
:class:`~neurogel.sweep.grid.PointList`): one dimension ``sample``, blocks of consecutive
samples, the sampled parameters as coordinates along it (with their units and
distributions) and a canonical description that the store fingerprints (the space, the size
and the SHA-256 of the values).

It carries the space as its JSON text, not as a :class:`~neurogel.uq.space.ParameterSpace`:
a block travels to a worker process with every task, and the text pickles in microseconds
where the space's quantities take a fifth of a second.
"""

from __future__ import annotations

import functools
import hashlib
import json
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..parameters import ParameterError
from ..sweep.grid import PointList, Region
from .space import ParameterSpace

__all__ = ["Sample", "space_from_json"]


@functools.lru_cache(maxsize=16)
def space_from_json(text: str) -> ParameterSpace:
    """The space described by ``text`` (JSON of :meth:`ParameterSpace.to_dict`), cached."""
    return ParameterSpace.from_dict(json.loads(text))


@dataclass(frozen=True, eq=False)
class Sample(PointList):
    """The points ``values`` of the space described by ``space_json``, as a sweep grid.

    Build it with :meth:`of`, which validates the shape of the values.

    Examples
    --------
    >>> space = ParameterSpace.table_i(["E"])
    >>> s = Sample.of(space, np.array([[200.0], [300.0], [400.0]]))
    >>> s.dims, s.shape, [r for r in s.blocks((2,))]
    (('sample',), (3,), [((0, 2),), ((2, 3),)])
    """

    space_json: str
    values: np.ndarray
    start: int = 0

    #: The dimension of a sample.
    dimension: ClassVar[str] = "sample"

    @classmethod
    def of(cls, space: ParameterSpace, X: np.ndarray) -> Sample:
        """The sample ``X`` of ``space``.

        Raises
        ------
        ParameterError
            If ``X`` is not of shape ``(n >= 1, space.dimension)``.
        """
        X = np.asarray(X, dtype=float)
        if X.ndim != 2 or X.shape[1] != space.dimension or X.shape[0] < 1:
            raise ParameterError(f"sample must have shape (n >= 1, {space.dimension}), "
                                 f"got {X.shape}")
        text = json.dumps(space.to_dict(), sort_keys=True)
        space_from_json(text)
        return cls(text, np.ascontiguousarray(X))

    @property
    def space(self) -> ParameterSpace:
        """The parameter space sampled."""
        return space_from_json(self.space_json)

    @property
    def shape(self) -> tuple[int, ...]:
        """``(number of samples,)``."""
        return (self.values.shape[0],)

    def coords(self) -> dict[str, Any]:
        """Index coordinate ``sample`` and one coordinate per sampled parameter along it."""
        n = self.size
        out: dict[str, Any] = {"sample": ("sample", np.arange(self.start, self.start + n))}
        for j, r in enumerate(self.space.ranges):
            out[r.name] = ("sample", self.values[:, j].copy(),
                           {"units": r.unit, "role": "input", "distribution": r.distribution})
        return out

    def block(self, region: Region) -> Sample:
        """The samples in ``region``."""
        ((a, b),) = region
        return Sample(self.space_json, self.values[a:b], self.start + a)

    def to_dict(self) -> dict[str, Any]:
        """Canonical description for the store's fingerprint: space, size, values' digest."""
        digest = hashlib.sha256(np.ascontiguousarray(self.values, dtype="<f8").tobytes())
        return {"kind": "sample", "space": json.loads(self.space_json), "n": self.size,
                "values_sha256": digest.hexdigest()}
