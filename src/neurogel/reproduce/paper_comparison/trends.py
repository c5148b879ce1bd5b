"""Rows of the experimental trends (towing, and the drugs of Sec. IV.C, Table II, Figs. 6-8),
from :mod:`neurogel.neurite.trends`."""

from __future__ import annotations

from .table import AGREE, DIFFER, Comparison, row


@row("experimental trends", "Introduction, Sec. IV.C, Table II, Figs. 3 and 6-8",
     "the experimental trends: pulling experiments and the drug treatments of Table II")
def _trends() -> list[Comparison]:
    """One comparison per check of :data:`neurogel.neurite.trends.TRENDS` (meta-model).

    A check agrees when it is reproduced at every reference point where it says something
    (not ``vacuous``) and at least one; the reason gives each reference's outcome.
    """
    from ...neurite.trends import run_trends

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
        out.append(Comparison(f"trend: {key}", _source(key), results[0].claim,
                              ours + " (meta-model, neurogel.neurite.trends)",
                              AGREE if ok else DIFFER, why))
    return out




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
