"""Controls of the explorer: Table I ranges, units, the drug registry."""

from __future__ import annotations

import math

import pytest

from neurogel.explorer.controls import (
    DOSE_CONTROLS,
    FORCE_CONTROL,
    PHYSICAL_CONTROLS,
    default_physical,
)
from neurogel.physical import PAPER_PHYSICAL, TABLE_I
from neurogel.treatments import DRUGS


def test_defaults_are_the_typical_values_of_table_i():
    defaults = default_physical()
    for name, si in defaults.items():
        assert si == pytest.approx(getattr(PAPER_PHYSICAL, name).magnitude, rel=1e-12)
    assert set(defaults) == set(PAPER_PHYSICAL.names()) - {"Q"}


@pytest.mark.parametrize("spec", PHYSICAL_CONTROLS, ids=lambda s: s.name)
def test_slider_spans_the_table_i_range(spec):
    entry = TABLE_I[spec.name]
    lo, hi = spec.to_si(spec.start), spec.to_si(spec.end)
    assert lo <= spec.to_si(spec.value) <= hi
    if entry.low < entry.high and math.isfinite(entry.low):
        assert lo == pytest.approx(entry.low, rel=1e-12)
        assert hi == pytest.approx(entry.high, rel=1e-12)
    else:  # single value in Table I (or unmeasured): a range around it
        assert lo < entry.typical < hi
    assert "[" in spec.label and spec.label.endswith("]")  # the unit is shown
    assert spec.from_si(spec.to_si(spec.value)) == pytest.approx(spec.value, rel=1e-15)


def test_one_dose_control_per_registered_drug():
    assert [c.name for c in DOSE_CONTROLS] == list(DRUGS)
    assert all((c.start, c.end, c.value) == (0.0, 1.0, 0.0) for c in DOSE_CONTROLS)
    assert FORCE_CONTROL.start < 0.0 < FORCE_CONTROL.end
