"""Observation files: a good file is read; every kind of malformed file is named clearly."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.parameters import ParameterError
from neurogel.uq.observations import read_observations


def _write(tmp_path, text):
    path = tmp_path / "obs.csv"
    path.write_text(text)
    return path


def test_a_good_file_is_read(tmp_path):
    path = _write(tmp_path, "# towing data\nobservable,force_pN,value,sigma\n"
                            "velocity,40,12.0,1.5\nlength,1.0,0.2,0.02\nneurite_velocity,,10,2\n")
    obs = read_observations(path)
    assert obs.observable == ("velocity", "length", "neurite_velocity")
    assert obs.has_sigma and obs.units == ("um/h", "um", "um/h")
    np.testing.assert_array_equal(obs.value, [12.0, 0.2, 10.0])
    assert np.isnan(obs.force_pN[2])


def test_sigma_column_is_optional(tmp_path):
    obs = read_observations(_write(tmp_path, "observable,force_pN,value\nvelocity,40,12\n"))
    assert not obs.has_sigma and obs.sigma.tolist() == [1.0]


@pytest.mark.parametrize(("text", "match"), [
    ("observable,force_pN\nvelocity,40\n", r"lacks column\(s\) \['value'\]"),
    ("observable,value,colour\nvelocity,1,red\n", "unknown column"),
    ("observable,force_pN,value\n", "has no rows"),
    ("observable,force_pN,value\nvelocity,forty,12\n", "data row 1: column 'force_pN' must be a"),
    ("observable,force_pN,value\nspeed,40,12\n", "unknown observable 'speed'"),
    ("observable,force_pN,value\nvelocity,,12\n", "needs a finite force_pN"),
    ("observable,force_pN,value,sigma\nvelocity,40,12,0\n", "sigma must be finite and > 0"),
    ("observable,force_pN,value,sigma\nvelocity,40,12,\n", "column 'sigma' is empty"),
    ("observable,force_pN,value\nvelocity,40,\n", "column 'value' is empty"),
    ("observable,force_pN,value\nvelocity,40,12,3\n", "more fields than the header"),
])
def test_malformed_files_are_refused_with_a_clear_message(tmp_path, text, match):
    with pytest.raises(ParameterError, match=match):
        read_observations(_write(tmp_path, text))


def test_missing_file(tmp_path):
    with pytest.raises(ParameterError, match="does not exist"):
        read_observations(tmp_path / "none.csv")
