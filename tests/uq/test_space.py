"""Parameter spaces: ranges, distributions, seeded samples and the zeta_mu tie."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.parameters import ParameterError
from neurogel.physical import TABLE_I, PhysicalParameters
from neurogel.uq.space import ParameterSpace, Range, parse_range


def test_table_i_space_covers_the_measured_ranges():
    space = ParameterSpace.table_i()
    assert space.names == ("E", "E_tau", "zeta_c", "chi_cbar", "L")
    for r in space.ranges:
        assert (r.low, r.high) == (TABLE_I[r.name].low, TABLE_I[r.name].high)


@pytest.mark.parametrize("method", ["random", "sobol", "lhs"])
def test_samples_are_reproducible_and_inside_the_ranges(method):
    space = ParameterSpace.table_i(distribution="log-uniform")
    X = space.sample(64, seed=7, method=method)
    assert np.array_equal(X, space.sample(64, seed=7, method=method))
    assert not np.array_equal(X, space.sample(64, seed=8, method=method))
    for j, r in enumerate(space.ranges):
        assert np.all((X[:, j] >= r.low) & (X[:, j] <= r.high))


def test_log_uniform_is_uniform_in_the_logarithm(rng):
    r = Range.from_si("zeta_c", 1e14, 1e16, "log-uniform")
    x = r.from_unit(rng.random(20000))
    # the median of a log-uniform law is the geometric mean of the ends
    assert np.median(np.log10(x)) == pytest.approx(15.0, abs=0.03)
    assert np.allclose(r.to_unit(r.from_unit(np.linspace(0, 1, 5))), np.linspace(0, 1, 5))


def test_zeta_mu_follows_zeta_c_unless_sampled():
    space = ParameterSpace.table_i(["zeta_c"])
    p = space.point([2e14])
    assert p.zeta_mu.magnitude == pytest.approx(2e15)
    assert p.to_dimensionless().a == pytest.approx(0.1)
    free = ParameterSpace((Range.from_si("zeta_c", 1e14, 1e15),), tie_zeta_mu=False)
    assert free.point([2e14]).zeta_mu.magnitude == pytest.approx(5e15)


def test_description_round_trip():
    space = ParameterSpace.from_specs(["E=250Pa:350Pa:log-uniform", "chi_cbar"],
                                      base=PhysicalParameters(sigma_mu="-3 Pa"))
    again = ParameterSpace.from_dict(space.to_dict())
    assert again == space
    assert again.base.sigma_mu.magnitude == -3.0


@pytest.mark.parametrize(("spec", "match"), [
    ("youngs=1Pa:2Pa", "unknown physical parameter 'youngs'"),
    ("E=400Pa:200Pa", "low < high"),
    ("E=foo:bar", "'E': cannot read 'foo'"),
    ("L=10:20", "'L' needs a unit \\(Table I: m\\)"),
    ("E=200:400", "'E' needs a unit \\(Table I: Pa\\)"),
    ("E=1Pa:2Pa:3:4", "name=low:high"),
    ("E=200Pa:400Pa:normal", "valid distributions"),
    ("sigma_mu=-1Pa:2Pa:log-uniform", "needs low > 0"),
    ("E=-1Pa:400Pa", "'E' must be > 0"),
    ("w", "Table I gives no range for 'w'"),
])
def test_bad_ranges_are_refused_with_the_name(spec, match):
    with pytest.raises(ParameterError, match=match):
        parse_range(spec)


def test_bad_spaces_and_sample_sizes_are_refused():
    with pytest.raises(ParameterError, match="more than one range"):
        ParameterSpace.from_specs(["E", "E=200Pa:300Pa"])
    with pytest.raises(ParameterError, match="at least one"):
        ParameterSpace(())
    space = ParameterSpace.table_i()
    with pytest.raises(ParameterError, match="integer >= 1"):
        space.sample(0)
    with pytest.raises(ParameterError, match="valid methods"):
        space.sample(4, method="halton")
    with pytest.raises(ParameterError, match="shape"):
        space.from_unit(np.zeros((3, 2)))
