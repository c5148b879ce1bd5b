"""Reproduction of the paper: its figures, the comparison with its numbers and the report.

:mod:`.figures` draws one figure per function, :mod:`.paper_comparison` sets the paper's
statements against values computed here, :mod:`.manifest` records what a run drew so that a
later run reuses it, :mod:`.report` writes ``report.html`` and :mod:`.run` orchestrates
``neurogel reproduce``.
"""
