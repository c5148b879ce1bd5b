"""Shared test configuration: floating-point errors raise, figures use the Agg backend."""

from __future__ import annotations

import os

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

#: True when the full (slow) numerical checks are requested; otherwise they run reduced.
FULL = os.environ.get("NEUROGEL_FULL_TESTS", "0") == "1"


@pytest.fixture(autouse=True)
def _raise_on_fp_errors(request: pytest.FixtureRequest):
    """Turn numpy division, overflow and invalid-value warnings into errors (underflow is
    harmless and ignored), except for tests marked ``fp_lenient``."""
    if request.node.get_closest_marker("fp_lenient"):
        yield
        return
    with np.errstate(divide="raise", over="raise", invalid="raise", under="ignore"):
        yield


@pytest.fixture
def collocation_calls(monkeypatch: pytest.MonkeyPatch):
    """Counts of the steady collocation's work: ``count("factorise", "residual")`` wraps
    those methods of :class:`neurogel.axoplasm.collocation.SteadySystem` for the test and
    returns the dict of their calls so far (cost counters, not timings)."""
    from neurogel.axoplasm.collocation import SteadySystem

    def count(*names: str) -> dict[str, int]:
        calls = dict.fromkeys(names, 0)
        for name in names:
            method = getattr(SteadySystem, name)

            def counted(self, z, method=method, name=name):
                calls[name] += 1
                return method(self, z)

            monkeypatch.setattr(SteadySystem, name, counted)
        return calls

    return count


@pytest.fixture
def rng() -> np.random.Generator:
    """A seeded generator so that random tests are reproducible."""
    return np.random.default_rng(20161214)


@pytest.fixture
def paper_text_params(tmp_path):
    """A ``--params`` file holding :data:`neurogel.parameters.PAPER_TEXT`, the paper's rounded
    point (vp = 0.14, L >> 2 l_c) at which the CLI's reference numbers were taken."""
    from neurogel.parameters import PAPER_TEXT

    path = tmp_path / "paper_text.toml"
    PAPER_TEXT.to_file(path)
    return str(path)
