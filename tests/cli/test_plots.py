"""``--plot`` of tow, treat --dose-response, uq and sensitivity: the file is written, its
states are drawn in the palette's colours (neurogel.plotting), and a path that cannot be
written is refused before any work."""

from __future__ import annotations

import json

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from matplotlib.image import imread
from typer.testing import CliRunner

from neurogel.cli.main import app
from neurogel.plotting import STATE_COLOURS

runner = CliRunner()
#: The coloured states: the grey ones (undecided, failed) are also tones of antialiased text.
_HUES = ("collapse", "static", "motile")


def _run(*args: str) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def _has_colour(png, hex_colour: str, min_pixels: int = 20) -> bool:
    """True when at least ``min_pixels`` pixels of ``png`` have ``hex_colour`` (to 1/255)."""
    rgb = imread(png)[..., :3]
    close = np.all(np.abs(rgb - np.array(to_rgb(hex_colour))) <= 1.5 / 255, axis=-1)
    return int(close.sum()) >= min_pixels


def test_tow_plot_draws_each_state_of_the_ramp_in_its_colour(tmp_path):
    plot = tmp_path / "tow.png"
    out = _run("tow", "--force", "0pN:30pN:7", "--route", "metamodel", "--plot", str(plot))
    assert out["plot"] == str(plot)
    states = {r["state"] for r in out["responses"]}
    assert states == {"collapse", "static", "motile"}
    for state in _HUES:
        assert _has_colour(plot, STATE_COLOURS[state]) == (state in states), state


def test_dose_response_plot_has_the_state_bands(tmp_path):
    plot = tmp_path / "dr.png"
    out = _run("treat", "--drug", "blebbistatin", "--dose-response", "--n-doses", "5",
               "--route", "metamodel", "--plot", str(plot))
    assert out["plot"] == str(plot)
    states = {s for r in out["routes"].values() for s in r["state_name"]}
    assert states == {"static", "motile"}
    for state in _HUES:
        assert _has_colour(plot, STATE_COLOURS[state]) == (state in states), state
    refused = runner.invoke(app, ["treat", "--drug", "BDM", "--dose", "1", "--plot",
                                  str(tmp_path / "x.png")])
    assert refused.exit_code == 2 and "--dose-response" in refused.output


def test_uq_plot_draws_the_probabilities_in_the_state_colours(tmp_path):
    plot = tmp_path / "uq.png"
    out = _run("uq", "--n", "64", "--seed", "1", "--route", "metamodel", "--workers", "1",
               "--plot", str(plot))
    assert out["plot"] == str(plot)
    drawn = {s for s, p in out["probabilities"].items() if p["estimate"] > 0}
    assert {"static", "motile"} <= drawn
    for state in drawn:
        assert _has_colour(plot, STATE_COLOURS[state]), state


def test_sensitivity_plot_writes_a_pdf(tmp_path):
    plot = tmp_path / "sobol.pdf"
    result = runner.invoke(app, ["sensitivity", "--n", "4", "--vary", "zeta_c", "--vary",
                                 "chi_cbar", "--route", "metamodel", "--workers", "1",
                                 "--plot", str(plot)])
    assert result.exit_code == 0, result.output
    assert plot.read_bytes().startswith(b"%PDF")


@pytest.mark.parametrize("command, target", [
    (["tow", "--route", "metamodel"], "neurogel.neurite.towing.thresholds"),
    (["treat", "--drug", "BDM", "--dose-response"],
     "neurogel.neurite.dose_response.dose_response"),
    (["uq", "--n", "8"], "neurogel.uq.propagate.propagate"),
    (["sensitivity", "--n", "4"], "neurogel.uq.sensitivity.sobol_indices"),
])
def test_a_plot_path_is_checked_before_the_work(tmp_path, monkeypatch, command, target):
    """A wrong suffix, a missing folder and an existing file are refused (exit 2) before the
    command computes anything; --overwrite replaces the file."""
    module, name = target.rsplit(".", 1)

    def never(*args, **kwargs):
        raise AssertionError("the work started before the --plot check")

    monkeypatch.setattr(__import__(module, fromlist=[name]), name, never)
    existing = tmp_path / "keep.png"
    existing.write_bytes(b"keep")
    for path, phrase in ((tmp_path / "f.svg", "must end in .png or .pdf"),
                         (tmp_path / "missing" / "f.png", "does not exist"),
                         (existing, "exists; pass --overwrite")):
        result = runner.invoke(app, [*command, "--plot", str(path)])
        assert result.exit_code == 2 and phrase in result.output, result.output
    assert existing.read_bytes() == b"keep"
