"""The HTML reproduction report: self-contained, complete, and reusing earlier work."""

from __future__ import annotations

import base64
import json
import re
from pathlib import Path

from typer.testing import CliRunner

from neurogel.cli.main import app
from neurogel.reproduce import manifest as mf
from neurogel.reproduce.paper_comparison import Comparison
from neurogel.reproduce.report import (
    REPORT_NAME,
    drug_section,
    find_errata,
    render,
    write_report,
)
from neurogel.reproduce.verdicts import (
    CLAIM_VERDICTS,
    NOT_REPRODUCED,
    REPRODUCED,
    TABLE_VERDICTS,
    VERDICTS,
)

PNG = (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x00\x01\x00\x00\x00\x01\x08\x06\x00"
       b"\x00\x00\x1f\x15\xc4\x89\x00\x00\x00\rIDATx\x9cc\xf8\xff\xff?\x00\x05\xfe\x02\xfe"
       b"\xa7V\xbd\xfa\x00\x00\x00\x00IEND\xaeB`\x82")
ROWS = [Comparison("Qs0", "Fig. 4, Eq. (22)", "0.0548", "0.0548", "agree", "exact"),
        Comparison("V", "Sec. IV.B", "10 um/h", "static", "differ", "an erratum"),
        Comparison("Q_s", "Fig. 5", "Qmu < Q_s", "not available", "not available", "lacks"),
        Comparison("trend: rescue", "Fig. 6", "rescues", "full model: not testable here",
                   "not testable here", "starts motile"),
        Comparison("Q_s full", "Fig. 5", "Qmu < Q_s", "solver failed", "failed", "diverged")]


def _external_references(html: str) -> list[str]:
    return re.findall(r"""(?:src|href)\s*=\s*['"](?!data:|#)([^'"]+)""", html)


def test_render_embeds_figures_and_pairs_them_with_the_paper(tmp_path):
    (tmp_path / "fig4.png").write_bytes(PNG)
    (tmp_path / "extra.png").write_bytes(PNG)
    errata = tmp_path / "errata.md"
    errata.write_text("# Errata\n\n| formula | fix |\n|---|---|\n| simplified_front | 1/sqrt |\n")
    manifest = {"quick": True, "figures": {
        "fig4": {"caption": "ours four", "files": ["fig4.png"], "seconds": 1.5},
        "extra": {"caption": "a check", "files": ["extra.png"], "seconds": 0.1,
                  "reused": True, "settings": "n = 200"}}}
    path = write_report(tmp_path, manifest, ROWS, errata, seconds=3.0)
    html = path.read_text()
    assert path.name == REPORT_NAME
    assert _external_references(html) == [], "the report must be self-contained"
    assert "<script" not in html and "<link" not in html
    images = re.findall(r"data:image/png;base64,([A-Za-z0-9+/=]+)", html)
    assert len(images) == 2 and all(base64.b64decode(i) == PNG for i in images)
    assert "fig:lengthstatic" in html and "ours four" in html      # paper's caption beside ours
    assert "No figure of the paper corresponds" in html and "reused" in html
    assert "<table>" in html and "simplified_front" in html         # errata rendered as HTML
    assert "<h3>Errata</h3>" in html, "the errata's title sits under the report's heading"
    assert "n = 200" in html and "3 s" in html                      # provenance
    assert ("5 rows: 1 agree, 1 differ, 1 not testable here, 1 failed, 1 not available"
            in html)
    assert "<a href='#row-0'>Qs0</a>: agree" in html, "fig4 links the rows that cite Fig. 4"
    for r in ROWS:   # each row in its verdict's class, which has its verdict's colour
        v = VERDICTS[r.verdict]
        assert re.search(f"<tr id='row-\\d+' class='{v.css}'><td><b>{re.escape(r.key)}", html)
        assert f".{v.css}{{background:{v.colour}}}" in html


def test_missing_image_and_errata_are_reported_not_hidden(tmp_path):
    html = render({"figures": {"fig3": {"caption": "c", "files": ["fig3.png"],
                                        "seconds": 1.0}}}, ROWS, tmp_path, None)
    assert "fig3.png is missing" in html
    assert "errata (docs/errata.md) are not available" in html


def test_find_errata_looks_in_the_working_tree(tmp_path):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "errata.md").write_text("# E\n")
    assert find_errata(tmp_path) == tmp_path / "docs" / "errata.md"
    assert find_errata(tmp_path / "elsewhere") is None


def test_the_package_ships_the_errata_of_the_docs():
    """The report of an installed package (a wheel, no source tree) still has its errata."""
    shipped = find_errata()
    docs = Path(__file__).parents[2] / "docs" / "errata.md"
    assert shipped is not None and shipped.read_text() == docs.read_text()


def test_reproduce_writes_the_report_and_reuses_unchanged_figures(tmp_path, stable_sources):
    runner = CliRunner()
    args = ["reproduce", "--quick", "--only", "fig3", "--out-dir", str(tmp_path)]
    first = runner.invoke(app, args)
    assert first.exit_code == 0, first.output
    assert "wrote 1 figure(s), reused 0" in first.output
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    entry = manifest["figures"]["fig3"]
    assert entry["key"] == mf.figure_key("fig3", entry["caption"], True, "pinned")
    rows = manifest["comparisons"]["rows"]
    assert rows and all(r["verdict"] in ("agree", "differ", "not available") for r in rows)
    html = (tmp_path / REPORT_NAME).read_text()
    assert "fig:Scheme_VQ" in html and "data:image/png;base64," in html

    assert stable_sources == [21] and "<h2 id='drugs'>pinned</h2>" in html

    png_time = (tmp_path / "fig3.png").stat().st_mtime_ns
    second = runner.invoke(app, args)
    assert second.exit_code == 0 and "wrote 0 figure(s), reused 1" in second.output
    assert stable_sources == [21], "an unchanged source reuses the drug section"
    assert (tmp_path / "fig3.png").stat().st_mtime_ns == png_time
    assert json.loads((tmp_path / "manifest.json").read_text())["figures"]["fig3"]["reused"]

    forced = runner.invoke(app, args + ["--force"])
    assert forced.exit_code == 0 and "wrote 1 figure(s), reused 0" in forced.output

    full = runner.invoke(app, ["reproduce", "--only", "fig3", "--out-dir", str(tmp_path)])
    assert "wrote 1 figure(s)" in full.output, "changing --quick must redraw"

    other = runner.invoke(app, ["reproduce", "--only", "fig4", "--quick",
                                "--out-dir", str(tmp_path)])
    assert other.exit_code == 0, other.output
    kept = json.loads((tmp_path / "manifest.json").read_text())["figures"]
    assert set(kept) == {"fig3", "fig4"}
    assert kept["fig3"]["reused"] and kept["fig3"]["stale"], "fig3 was drawn without --quick"
    assert "stale: its inputs have changed" in (tmp_path / REPORT_NAME).read_text()


def test_a_failing_figure_is_reported_and_fails_the_command(tmp_path, stable_sources,
                                                            monkeypatch):
    from neurogel.reproduce.figures import FIGURES
    from neurogel.reproduce.figures.registry import FigureSpec

    def broken(quick: bool):
        raise RuntimeError("solver diverged")

    monkeypatch.setitem(FIGURES, "fig9", FigureSpec("fig9", "a broken figure", broken))
    result = CliRunner().invoke(app, ["reproduce", "--quick", "--only", "fig9",
                                      "--out-dir", str(tmp_path)])
    assert result.exit_code == 1
    entry = json.loads((tmp_path / "manifest.json").read_text())["figures"]["fig9"]
    assert entry["error"] == "RuntimeError: solver diverged" and entry["files"] == []
    html = (tmp_path / REPORT_NAME).read_text()
    assert "drawing failed: RuntimeError: solver diverged" in html
    assert "failed in this run" in html


def test_drug_section_follows_the_computed_values():
    from neurogel.neurite.dose_response import dose_response
    from neurogel.neurite.trends import compare_routes_on_claims, reference_points
    from neurogel.neurite.whole import neurite_state
    from neurogel.reproduce.paper_comparison.trends import DrugReport

    refs = reference_points()
    drugs = DrugReport(
        {"cytochalasin": dose_response("cytochalasin", doses=[0.0, 0.5, 1.0])},
        tuple(compare_routes_on_claims(keys=["cytochalasin low"], n_doses=3)), refs,
        {k: {r: neurite_state(p, r) for r in ("full", "metamodel")} for k, p in refs.items()})
    page = render({"figures": {}}, [], drugs=drug_section(drugs))
    assert "Low cytochalasin collapses the default neurite" in page
    dose = float(drugs.dose_responses["cytochalasin"].change_dose.sel(route="full")[0])
    assert f"until dose {dose:.4g}" in page and f"static &rarr; collapse at dose {dose:.4g}" in page
    assert "not testable here" in page and "Verdict counts" in page
    assert f"Qmu = {refs['motile reference'].Qmu:.4g}, full model motile at" in page
    assert "not computed in this run" in render({"figures": {}}, [])


def test_one_vocabulary_one_definition_each():
    """Each verdict has one definition and one colour; the legend above the table gives every
    verdict a row can have, each with its definition, in its colour; the words that mean
    different things are kept apart."""
    html = render({"figures": {}}, ROWS)
    assert len({v.definition for v in VERDICTS.values()}) == len(VERDICTS)
    for name in TABLE_VERDICTS:
        v = VERDICTS[name]
        assert html.count(f"<tr class='{v.css}'><td><b>{name}</b></td>"
                          f"<td>{v.definition}</td></tr>".replace("'s", "&#x27;s")) == 1
    assert VERDICTS["not testable here"].definition != VERDICTS["not available"].definition
    assert "computation not available in this build" not in html


def test_claim_cells_are_coloured_by_their_verdict_never_by_route_agreement(monkeypatch):
    """Both routes "not reproduced": the routes agree, yet nothing of the row is green."""
    from types import SimpleNamespace

    from neurogel.reproduce import report

    def outcome(v):
        return SimpleNamespace(verdict=v, holds_for=None)

    claims = [SimpleNamespace(claim=f"claim {k}", reference="paper defaults", full=outcome(f),
                              metamodel=outcome(m), agree=f == m, paper_follows="neither")
              for k, (f, m) in enumerate([(NOT_REPRODUCED, NOT_REPRODUCED),
                                          (REPRODUCED, NOT_REPRODUCED)])]
    drugs = SimpleNamespace(dose_responses={}, claims=claims, references={},
                            reference_states={})
    monkeypatch.setattr(report, "_cytochalasin", lambda d: "")
    page = report.drug_section(drugs)
    rows = re.findall(r"<tr><td>claim \d.*?</tr>", page)
    assert len(rows) == 2
    green = VERDICTS[REPRODUCED].css
    assert green not in rows[0] and rows[0].count(VERDICTS[NOT_REPRODUCED].css) == 2
    assert rows[1].count(green) == 1 and rows[1].count(VERDICTS[NOT_REPRODUCED].css) == 1
    for name in CLAIM_VERDICTS:
        assert f"<th class='{VERDICTS[name].css}'>{name}</th>" in page


def test_the_report_names_equations_by_number():
    """The errata (which the docs write with the LaTeX labels) and the table's rows appear
    with the paper's equation numbers."""
    docs = Path(__file__).parents[2] / "docs" / "errata.md"
    html = render({"figures": {}}, ROWS, errata=docs)
    assert re.findall(r"Eqs?\. (?![(\d])[A-Za-z_:`]+", html) == []
    assert "Eq. (21)" in html and "eq_integ_length" not in html
