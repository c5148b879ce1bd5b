"""The paper's equation numbers, by the LaTeX labels the package's docstrings cite.

The docstrings cite equations by their labels in the paper's LaTeX source
(``Eq. eq_integ_length``); what a reader sees (the report, figure captions) names them by the
numbers the paper prints.  :data:`EQUATION_NUMBERS` is the one mapping between the two.  It is
the numbering LaTeX gives the source (REVTeX): the numbered display environments in source
order, one number per ``equation`` and one per row of an ``eqnarray`` not marked
``\\nonumber`` (a label on such a row takes the next number); starred environments and
``$$ ... $$`` are not numbered; after ``\\appendix`` each section restarts the count with its
letter (Appendix A has no numbered display, Appendix B's are B1-B6).  The derivation from the
source is checked in the tests.

Examples
--------
>>> eq("eq_integ_length")
'Eq. (21)'
>>> eq("eq_integ_length", "eq_thresh_static")
'Eqs. (21), (22)'
>>> eq("Model_final_sim_nd", row=2)
'Eq. (16)_2'
>>> cite_by_number("the root of Eq. eq_integ_length; Eqs. contra_phase and expan_phase")
'the root of Eq. (21); Eqs. (23) and (24)'
"""

from __future__ import annotations

import re

__all__ = ["EQUATION_NUMBERS", "equation_number", "eq", "cite_by_number"]

#: The paper's equation number of each label of its LaTeX source.
EQUATION_NUMBERS: dict[str, str] = {
    "massbal": "1", "sourceterm": "2", "noflux": "3",
    # Eq. (4), the boundary condition at the soma, has no label.
    "forcebalmicro": "5", "forcebalcor": "6", "behavmicro": "7", "behavcor": "8",
    "mot_bal": "9", "Model_final": "10", "Model_final_BC": "11", "Stefan_condition": "12",
    "Model_final_sim": "13", "Model_final_BC_sim": "14", "non_dim": "15",
    "Model_final_sim_nd": "16", "Model_final_BC_sim_nd": "17", "Stefan_condition_nd": "18",
    "static_syst": "19", "static_density": "20", "eq_integ_length": "21",
    "eq_thresh_static": "22", "contra_phase": "23", "expan_phase": "24",
    "simplified_front": "25", "finite_length": "26", "velocity_neurite_simplified": "27",
    "Force_bal_gc": "28", "bc_gc": "29", "behav_law_gc": "30", "fixed_length": "31",
    "stress_gc": "32", "velocity_cone": "33", "finite_length_axon": "34",
    "velocity_total_neurite": "35",
    "eq:def:y": "B1", "eq:evol:matter": "B2", "eq:evol:momentum": "B3",
    "eq:BC:evol:0": "B4", "eq:BC:evol:1:v": "B5", "eq:BC:evol:1:sigma": "B6",
}


def equation_number(label: str) -> str:
    """The paper's number of the equation labelled ``label``; ``KeyError`` for an unknown
    label (a citation of an equation the paper does not have)."""
    try:
        return EQUATION_NUMBERS[label]
    except KeyError:
        raise KeyError(f"the paper has no equation labelled {label!r}") from None


def eq(*labels: str, row: int | None = None) -> str:
    """The citation a reader sees: ``"Eq. (21)"``, ``"Eqs. (21), (22)"``, or with ``row``
    the row of a system (``"Eq. (16)_2"``)."""
    if not labels:
        raise ValueError("eq() needs at least one label")
    numbers = ", ".join(f"({equation_number(x)})" for x in labels)
    suffix = f"_{row}" if row is not None else ""
    return f"{'Eqs.' if len(labels) > 1 else 'Eq.'} {numbers}{suffix}"


_LABEL = re.compile(r"`?([A-Za-z][A-Za-z0-9_:]*)`?")
_CITATION = re.compile(r"\b(Eqs?)\.(\s+)")
_JOIN = re.compile(r",?\s+and\s+|,\s*")


def _number(label: str) -> str | None:
    """``(21)`` for ``eq_integ_length``, ``(16)_2`` for ``Model_final_sim_nd_2``; ``None``
    when the word is no label of the paper."""
    if label in EQUATION_NUMBERS:
        return f"({EQUATION_NUMBERS[label]})"
    stem, _, row = label.rpartition("_")
    if stem in EQUATION_NUMBERS and row.isdigit():
        return f"({EQUATION_NUMBERS[stem]})_{row}"
    return None


def cite_by_number(text: str) -> str:
    """``text`` with every citation of an equation by its label (``Eq. eq_integ_length``,
    ``Eqs. contra_phase and expan_phase``, ``Eq. Model_final_sim_nd_2``) replaced by the
    paper's numbers; the labels are read up to the first word that is no label of the paper
    (``Eqs. finite_length, the threshold`` cites one equation)."""
    out, pos = [], 0
    for m in _CITATION.finditer(text):
        if m.start() < pos:
            continue
        cited, end = [], m.end()
        while (label := _LABEL.match(text, end)) and (number := _number(label.group(1))):
            cited.append(number)
            end = label.end()
            join = _JOIN.match(text, end)
            nxt = _LABEL.match(text, join.end()) if join else None
            if not (nxt and _number(nxt.group(1))):
                break
            cited.append(join.group(0))
            end = join.end()
        if cited:
            out += [text[pos:m.start()], m.group(1), ".", m.group(2), *cited]
            pos = end
    return "".join(out) + text[pos:]
