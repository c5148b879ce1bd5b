"""The reproduction report: one self-contained HTML file written by ``neurogel reproduce``.

The report shows every figure recorded in the run's manifest (PNG embedded as base64) beside
the paper's caption and claim (:data:`neurogel.reproduce.paper_comparison.PAPER_FIGURES`), the
table of the paper's stated numbers and trends against ours
(:func:`neurogel.reproduce.paper_comparison.compare`, computed live, each row with its verdict
and the reason), the drugs (the dose-response of every drug of Table II on both
routes, the verdict rule, the verdict counts and each claim by both routes,
:func:`neurogel.reproduce.paper_comparison.trends.drug_report`), the errata, and the
provenance of the run (version, parameters, solver settings, time taken).  It references no
external file, script or style sheet, so it can be mailed or archived as it is.

Every verdict shown (a row, a cell, a count, a check beside a figure) takes its colour and, in
the legend above each table, its definition from the one table
:data:`neurogel.reproduce.verdicts.VERDICTS`; equations are named by the paper's numbers
(:mod:`neurogel.equations`).

Examples
--------
>>> from neurogel.reproduce.paper_comparison import Comparison
>>> html = render({"figures": {}}, [Comparison("k", "Table I", "x ~ 1", "1", "agree", "")])
>>> html.startswith("<!DOCTYPE html>") and "agree" in html
True
"""

from __future__ import annotations

import base64
import html
import platform
import re
from collections import Counter
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from .._version import __version__
from ..analytic import metamodel
from ..equations import cite_by_number, eq
from ..parameters import PAPER_DEFAULTS
from .paper_comparison import Comparison, cited_figures, paper_figure
from .verdicts import CLAIM_VERDICTS, FAILED, TABLE_VERDICTS, VERDICTS, verdict

__all__ = ["REPORT_NAME", "drug_section", "find_errata", "render", "write_report"]

REPORT_NAME = "report.html"

_STYLE = """
body{font-family:system-ui,sans-serif;max-width:72rem;margin:2rem auto;padding:0 1rem;
color:#222;line-height:1.45}
h1,h2,h3{line-height:1.2} figure{margin:0} img{max-width:100%;border:1px solid #ddd}
.fig{display:grid;grid-template-columns:minmax(0,3fr) minmax(0,2fr);gap:1.2rem;
margin:1.5rem 0;padding-bottom:1rem;border-bottom:1px solid #eee}
.paper{background:#f7f7f4;padding:.6rem .8rem;border-left:3px solid #999}
table{border-collapse:collapse;width:100%;font-size:.9rem}
th,td{border:1px solid #ddd;padding:.3rem .45rem;vertical-align:top;text-align:left}
th{background:#f0f0f0} .missing{background:#eee;color:#555} .muted{color:#666;font-size:.9rem}
code,pre{background:#f4f4f4} pre{padding:.5rem;overflow-x:auto}
table.legend{width:auto;margin:.4rem 0 .8rem} table.legend td{font-size:.85rem}
""" + "".join(f".{v.css}{{background:{v.colour}}}" for v in VERDICTS.values())


def _legend(names: Sequence[str]) -> str:
    """The legend of a table: each verdict ``names`` lists, in its colour, with its meaning."""
    rows = "".join(f"<tr class='{verdict(n).css}'><td><b>{_esc(n)}</b></td>"
                   f"<td>{_esc(verdict(n).definition)}</td></tr>" for n in names)
    return f"<table class='legend'>{rows}</table>"


def find_errata(start: Path | None = None) -> Path | None:
    """The errata the report shows: ``docs/errata.md`` under ``start`` when it is given, else
    the copy the package ships (``neurogel/reproduce/errata.md``, a link to the source
    tree's ``docs/errata.md`` that a built wheel holds as a file); ``None`` when missing."""
    candidate = (Path(start) / "docs" / "errata.md" if start is not None
                 else Path(__file__).with_name("errata.md"))
    return candidate if candidate.is_file() else None


def _holds_for(spans: tuple[tuple[float, float], ...] | None) -> str:
    """The line under a verdict: the doses where the claim holds (none when none tested)."""
    from ..neurite.trends import intervals_text

    return "" if spans is None else "<br>holds for doses " + _esc(intervals_text(spans))


def _esc(text: object) -> str:
    return html.escape(str(text))


def _image(path: Path) -> str:
    if not path.is_file():
        return f"<p class='missing'>image {_esc(path.name)} is missing</p>"
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f"<img alt='{_esc(path.stem)}' src='data:image/png;base64,{data}'>"


def _checks(number: int, rows: Sequence[Comparison]) -> str:
    """The table's rows that cite paper figure ``number``, as links with their verdicts."""
    items = [f"<li class='{verdict(r.verdict).css}'><a href='#row-{i}'>"
             f"{_esc(r.key)}</a>: {_esc(r.verdict)}</li>"
             for i, r in enumerate(rows) if number in cited_figures(r.source)]
    return f"<p><b>Checks:</b></p><ul>{''.join(items)}</ul>" if items else ""


def _figures(manifest: dict[str, Any], outdir: Path, rows: Sequence[Comparison]) -> str:
    parts = ["<h2 id='figures'>Figures</h2>"]
    entries = manifest.get("figures", {})
    if not entries:
        parts.append("<p class='missing'>No figure was drawn in this run.</p>")
    for name, entry in entries.items():
        png = next((f for f in entry.get("files", []) if f.endswith(".png")), f"{name}.png")
        ref = paper_figure(name)
        paper = (f"<div class='paper'><p><b>Paper, Fig. {ref.number}</b> "
                 f"(<code>{_esc(ref.label)}</code>): {_esc(ref.caption)}</p>"
                 f"<p><b>Claim:</b> {_esc(ref.claim)}</p>{_checks(ref.number, rows)}</div>"
                 if ref else
                 "<div class='paper'><p>No figure of the paper corresponds to this one "
                 "(a figure of this package).</p></div>")
        how = ("failed in this run" if entry.get("error") else
               "reused from an earlier run" if entry.get("reused") else "drawn in this run")
        if entry.get("stale"):
            how += " (stale: its inputs have changed since; rerun with --only or --force)"
        picture = (f"<p class='{verdict(FAILED).css}'>drawing failed: {_esc(entry['error'])}</p>"
                   if entry.get("error") else _image(outdir / png))
        parts.append(
            f"<section class='fig' id='{_esc(name)}'><figure>{picture}</figure>"
            f"<div><h3>{_esc(name)}</h3><p><b>Ours:</b> {_esc(entry.get('caption', ''))}</p>"
            f"{paper}<p class='muted'>{how}; {entry.get('seconds', float('nan')):.3g} s to draw"
            f"{'; quick' if entry.get('quick') else ''}</p></div></section>")
    return "\n".join(parts)


def _comparisons(rows: Sequence[Comparison]) -> str:
    counts = Counter(r.verdict for r in rows)
    summary = ", ".join(f"{counts.get(v, 0)} {v}" for v in TABLE_VERDICTS)
    head = ("<h2 id='comparison'>The paper's numbers and trends against ours</h2>"
            f"<p>{len(rows)} rows: {summary}. Our values are computed by the library while this "
            "report is written; the verdicts:</p>" + _legend(TABLE_VERDICTS)
            + "<table><tr><th>quantity</th><th>paper</th><th>ours</th><th>verdict</th>"
            "<th>reason</th></tr>")
    body = "".join(
        f"<tr id='row-{i}' class='{verdict(r.verdict).css}'>"
        f"<td><b>{_esc(r.key)}</b><br>"
        f"<span class='muted'>{_esc(r.source)}</span></td><td>{_esc(r.paper)}</td>"
        f"<td>{_esc(r.ours)}</td><td>{_esc(r.verdict)}</td><td>{_esc(r.reason)}</td></tr>"
        for i, r in enumerate(rows))
    return head + body + "</table>"


def _changes(ds: Any, route: str) -> str:
    import numpy as np

    r = ds.sel(route=route)
    items = [f"{a} &rarr; {b} at dose {d:.4g}" for d, a, b in zip(
        r.change_dose.values, r.change_from.values, r.change_to.values, strict=True)
        if np.isfinite(d)]
    return "; ".join(items) or "none"


def _top(ds: Any, route: str) -> str:
    r = ds.sel(route=route).isel(dose=-1)
    state = str(r.state_name.values)
    if state == "motile":
        return f"motile, {float(r.velocity_um_per_h):.3g} um/h"
    if state == "static":
        return f"static, {float(r.length_um):.3g} um"
    return state


def _cytochalasin(drugs: Any) -> str:
    """The low-cytochalasin collapse of the default neurite, from the computed dose-response."""
    import numpy as np

    from ..neurite.dose_response import treated

    ds = drugs.dose_responses["cytochalasin"].sel(route="full")
    hits = [(float(d), str(b)) for d, b in zip(ds.change_dose.values, ds.change_to.values,
                                                 strict=True) if np.isfinite(d)]
    collapse = next((d for d, b in hits if b == "collapse"), None)
    if collapse is None:
        return "<p>Low cytochalasin does not collapse the default neurite in this build.</p>"
    vp = treated(PAPER_DEFAULTS, ("cytochalasin",), collapse).vp
    p = PAPER_DEFAULTS
    return (f"<p><b>Low cytochalasin collapses the default neurite.</b> Along its dose the "
            f"default neurite stays static, shortening, until dose {collapse:.4g}, where "
            f"v_p = {vp:.4g} and the growth cone's stall load Q_gc = sqrt(a) v_p "
            f"tanh(L/(2 l_c)) falls to Q_mu = {p.Qmu:g} (v_p = Q_mu/(sqrt(a) tanh(L/(2 l_c))) "
            f"= {p.Qmu * p.vp / p.Q_gc:.4g}); at larger "
            "doses it collapses, on both routes (the collapse boundary does not depend on the "
            "axoplasm's model).</p>")


_DRUGS_HEAD = "<h2 id='drugs'>Drugs: dose-response and the verdict rule</h2>"


def drug_section(drugs: Any) -> str:
    """The report's drug section as HTML, from
    :func:`neurogel.reproduce.paper_comparison.trends.drug_report` (a run keeps it in its
    manifest and reuses it while the source is unchanged)."""
    head = _DRUGS_HEAD
    from ..neurite.trends import VERDICT_RULE, verdict_counts
    from ..physical import PAPER_PHYSICAL
    from ..treatments import DRUGS

    v_scale = PAPER_PHYSICAL.scales.velocity.magnitude

    def at(st: Any) -> str:
        return (f"motile at {st.velocity * v_scale:.3g} um/h" if st.state.value == "motile"
                else st.state.value)

    refs = "; ".join(
        f"<b>{_esc(k)}</b>: Qmu = {v.Qmu:.4g}, full model {at(drugs.reference_states[k]['full'])}"
        f", meta-model {at(drugs.reference_states[k]['metamodel'])}"
        for k, v in drugs.references.items())
    refs += (" (the motile reference lowers Qmu until the meta-model, the model of the paper's "
             "Figs. 6-8, moves at the 10 um/h the paper states for its defaults)")
    rule = "".join(f"<li>{_esc(x)}</li>" for x in VERDICT_RULE)
    rows = "".join(
        f"<tr><td><b>{_esc(name)}</b><br><span class='muted'>{_esc(ds.attrs['effects'])}"
        f"</span></td><td>{_changes(ds, 'full')}</td><td>{_changes(ds, 'metamodel')}</td>"
        f"<td>{_esc(_top(ds, 'full'))}</td><td>{_esc(_top(ds, 'metamodel'))}</td></tr>"
        for name, ds in drugs.dose_responses.items())
    dose_table = ("<h3>Dose-response at the defaults</h3><p>Each drug from no dose to "
                  f"its full effect ({len(DRUGS)} drugs of Table II, then the combinations the "
                  "paper discusses, each drug at the same dose); the doses of the changes of "
                  "state are located by root finding on the state-change functions Q_gc - Q_mu "
                  "and Q_gc - Q_s.</p><table><tr><th>regimen</th><th>changes, full model</th>"
                  "<th>changes, meta-model</th><th>at full effect, full model</th>"
                  f"<th>at full effect, meta-model</th></tr>{rows}</table>")
    groups = [(ref, route) for ref in drugs.references for route in ("full", "metamodel")]
    counts = {g: verdict_counts([getattr(c, g[1]) for c in drugs.claims if c.reference == g[0]])
              for g in groups}
    count_rows = "".join(
        f"<tr><td>{_esc(ref)}</td><td>{'full model' if route == 'full' else 'meta-model'}</td>"
        + "".join(f"<td>{counts[(ref, route)][v]}</td>" for v in CLAIM_VERDICTS) + "</tr>"
        for ref, route in groups)
    count_table = ("<h3>Verdict counts</h3>" + _legend(CLAIM_VERDICTS)
                   + "<table><tr><th>reference</th><th>route</th>"
                   + "".join(f"<th class='{verdict(v).css}'>{_esc(v)}</th>"
                             for v in CLAIM_VERDICTS)
                   + f"</tr>{count_rows}</table>")
    claim_rows = "".join(
        f"<tr><td>{_esc(c.claim)}</td><td>{_esc(c.reference)}</td>"
        f"<td class='{verdict(c.full.verdict).css}'>{_esc(c.full.verdict)}"
        f"{_holds_for(c.full.holds_for)}</td>"
        f"<td class='{verdict(c.metamodel.verdict).css}'>{_esc(c.metamodel.verdict)}</td>"
        f"<td>{'yes' if c.agree else 'no'}</td>"
        f"<td>{_esc(c.paper_follows)}</td></tr>" for c in drugs.claims)
    claim_table = ("<h3>Each claim by both routes</h3><p>The paper's text states every trend "
                   "as observed; where the routes differ it follows the one that reproduces "
                   "the claim. Each route's cell has the colour of its verdict.</p>"
                   "<table><tr><th>claim</th><th>reference</th><th>full model"
                   "</th><th>meta-model</th><th>routes agree</th><th>paper's text follows</th>"
                   f"</tr>{claim_rows}</table>")
    return (head + f"<p><b>Verdict rule.</b></p><ol>{rule}</ol><p>Reference points: {refs}."
            "</p>" + _cytochalasin(drugs) + dose_table + count_table + claim_table)


def _errata(errata: Path | None) -> str:
    head = "<h2 id='errata'>Errata</h2>"
    if errata is None or not Path(errata).is_file():
        return head + "<p class='missing'>The errata (docs/errata.md) are not available in this " \
                      "installation.</p>"
    import markdown

    text = cite_by_number(Path(errata).read_text(encoding="utf-8"))
    return head + _demote(markdown.markdown(text, extensions=["tables", "fenced_code"]))


def _demote(fragment: str, by: int = 2) -> str:
    """Lower every heading of an HTML fragment by ``by`` levels (at most h6), so that the
    errata's own title sits under the report's "Errata" heading."""
    return re.sub(r"<(/?)h([1-6])\b",
                  lambda m: f"<{m.group(1)}h{min(int(m.group(2)) + by, 6)}", fragment)


def _solver_defaults() -> dict[str, str]:
    """Default settings of the numerical solvers, read from the solvers themselves."""
    out: dict[str, str] = {}
    try:
        from dataclasses import asdict

        from ..axoplasm import SolverOptions
        from ..axoplasm.collocation import Resolution
    except ImportError:
        return {"solver settings": "not available in this build"}
    out["time-dependent solver defaults"] = _settings(SolverOptions().to_dict())
    out["steady (collocation) solver defaults"] = _settings(asdict(Resolution()))
    return out


def _settings(values: dict[str, object]) -> str:
    return ", ".join(f"{k} = {v}" for k, v in values.items())


def _provenance(manifest: dict[str, Any], seconds: float | None) -> str:
    p = PAPER_DEFAULTS
    items: dict[str, object] = {
        "neurogel version": __version__,
        "written": datetime.now(UTC).isoformat(timespec="seconds"),
        "python / platform": f"{platform.python_version()} / {platform.platform()}",
        "resolution": "quick (reduced)" if manifest.get("quick") else "full",
        f"parameters (defaults: Table I, {eq('non_dim')})": ", ".join(f"{k} = {v:g}" for k, v in
                                                  p.to_dict().items()),
        "meta-model exponents": f"n = {metamodel.PAPER_N:g}, m = {metamodel.PAPER_M:g}",
        "source digest": manifest.get("source_digest", "not recorded"),
        **_solver_defaults(),
    }
    for name, entry in manifest.get("figures", {}).items():
        if entry.get("settings"):
            items[f"solver settings, {name}"] = entry["settings"]
    drawing = sum(e.get("seconds", 0.0) for e in manifest.get("figures", {}).values())
    items["time drawing the figures"] = f"{drawing:.3g} s"
    if seconds is not None:
        items["time taken by this run"] = f"{seconds:.3g} s"
    rows = "".join(f"<tr><th>{_esc(k)}</th><td>{_esc(v)}</td></tr>" for k, v in items.items())
    return f"<h2 id='provenance'>Provenance</h2><table>{rows}</table>"


def render(manifest: dict[str, Any], rows: Sequence[Comparison], outdir: Path | None = None,
           errata: Path | None = None, seconds: float | None = None,
           drugs: str | None = None) -> str:
    """The report as an HTML string.

    Parameters
    ----------
    manifest
        The run's manifest (:mod:`neurogel.reproduce.manifest`): ``figures`` maps names to
        entries with ``caption``, ``files``, ``seconds`` and optionally ``reused``, ``quick``,
        ``settings``.
    rows
        The comparisons (:func:`neurogel.reproduce.paper_comparison.compare`).
    outdir
        Folder holding the figure files (the working directory by default).
    errata
        Path of the errata in Markdown, or ``None``.
    seconds
        Wall time of the whole run, shown in the provenance.
    drugs
        The drug section (:func:`drug_section`), or ``None`` when it was not computed.
    """
    folder = Path(".") if outdir is None else Path(outdir)
    body = "\n".join([
        "<h1>neurogel: reproduction of Recho, Jerusalem &amp; Goriely</h1>",
        "<p><i>Growth, collapse, and stalling in a mechanical model for neurite motility.</i> "
        "Each figure of the paper drawn by this package, beside the paper's caption and claim; "
        "the paper's numbers and trends against ours; the errata; the provenance.</p>",
        "<p><a href='#figures'>Figures</a> · <a href='#comparison'>Paper vs ours</a> · "
        "<a href='#drugs'>Drugs</a> · <a href='#errata'>Errata</a> · "
        "<a href='#provenance'>Provenance</a></p>",
        _figures(manifest, folder, rows), _comparisons(rows),
        drugs if drugs is not None else
        _DRUGS_HEAD + "<p class='missing'>The drug summary was not computed in this run.</p>",
        _errata(errata),
        _provenance(manifest, seconds),
    ])
    return ("<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>"
            "<title>neurogel reproduction report</title>"
            f"<style>{_STYLE}</style></head><body>{body}</body></html>\n")


def write_report(outdir: Path, manifest: dict[str, Any], rows: Sequence[Comparison],
                 errata: Path | None = None, seconds: float | None = None,
                 drugs: str | None = None) -> Path:
    """Write :func:`render` to ``outdir/report.html``; return its path."""
    path = Path(outdir) / REPORT_NAME
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render(manifest, rows, outdir, errata, seconds, drugs), encoding="utf-8")
    return path
