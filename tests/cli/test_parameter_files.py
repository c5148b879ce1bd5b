"""Parameter sets are files: ``params --save`` and ``params --json`` write what every
``--params`` reads back, giving the same answer."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()


def _json(*args: str) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


@pytest.mark.parametrize("suffix", [".toml", ".json"])
@pytest.mark.parametrize("flags", [(), ("--Qc", "0.2", "--Qmu", "0.01"), ("--a", "0.05")])
def test_a_saved_set_gives_the_same_answers(tmp_path, suffix, flags):
    path = tmp_path / f"set{suffix}"
    saved = _json("params", *flags, "--save", str(path))
    assert path.is_file()
    again = _json("params", "--params", str(path))
    assert again == saved
    assert _json("state", "--params", str(path)) == _json("state", *flags)


def test_a_physical_table_round_trips_with_its_units(tmp_path):
    source = tmp_path / "lab.toml"
    source.write_text('[physical]\nE = "250 Pa"\nchi_cbar = "60 Pa"\nL = "12 um"\n')
    saved = tmp_path / "saved.toml"
    first = _json("params", "--params", str(source), "--save", str(saved))
    text = saved.read_text()
    assert '[physical]' in text and 'E = "250.0 Pa"' in text and "# Qc = 0.24" in text
    assert _json("params", "--params", str(saved)) == first
    assert first["physical"]["L"] == {"value": pytest.approx(1.2e-5), "unit": "m"}
    assert _json("tow", "--params", str(saved), "--force", "10pN") == \
        _json("tow", "--params", str(source), "--force", "10pN")


def test_the_output_of_params_json_is_a_parameter_file(tmp_path):
    path = tmp_path / "p.json"
    path.write_text(runner.invoke(app, ["params", "--json"]).stdout)
    assert _json("state", "--params", str(path)) == _json("state")


@pytest.mark.parametrize("edit,words", [
    (lambda d: d.update(a=0.2), ("a = 0.2", "does not follow")),
    (lambda d: d.update(extra=1), ("unknown key 'extra'",)),
    (lambda d: d["physical"]["E"].update(unit="s"), ("'E'", "wrong units")),
    (lambda d: d["physical"]["E"].pop("unit"), ("'E'", "'value' and 'unit'")),
])
def test_an_inconsistent_file_is_refused_by_name(tmp_path, edit, words):
    data = _json("params")
    edit(data)
    path = tmp_path / "p.json"
    path.write_text(json.dumps(data))
    result = runner.invoke(app, ["state", "--params", str(path)])
    assert result.exit_code == 2, result.output
    assert all(w in result.output for w in words), result.output


def test_save_never_overwrites_and_checks_its_suffix_first(tmp_path):
    path = tmp_path / "set.toml"
    path.write_text("mine")
    result = runner.invoke(app, ["params", "--save", str(path)])
    assert result.exit_code == 2 and "--overwrite" in result.output
    assert path.read_text() == "mine"
    assert runner.invoke(app, ["params", "--save", str(path), "--overwrite"]).exit_code == 0
    bad = runner.invoke(app, ["params", "--save", str(tmp_path / "set.yaml")])
    assert bad.exit_code == 2 and "--save" in bad.output
