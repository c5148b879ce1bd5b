"""Figures drawn once per test session at the reduced (``--quick``) resolution."""

from __future__ import annotations

import functools

import pytest

from neurogel.reproduce.figures import FIGURES


@functools.cache
def _draw(name: str):
    return FIGURES[name].make(True)


@pytest.fixture(scope="session")
def quick_figure():
    """``quick_figure(name)``: the registered figure ``name`` drawn quickly, shared by the
    tests that only read it."""
    return _draw
