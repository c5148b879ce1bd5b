"""The equation numbers are those LaTeX gives the paper's source, and the report and the figure
captions name equations by them, never by a LaTeX label."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from neurogel.equations import EQUATION_NUMBERS, eq, equation_number

SKELETON = Path(__file__).with_name("data") / "paper_equations.tex"
_ENVS = ("equation", "eqnarray", "align", "gather", "multline")
_TOKEN = re.compile(r"\\appendix\b|\\section\*?\{|\\begin\{(" + "|".join(_ENVS) + r")(\*?)\}")


def number_equations(tex: str) -> dict[str, str]:
    """Label -> number as LaTeX (REVTeX) numbers a source: one number per numbered display,
    one per row of a multi-row environment unless the row says ``\\nonumber`` (a label on such
    a row takes the next number), none for starred environments; after ``\\appendix`` each
    section restarts the count behind its letter."""
    out: dict[str, str] = {}
    n, prefix, appendix, letter = 0, "", False, 0
    for m in _TOKEN.finditer(tex):
        if m.group(0) == r"\appendix":
            appendix = True
            continue
        if m.group(0).startswith(r"\section"):
            if appendix:
                letter, n = letter + 1, 0
                prefix = chr(ord("A") + letter - 1)
            continue
        env, star = m.group(1), m.group(2)
        body = tex[m.end():tex.index(rf"\end{{{env}{star}}}", m.end())]
        if star:
            continue
        rows = body.split(r"\\") if env in ("eqnarray", "align", "gather") else [body]
        for row in rows:
            numbered = not re.search(r"\\nonumber|\\notag", row)
            n += numbered
            for label in re.findall(r"\\label\{([^}]*)\}", row):
                out[label] = f"{prefix}{n + (not numbered)}"
    return out


def test_numbering_rule_on_known_cases():
    tex = (r"\begin{equation}\label{a}\end{equation}\begin{equation}\end{equation}"
           r"\begin{eqnarray}\label{b}\nonumber \\ \nonumber \\ \end{eqnarray}"
           r"\begin{multline*}\end{multline*}\begin{eqnarray}\label{c}\\ \label{d}\end{eqnarray}"
           r"\appendix\section{A}\section{B}\begin{equation}\label{e}\end{equation}")
    assert number_equations(tex) == {"a": "1", "b": "3", "c": "4", "d": "5", "e": "B1"}


def test_the_mapping_is_the_numbering_of_the_paper_source():
    derived = number_equations(SKELETON.read_text())
    assert derived == EQUATION_NUMBERS
    assert derived["eq_integ_length"] == "21" and derived["velocity_cone"] == "33"


def test_citations():
    assert eq("non_dim") == "Eq. (15)"
    assert eq("eq_integ_length", "eq_thresh_static") == "Eqs. (21), (22)"
    with pytest.raises(KeyError, match="no equation labelled"):
        equation_number("eq_nonexistent")


def _label_citation(text: str) -> list[str]:
    """Citations by a LaTeX label: ``Eq. label`` or ``Eqs. label, label``."""
    return re.findall(r"Eqs?\. (?![(\d])[A-Za-z_:]+", text)


def test_no_caption_or_table_row_names_an_equation_by_its_label():
    from neurogel.reproduce.figures import FIGURES
    from neurogel.reproduce.paper_comparison import PAPER_FIGURES, ROWS

    texts = [spec.caption for spec in FIGURES.values()]
    texts += [f.caption + f.claim for f in PAPER_FIGURES.values()]
    texts += [source + paper for source, paper, _ in ROWS.values()]
    assert [t for t in texts if _label_citation(t)] == []
    assert "Eq. (21)" in FIGURES["fig4"].caption
