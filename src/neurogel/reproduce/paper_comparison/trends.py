"""Rows of the experimental trends (towing, and the drugs of Sec. IV.C, Table II, Figs. 6-8),
from :mod:`neurogel.neurite.trends`, and the drug summary of the report.

Every claim gives one row per reference point, by the one verdict rule
(:data:`neurogel.neurite.trends.VERDICT_RULE`): ``agree`` when the full model reproduces the
claim, ``differ`` when it does not, ``not testable here`` and ``failed`` as the rule says
(:mod:`neurogel.reproduce.verdicts`); the reason gives the meta-model's verdict, whether the routes
agree and which one the paper's text follows.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

from .table import AGREE, DIFFER, Comparison, row

__all__ = ["DrugReport", "claim_comparisons", "drug_report"]


@functools.lru_cache(maxsize=1)
def claim_comparisons() -> tuple[Any, ...]:
    """Every claim at both reference points on both routes (computed once per process)."""
    from ...neurite.trends import compare_routes_on_claims

    return tuple(compare_routes_on_claims())


def _ours(r: Any) -> str:
    tail = f", holds for doses {r.holds_for}" if r.holds_for and r.holds_for != "none" else ""
    return f"{r.verdict}{tail}"


@row("experimental trends", "Introduction, Sec. IV.C, Table II, Figs. 3 and 6-8",
     "the experimental trends: pulling experiments and the drug treatments of Table II")
def _trends() -> list[Comparison]:
    """One comparison per claim and reference point (module docstring)."""
    from ...neurite.trends import NOT_REPRODUCED, REPRODUCED

    out = []
    for c in claim_comparisons():
        f = c.full
        verdict = {REPRODUCED: AGREE, NOT_REPRODUCED: DIFFER}.get(f.verdict, f.verdict)
        routes = "the routes agree" if c.agree else "the routes differ"
        out.append(Comparison(
            f"trend: {c.key} ({c.reference})", _source(c.key), c.claim,
            f"full model: {_ours(f)}; meta-model: {_ours(c.metamodel)}",
            verdict, f"{f.explanation}; {routes}; the paper's text follows: "
                     f"{c.paper_follows}"))
    return out


@dataclass(frozen=True)
class DrugReport:
    """What the report's drug section shows: the dose-responses, the claims by both routes
    and the reference points (all computed by :func:`drug_report`)."""

    dose_responses: dict[str, Any]
    claims: tuple[Any, ...]
    references: dict[str, Any]
    reference_states: dict[str, dict[str, Any]]


def drug_report(n_doses: int = 41) -> DrugReport:
    """Dose-response of every drug and combination at the paper's defaults, and every claim."""
    import numpy as np

    from ...neurite.dose_response import dose_response, regimen_names
    from ...neurite.trends import reference_points
    from ...neurite.whole import neurite_state
    from ...parameters import PAPER_DEFAULTS

    doses = np.linspace(0.0, 1.0, n_doses)
    refs = reference_points()
    return DrugReport({name: dose_response(name, PAPER_DEFAULTS, doses)
                       for name in regimen_names()}, claim_comparisons(), refs,
                      {k: {route: neurite_state(p, route) for route in ("full", "metamodel")}
                       for k, p in refs.items()})


def _source(key: str) -> str:
    """Where the paper states a trend: the pulling experiments of the introduction (Fig. 3(c)),
    or the drugs of Sec. IV.C shown in Fig. 6 (microtubules), 7 (acto-myosin), 8 (adhesion)."""
    if key == "towing":
        return "Introduction (pulling experiments), Fig. 3(c)"
    if key == "trypsin" or "laminin" in key or "adhesion" in key:
        return "Sec. IV.C, Table II, Fig. 8"
    if key.startswith(("nocodazole", "taxol", "epothilone")):
        return "Sec. IV.C, Table II, Fig. 6"
    return "Sec. IV.C, Table II, Fig. 7"
