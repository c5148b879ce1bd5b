"""The verdicts of the reproduction, each with its one definition and its one colour.

Two kinds of check give verdicts.  A row of the paper-versus-ours table
(:mod:`neurogel.reproduce.paper_comparison`) sets a stated number or trend against ours:
``agree`` or ``differ``.  A claim of the paper about a drug or towing is checked on one route
by the one rule of :mod:`neurogel.neurite.trends`: ``reproduced`` or ``not reproduced``
(a trend row of the table is ``agree`` when the full model reproduces its claim, ``differ``
when it does not).  Either kind may end without an answer, for one of three reasons that are
kept apart: the claim is ``not testable here`` (its reference point lacks the starting state
the claim is about), the computation ``failed`` (it ran and did not converge or raised), or it
is ``not available`` (this build lacks the part of the package it needs).

:data:`VERDICTS` is the one table the report's rows, cells, counts and legend are drawn from.

Examples
--------
>>> VERDICTS[NOT_TESTABLE].css
'v-not-testable-here'
>>> VERDICTS[NOT_REPRODUCED].colour == VERDICTS[DIFFER].colour
True
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..neurite.trends import FAILED, NOT_REPRODUCED, NOT_TESTABLE, REPRODUCED
from ..neurite.trends import VERDICTS as CLAIM_VERDICTS

__all__ = ["AGREE", "DIFFER", "REPRODUCED", "NOT_REPRODUCED", "NOT_TESTABLE", "FAILED",
           "NOT_AVAILABLE", "Verdict", "VERDICTS", "TABLE_VERDICTS", "CLAIM_VERDICTS", "verdict"]

AGREE = "agree"
DIFFER = "differ"
NOT_AVAILABLE = "not available"

_SUPPORTS, _CONTRADICTS = "#e3f4e3", "#fbe9d7"


@dataclass(frozen=True)
class Verdict:
    """A verdict: its word, what it means, and the background colour of a row or cell."""

    name: str
    definition: str
    colour: str

    @property
    def css(self) -> str:
        """The class of an HTML element with this verdict (``v-`` and the word)."""
        return "v-" + re.sub(r"[^a-z]+", "-", self.name.lower()).strip("-")


#: Every verdict of the report, in the order of its legend.
VERDICTS: dict[str, Verdict] = {v.name: v for v in (
    Verdict(AGREE, "ours matches the paper's statement within the tolerance the row names",
            _SUPPORTS),
    Verdict(DIFFER, "ours does not match the paper's statement; the reason says why (often "
                    "an erratum)", _CONTRADICTS),
    Verdict(REPRODUCED, "the claimed change happens, on this route, at some dose of the "
                        "claim's range (the doses are given)", _SUPPORTS),
    Verdict(NOT_REPRODUCED, "the claimed change happens, on this route, at no dose of the "
                            "claim's range", _CONTRADICTS),
    Verdict(NOT_TESTABLE, "the reference point lacks the starting state the claim is about "
                          "(a rescue needs a collapsed or static neurite, an initiation a "
                          "non-motile one, a slowing a motile one): no answer either way",
            "#e4ecf5"),
    Verdict(FAILED, "the computation ran and did not give an answer (no convergence, or an "
                    "error); the reason says how", "#f4d0d0"),
    Verdict(NOT_AVAILABLE, "the computation needs a part of the package this build lacks",
            "#eeeeee"),
)}

#: The verdicts of a claim on one route (:data:`neurogel.neurite.trends.VERDICTS`) are
#: :data:`CLAIM_VERDICTS`; those of a row of the paper-versus-ours table, in the order of its
#: counts, are:
TABLE_VERDICTS: tuple[str, ...] = (AGREE, DIFFER, NOT_TESTABLE, FAILED, NOT_AVAILABLE)


def verdict(name: str) -> Verdict:
    """The verdict named ``name``; ``KeyError`` listing the verdicts for any other word."""
    try:
        return VERDICTS[name]
    except KeyError:
        raise KeyError(f"{name!r} is no verdict; the verdicts are {list(VERDICTS)}") from None
