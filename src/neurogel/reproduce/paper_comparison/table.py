"""The table's machinery: a comparison row, the registry of rows, and their evaluation.

A row is registered with :func:`row` in table order; :func:`compare` evaluates the rows, and
turns a missing module into a ``not available`` row and a computation that raised into a
``failed`` one, with the reason (the verdicts: :mod:`neurogel.reproduce.verdicts`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass

from ...parameters import ParameterError
from ..verdicts import AGREE, DIFFER, FAILED, NOT_AVAILABLE, NOT_TESTABLE

__all__ = ["AGREE", "DIFFER", "NOT_TESTABLE", "FAILED", "NOT_AVAILABLE", "Comparison", "ROWS",
           "row", "compare", "row_keys", "relative_verdict", "exact_verdict", "increasing_in_eps"]


@dataclass(frozen=True)
class Comparison:
    """One line of the paper-versus-ours table.

    Attributes
    ----------
    key
        Short name of the row (unique).
    source
        Where the paper states it (table, section, equation label or figure).
    paper
        The paper's statement, in its own terms.
    ours
        Our value, computed live, with its method.
    verdict
        One of :data:`neurogel.reproduce.verdicts.TABLE_VERDICTS`.
    reason
        Tolerance used, or why the values differ, or what is missing.
    """

    key: str
    source: str
    paper: str
    ours: str
    verdict: str
    reason: str

    def to_dict(self) -> dict[str, str]:
        """Plain mapping (for JSON and the manifest)."""
        return asdict(self)


_Computed = tuple[str, str, str] | list[Comparison]
#: Rows in table order: key -> (source, the paper's statement, function computing ours).
ROWS: dict[str, tuple[str, str, Callable[[], _Computed]]] = {}


def row(key: str, source: str, paper: str) -> Callable[[Callable[[], _Computed]],
                                                       Callable[[], _Computed]]:
    """Register a row.

    The function returns ``(ours, verdict, reason)``, or a list of comparisons when one
    statement of the paper expands into several checks.
    """

    def deco(func: Callable[[], _Computed]) -> Callable[[], _Computed]:
        ROWS[key] = (source, paper, func)
        return func

    return deco


def relative_verdict(ours: float, paper: float, tol: float) -> tuple[str, str]:
    """Verdict and reason for a number stated with ``~`` (relative tolerance ``tol``)."""
    rel = abs(ours - paper) / abs(paper)
    verdict = AGREE if rel <= tol else DIFFER
    return verdict, f"relative difference {rel:.0%} (tolerance {tol:.0%} for a value given as ~)"


def increasing_in_eps(eps: list[float], v: list[float], how: str) -> tuple[str, str, str]:
    """Row of a velocity ``v`` at increasing ``eps`` (``how`` names the route): agree when
    it increases strictly with eps."""
    ok = all(b > a for a, b in zip(v, v[1:], strict=False))
    return (", ".join(f"V({e:g}) = {x:.3g}" for e, x in zip(eps, v, strict=True))
            + f" ({how})", AGREE if ok else DIFFER,
            "increasing in eps" if ok else "not increasing in eps")


def exact_verdict(ours: float, paper: float) -> tuple[str, str]:
    """Verdict and reason for a closed form of the paper evaluated exactly."""
    rel = abs(ours - paper) / abs(paper)
    return (AGREE if rel <= 1e-9 else DIFFER), f"relative difference {rel:.1e} (closed form)"


def row_keys() -> list[str]:
    """Keys of all rows, in table order."""
    return list(ROWS)


def _evaluate(key: str) -> list[Comparison]:
    source, paper, func = ROWS[key]
    try:
        got = func()
    except ImportError as exc:
        return [Comparison(key, source, paper, "not available", NOT_AVAILABLE,
                           f"this build lacks the module it needs ({exc.name or exc})")]
    except Exception as exc:  # a failed computation is reported, never turned into a number
        return [Comparison(key, source, paper, "failed", FAILED,
                           f"the computation raised {type(exc).__name__}: {exc}")]
    if isinstance(got, list):
        return got
    return [Comparison(key, source, paper, *got)]


def compare(keys: Iterable[str] | None = None,
            progress: Callable[[str], None] | None = None) -> list[Comparison]:
    """Compute the rows named in ``keys`` (all by default), in table order.

    Parameters
    ----------
    keys
        Row keys (:func:`row_keys`); unknown keys raise :class:`ParameterError`.
    progress
        Called with each row's key once it is computed (e.g. to advance a progress bar).

    Returns
    -------
    list of Comparison
        One per row, or several for a row that expands (the experimental trends).
    """
    chosen = list(ROWS) if keys is None else list(keys)
    unknown = [k for k in chosen if k not in ROWS]
    if unknown:
        raise ParameterError(f"keys given unknown row(s) {unknown}; valid rows are {list(ROWS)}")
    out: list[Comparison] = []
    for key in chosen:
        out.extend(_evaluate(key))
        if progress is not None:
            progress(key)
    return out


