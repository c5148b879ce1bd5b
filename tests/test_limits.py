"""Work limits (neurogel.limits): estimates grow with the options, the limit is configurable,
and a refusal names the options."""

from __future__ import annotations

import pytest

from neurogel import limits
from neurogel.parameters import ParameterError


def test_estimates_grow_with_their_options():
    assert limits.simulation_bytes(400, 101) > limits.simulation_bytes(200, 101)
    assert limits.simulation_bytes(200, 1001) > limits.simulation_bytes(200, 101)
    assert limits.collocation_bytes(128) == pytest.approx(4 * limits.collocation_bytes(64),
                                                          rel=0.05)
    assert limits.sweep_bytes(2000) == 2 * limits.sweep_bytes(1000)
    assert limits.sample_bytes(10, 5) > limits.sample_bytes(10, 2)


def test_the_defaults_of_the_commands_fit_well_inside_the_default_limit(monkeypatch):
    monkeypatch.delenv(limits.ENV_VAR, raising=False)
    limit = limits.memory_limit()
    for needed in (limits.simulation_bytes(200, 101), limits.collocation_bytes(64),
                   limits.sweep_bytes(10_000), limits.sample_bytes(1000, 5)):
        assert needed < 0.01 * limit


def test_the_limit_comes_from_the_environment_variable(monkeypatch):
    monkeypatch.setenv(limits.ENV_VAR, "1MB")
    assert limits.memory_limit() == 2**20
    with pytest.raises(ParameterError, match=r"--n-cells 5000 .* above the limit of 1 MB "
                                             r"\(NEUROGEL_MEMORY_LIMIT\)"):
        limits.check_memory(limits.simulation_bytes(5000, 101), "--n-cells 5000")
    limits.check_memory(1000.0, "--n 1")


@pytest.mark.parametrize("text", ["", "-5GB", "lots", "3 PB", "nan"])
def test_an_invalid_limit_is_refused_by_name(text):
    with pytest.raises(ParameterError, match="NEUROGEL_MEMORY_LIMIT"):
        limits.parse_bytes(text)


def test_units_of_the_limit():
    assert limits.parse_bytes("2 GB") == 2 * 2**30
    assert limits.parse_bytes("64kb") == 64 * 2**10
    assert limits.format_bytes(1.5 * 2**30) == "1.5 GB"
