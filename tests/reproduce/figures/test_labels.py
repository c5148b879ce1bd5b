"""No text of a reproduced figure covers another: checked on every registered figure drawn
as ``neurogel reproduce --quick`` draws it, and the checker itself on known cases."""

from __future__ import annotations

import pytest
from matplotlib.figure import Figure

from neurogel.plotting import drop_overlapping, overlapping_texts
from neurogel.reproduce.figures import FIGURES


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_no_text_overlaps_another(name, quick_figure):
    fig = quick_figure(name)
    assert overlapping_texts(fig) == []


def test_checker_sees_an_overlap_and_the_rule_removes_it():
    fig = Figure(figsize=(3, 2))
    ax = fig.subplots()
    ax.text(0.5, 0.5, "first label", transform=ax.transAxes)
    extra = ax.text(0.52, 0.5, "second label", transform=ax.transAxes)
    ax.text(0.1, 0.1, "apart", transform=ax.transAxes)
    assert overlapping_texts(fig) == [("first label", "second label")]
    assert drop_overlapping(fig, [extra]) == 1
    assert overlapping_texts(fig) == []


def test_ticks_outside_the_view_are_not_counted():
    fig = Figure(figsize=(3, 2))
    ax = fig.subplots()
    ax.plot([0, 1], [0, 1])
    ax.set_xticks([-5.0, 0.0, 1.0, 7.0])
    ax.set_xlim(0, 1)
    assert overlapping_texts(fig) == []
