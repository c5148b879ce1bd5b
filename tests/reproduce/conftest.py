"""Fixtures of the reproduction tests."""

from __future__ import annotations

import pytest

from neurogel.reproduce import manifest as mf
from neurogel.reproduce import paper_comparison, report
from neurogel.reproduce.paper_comparison import trends as trends_rows


@pytest.fixture
def stable_sources(monkeypatch):
    """Other code may change while the tests run: pin the source digest.  The table itself is
    tested in test_paper_comparison.py; here two of its rows stand for all of them."""
    monkeypatch.setattr(mf, "source_digest", lambda package_dir=None: "pinned")
    full = paper_comparison.compare
    monkeypatch.setattr(paper_comparison, "compare", lambda keys=None, progress=None: full(
        keys=["stress scale", "static threshold Qs0"], progress=progress))
    drug_runs = []  # the drug section is tested below; here it stands in, counting its runs
    monkeypatch.setattr(trends_rows, "drug_report", lambda n_doses: drug_runs.append(n_doses))
    monkeypatch.setattr(report, "drug_section", lambda drugs: "<h2 id='drugs'>pinned</h2>")
    return drug_runs
