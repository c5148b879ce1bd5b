"""The rules results.py owns: the state rule, the state codes and the result base."""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
import pkgutil

import numpy as np
import pytest

import neurogel
from neurogel.analytic.neurite import NeuriteState, neurite_state_metamodel
from neurogel.parameters import PAPER_DEFAULTS
from neurogel.physical import PhysicalParameters
from neurogel.results import (
    STATE_CODES,
    STATE_NAMES,
    SolverResult,
    State,
    Status,
    bistable,
    classify,
    state_of_code,
    threshold_bounds,
)
from neurogel.routes import Threshold


def test_the_state_rule_at_and_between_the_loads():
    Q_mu, Q_s = 0.03, 0.055
    assert classify(Q_mu, Q_s, -1.0) is State.COLLAPSE
    assert classify(Q_mu, Q_s, Q_mu) is State.COLLAPSE  # Q <= Q_mu collapses
    assert classify(Q_mu, Q_s, np.nextafter(Q_mu, 1.0)) is State.STATIC
    assert classify(Q_mu, Q_s, np.nextafter(Q_s, 0.0)) is State.STATIC
    assert classify(Q_mu, Q_s, Q_s) is State.MOTILE  # Q >= Q_s moves
    assert classify(Q_mu, math.inf, 1e9) is State.STATIC


def test_the_state_rule_when_the_static_state_is_unstable():
    """Q_s < Q_mu (Qc < Qmu): collapse up to Q_s, motile above it, bistable in between."""
    Q_mu, Q_s = 0.05, 0.0466
    assert classify(Q_mu, Q_s, 0.0) is State.COLLAPSE
    assert classify(Q_mu, Q_s, Q_s) is State.COLLAPSE  # V(Q_s) = 0: no motion
    assert classify(Q_mu, Q_s, np.nextafter(Q_s, 1.0)) is State.MOTILE
    assert classify(Q_mu, Q_s, Q_mu) is State.MOTILE
    assert classify(Q_mu, Q_s, 1.0) is State.MOTILE
    assert bistable(Q_mu, Q_s, np.nextafter(Q_s, 1.0)) and bistable(Q_mu, Q_s, 0.049)
    assert not bistable(Q_mu, Q_s, Q_mu) and not bistable(Q_mu, Q_s, Q_s)
    assert not bistable(0.03, 0.055, 0.04)
    assert classify(0.05, 0.05, 0.05) is State.COLLAPSE  # Qc = Qmu: no static window


@pytest.mark.parametrize("Q_mu,Q_s", [(0.03, 0.055), (0.05, 0.0466), (-0.1, -0.05)])
def test_near_the_threshold_the_rule_is_undecided_within_tol_only(Q_mu, Q_s):
    tol = 1e-9
    for gap in (0.0, 0.5 * tol, -0.5 * tol, tol, -tol):
        assert classify(Q_mu, Q_s, Q_s + gap, tol) is State.UNDECIDED
    for gap in (2 * tol, -2 * tol):
        assert classify(Q_mu, Q_s, Q_s + gap, tol) is classify(Q_mu, Q_s, Q_s + gap)
        assert classify(Q_mu, Q_s, Q_s + gap) is not State.UNDECIDED


def test_the_threshold_lies_between_qmu_and_qc():
    assert threshold_bounds(0.03, 0.3) == (0.03, 0.3)
    assert threshold_bounds(0.05, 0.01) == (0.01, 0.05)


def test_one_table_of_state_codes():
    assert sorted(STATE_CODES.values()) == list(range(len(State)))  # bincount-ready
    assert set(STATE_CODES) == set(State)
    for state, code in STATE_CODES.items():
        assert state_of_code(code) is state and STATE_NAMES[code] == state.value


@pytest.mark.parametrize("status", list(Status))
def test_success_is_a_non_negative_status(status):
    assert Threshold(0.05, status, "m").success is (status >= 0)


def test_physical_values_use_the_scales_of_eq_non_dim():
    s = neurite_state_metamodel(PAPER_DEFAULTS)
    scales = PhysicalParameters(E="250 Pa").scales
    out = s.physical_values(scales)
    assert out["length_um"] == pytest.approx(s.length * scales.length.to("um").magnitude,
                                             rel=1e-14)
    assert out["Q_gc_Pa"] == pytest.approx(250.0 * s.Q_gc, rel=1e-14)
    assert out["Q_gc_pN"] == pytest.approx(scales.force(s.Q_gc).to("pN").magnitude, rel=1e-14)
    assert out["velocity_um_per_h"] == 0.0
    nan = NeuriteState(State.FAILED, math.nan, math.nan, 0.03, math.nan, 0.04, math.nan, "x")
    assert set(nan.physical_values()) == {"Q_mu_Pa", "Q_mu_pN", "Q_gc_Pa", "Q_gc_pN"}


def _package_classes():
    for info in pkgutil.walk_packages(neurogel.__path__, "neurogel."):
        try:
            module = importlib.import_module(info.name)
        except ImportError:  # an optional extra (explorer, uq) that is not installed
            continue
        for _, cls in inspect.getmembers(module, inspect.isclass):
            if cls.__module__ == info.name and dataclasses.is_dataclass(cls):
                yield cls


def test_every_result_with_a_status_uses_the_result_base():
    """A dataclass with ``status`` and ``message`` fields is a result: it must get
    ``success`` (and its physical values) from :class:`SolverResult`, not write its own."""
    results = [cls for cls in _package_classes()
               if {"status", "message"} <= {f.name for f in dataclasses.fields(cls)}]
    assert len(results) > 20
    assert [c.__qualname__ for c in results if not issubclass(c, SolverResult)] == []
    assert [c.__qualname__ for c in results if "success" in vars(c)] == []
