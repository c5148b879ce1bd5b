"""The paper's stated numbers, trends and figures, set against values computed live here.

Every row of :func:`compare` quotes what the paper states (a number of Table I or of the text,
a closed form evaluated at the paper's point, or a trend) and computes ours with the library
at the moment it is called; nothing here is a stored result.  The verdict is one of
:data:`neurogel.reproduce.verdicts.TABLE_VERDICTS` (``agree``, ``differ``, ``not testable
here``, ``failed``, ``not available``), each with the one definition of
:data:`neurogel.reproduce.verdicts.VERDICTS`; no number is invented.

Examples
--------
>>> rows = compare(keys=["stress scale"])
>>> rows[0].verdict, rows[0].ours
('agree', '300 Pa')
"""

from __future__ import annotations

# The rows register on import, in table order: closed forms, full model, trends.
from . import closed_forms, full_model, trends  # noqa: F401
from .figures import PAPER_FIGURES, PaperFigure, cited_figures, paper_figure
from .table import (
    AGREE,
    DIFFER,
    FAILED,
    NOT_AVAILABLE,
    NOT_TESTABLE,
    ROWS,
    Comparison,
    compare,
    row_keys,
)

__all__ = ["AGREE", "DIFFER", "NOT_TESTABLE", "FAILED", "NOT_AVAILABLE", "Comparison", "ROWS",
           "compare", "row_keys", "PaperFigure", "PAPER_FIGURES", "paper_figure", "cited_figures"]
