"""The paper-versus-ours table: every value is computed live, failures are reported."""

from __future__ import annotations

import sys

import pytest

from neurogel import ParameterError
from neurogel.analytic import static_eps0
from neurogel.reproduce import paper_comparison
from neurogel.reproduce.paper_comparison import (
    AGREE,
    DIFFER,
    FAILED,
    NOT_AVAILABLE,
    NOT_TESTABLE,
    compare,
    paper_figure,
)
from neurogel.reproduce.verdicts import TABLE_VERDICTS


@pytest.fixture(scope="module")
def rows():
    return compare()


def test_every_row_has_a_verdict_and_a_reason(rows):
    assert len(rows) >= len(paper_comparison.row_keys())
    assert len({r.key for r in rows}) == len(rows)
    for r in rows:
        assert r.verdict in TABLE_VERDICTS, r
        assert r.paper and r.ours and r.reason, r
        if r.verdict == NOT_AVAILABLE:
            assert r.ours == "not available" and "lacks" in r.reason, r
        if r.verdict == FAILED:
            assert "failed" in r.ours or r.ours.startswith("full model: failed"), r
        if r.verdict == NOT_TESTABLE:
            assert r.ours.startswith("full model: not testable here"), r


def test_closed_form_rows_agree(rows):
    by_key = {r.key: r for r in rows}
    for key in ("stress scale", "Qmu in Pa", "growth-cone stall load", "static threshold Qs0",
                "static length vs load", "meta-model threshold"):
        assert by_key[key].verdict == AGREE, by_key[key]
    assert by_key["large-eps velocity law"].verdict == DIFFER
    assert "eps^0.50" in by_key["large-eps velocity law"].ours


def test_trends_expand_into_one_row_per_check(rows):
    from neurogel.neurite import trends

    trend_rows = {r.key for r in rows if r.key.startswith("trend: ")}
    keys = [c.key for c in trends.TRENDS] + ["towing"]
    assert trend_rows == {f"trend: {k} ({ref})" for k in keys for ref in trends.reference_points()}


def test_values_follow_the_library_not_a_table(monkeypatch):
    """Changing the library's closed form changes the row: nothing is stored."""
    monkeypatch.setattr(static_eps0, "threshold", lambda p: 0.06)
    row, = compare(keys=["static threshold Qs0"])
    assert "Qs0 = 0.06" in row.ours and row.verdict == DIFFER


def test_missing_module_reads_not_available(monkeypatch):
    monkeypatch.setitem(sys.modules, "neurogel.axoplasm.steady", None)
    row, = compare(keys=["full-model threshold"])
    assert row.verdict == NOT_AVAILABLE and "lacks" in row.reason


def test_failed_computation_reads_failed(monkeypatch):
    def broken(p):
        raise RuntimeError("boom")

    monkeypatch.setattr(static_eps0, "threshold", broken)
    row, = compare(keys=["static threshold Qs0"])
    assert row.verdict == FAILED and "RuntimeError: boom" in row.reason


def test_progress_is_called_per_row_and_unknown_keys_raise():
    seen = []
    compare(keys=["stress scale", "time scale"], progress=seen.append)
    assert seen == ["stress scale", "time scale"]
    with pytest.raises(ParameterError, match="keys"):
        compare(keys=["no such row"])


def test_paper_figures_3_to_8_are_described():
    assert [paper_figure(f"fig{n}").number for n in range(3, 9)] == list(range(3, 9))
    assert paper_figure("fig5b").label == "fig:phasediag"
    assert paper_figure("fig9") is None and paper_figure("convergence") is None
