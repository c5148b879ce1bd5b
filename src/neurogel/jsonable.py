"""The one JSON encoder of every ``--json`` output.

Numbers stay numbers.  JSON has no infinity or NaN, so a non-finite value is written as
``null``; its meaning is fixed by the quantity it stands for:

* ``+inf`` or ``-inf``: no finite value exists, e.g. the ``length`` of a motile neurite (it
  grows without bound), a ``Q_gc`` without a growth-cone length, or a relaxation time of a
  state that does not relax;
* ``nan``: the value is not defined at this point, e.g. the static length of a collapsing
  neurite, or a quantity of a run whose solver failed (its ``status`` and ``message`` say why).

Enums are written by value, numpy scalars and arrays as numbers and lists, pint quantities as
``{"value": ..., "unit": ...}``, complex numbers as ``{"real": ..., "imag": ...}`` and paths as
strings.
"""

from __future__ import annotations

import json
import math
from enum import Enum
from pathlib import PurePath
from typing import Any

__all__ = ["to_jsonable", "dumps"]


def to_jsonable(obj: Any) -> Any:
    """``obj`` with every value turned into a JSON value (non-finite numbers to ``None``).

    Examples
    --------
    >>> to_jsonable({"length": float("inf"), "state": [1.5, float("nan")]})
    {'length': None, 'state': [1.5, None]}
    """
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple | set | frozenset):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, Enum):
        return to_jsonable(obj.value)
    if isinstance(obj, PurePath):
        return str(obj)
    if type(obj).__module__.startswith("pint"):
        return {"value": to_jsonable(obj.magnitude), "unit": f"{obj.units:~}"}
    if hasattr(obj, "tolist") and not isinstance(obj, str):  # numpy scalars and arrays
        return to_jsonable(obj.tolist())
    if isinstance(obj, bool | int | str) or obj is None:
        return obj
    if isinstance(obj, complex):
        return {"real": to_jsonable(obj.real), "imag": to_jsonable(obj.imag)}
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    raise TypeError(f"cannot write {type(obj).__name__} {obj!r} as JSON")


def dumps(obj: Any) -> str:
    """JSON text of ``obj`` (indented), through :func:`to_jsonable`; never ``NaN`` tokens.

    Examples
    --------
    >>> dumps({"Q_s": 0.055, "length": float("inf")}).split()
    ['{', '"Q_s":', '0.055,', '"length":', 'null', '}']
    """
    return json.dumps(to_jsonable(obj), indent=2, allow_nan=False)
