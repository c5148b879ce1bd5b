"""Rows of the drug trends of Sec. IV.C (Table II, Figs. 6-8), from :mod:`neurogel.trends`."""

from __future__ import annotations

from .table import AGREE, DIFFER, Comparison, row


@row("drug trends", "Sec. IV.C, Table II, Figs. 6-8",
     "the experimental trends of the drug treatments of Table II")
def _trends() -> list[Comparison]:
    """One comparison per check of :data:`neurogel.trends.TRENDS` (meta-model).

    A check agrees when it is reproduced at every reference point where it says something
    (not ``vacuous``) and at least one; the reason gives each reference's outcome.
    """
    from ..trends import run_trends

    by_key: dict[str, list] = {}
    for r in run_trends(scan=False):
        by_key.setdefault(r.key, []).append(r)
    out = []
    for key, results in by_key.items():
        said = [r for r in results if r.verdict != "vacuous"]
        ok = bool(said) and all(r.reproduced for r in said)
        ours = "; ".join(f"{r.reference}: {r.verdict} ({r.outcomes[-1].summary()})"
                         for r in results)
        why = " | ".join(f"{r.reference}: {r.explanation}" for r in results)
        out.append(Comparison(f"drug: {key}", "Sec. IV.C, Table II, Figs. 6-8", results[0].claim,
                              ours + " (meta-model, neurogel.trends)",
                              AGREE if ok else DIFFER, why))
    return out


