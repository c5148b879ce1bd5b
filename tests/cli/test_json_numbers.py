"""No ``--json`` output writes a number as a string (non-finite values are ``null``)."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()


def number_strings(obj, path="$"):
    """Paths of the strings in ``obj`` that read as a number (``"inf"``, ``"0.5"``, ...)."""
    if isinstance(obj, dict):
        return [p for k, v in obj.items() for p in number_strings(v, f"{path}.{k}")]
    if isinstance(obj, list):
        return [p for i, v in enumerate(obj) for p in number_strings(v, f"{path}[{i}]")]
    if isinstance(obj, str):
        try:
            float(obj)
        except ValueError:
            return []
        return [f"{path} = {obj!r}"]
    return []


@pytest.mark.parametrize("args", [
    ["params"],
    ["state"],
    ["state", "--Qmu", "-0.02"],  # motile: an infinite length
    ["static", "--Q", "0.04", "--route", "eps0"],
    ["static", "--Q", "0.2", "--route", "metamodel"],  # no static state
    ["threshold", "--route", "metamodel"],
    ["treat", "--drug", "blebbistatin", "--dose", "0.5"],
    ["tow", "--force", "10pN"],
    ["trends", "--n-doses", "5", "--only", "epothilone B"],
])
def test_json_numbers_are_numbers(args):
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code in (0, 1), result.output
    data = json.loads(result.stdout)
    assert number_strings(data) == []


def test_an_infinite_length_is_null():
    data = json.loads(runner.invoke(app, ["state", "--Qmu", "-0.02", "--json"]).stdout)
    assert data["state"] == "motile" and data["length"] is None
