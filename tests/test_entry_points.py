"""Every door to the whole-neurite state gives the same answer, at the defaults and elsewhere:
the full model's, the default route of every door.

The doors: the CLI with dimensionless flags, the CLI with a ``[physical]`` table (empty at the
defaults), the Python API from :class:`Dimensionless` and from :class:`PhysicalParameters`,
and the explorer's model.  Each point is given as physical changes to Table I that keep
``L / (2 l_c)`` (which no CLI flag sets); the points are static, motile, collapsed and motile
with an unstable static state (Qc < Qmu).
"""

from __future__ import annotations

import json
import math

import pytest
from typer.testing import CliRunner

from neurogel.analytic.neurite import NeuriteState, neurite_state_metamodel
from neurogel.cli.main import app
from neurogel.explorer.model import Inputs, evaluate
from neurogel.neurite.whole import neurite_state
from neurogel.parameters import PAPER_DEFAULTS, Dimensionless
from neurogel.physical import TABLE_I, PhysicalParameters
from neurogel.results import State

runner = CliRunner()

#: Physical changes to Table I (SI units) and the state they give.
POINTS = {
    "defaults": ({}, State.STATIC),
    "motile": ({"chi_cbar": 60.0, "v_p": 3e-8, "E_tau": 1e5, "w": 0.2}, State.MOTILE),
    "collapse": ({"sigma_mu": 15.0, "E": 250.0}, State.COLLAPSE),
    # Qc < Qmu with Q_s < Q_gc < Qmu: motile, the static state unstable (docs/state-rule.md)
    "bistable": ({"sigma_mu": 15.0, "chi_cbar": 3.0}, State.MOTILE),
}
FIELDS = ("length", "velocity", "Q_mu", "Q_s", "Q_gc", "Q_tip")
FLAGS = ("a", "eps", "w", "Qc", "Qmu", "vp")


def _cli(*args: str) -> dict:
    result = runner.invoke(app, ["state", *args, "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    # JSON writes the infinite length of a motile neurite as null (neurogel.jsonable)
    return {"state": out["state"],
            **{k: math.inf if out[k] is None else float(out[k]) for k in FIELDS}}


def _as_dict(s: NeuriteState) -> dict:
    return {"state": s.state.value, **{k: getattr(s, k) for k in FIELDS}}


def _entry_points(changes: dict[str, float], tmp_path) -> dict[str, dict]:
    physical = PhysicalParameters.from_si(changes)
    groups = physical.to_dimensionless()
    toml = tmp_path / "physical.toml"  # quantities with their units; the ratio w bare
    toml.write_text("[physical]\n" + "".join(
        f"{k} = {v!r}\n" if TABLE_I[k].unit == "dimensionless" else
        f'{k} = "{v!r} {TABLE_I[k].unit}"\n' for k, v in changes.items()))
    flags = [] if not changes else [a for n in FLAGS for a in (f"--{n}", repr(getattr(groups, n)))]
    explorer = evaluate(Inputs().with_changes(physical=changes))  # the controls' defaults
    assert explorer.ok, explorer.message
    return {
        "cli flags": _cli(*flags),
        "cli physical table": _cli("--params", str(toml)),
        "python Dimensionless": _as_dict(neurite_state(
            Dimensionless(**{n: getattr(groups, n) for n in FLAGS}))),
        "python PhysicalParameters": _as_dict(neurite_state(groups)),
        "explorer model": _as_dict(explorer.state),
    }


@pytest.mark.parametrize("name", list(POINTS))
def test_every_entry_point_gives_the_same_state(name, tmp_path):
    changes, expected = POINTS[name]
    answers = _entry_points(changes, tmp_path)
    reference = answers["python Dimensionless"]
    assert reference["state"] == expected.value
    for door, answer in answers.items():
        assert answer["state"] == reference["state"], door
        for key in FIELDS:
            assert answer[key] == pytest.approx(reference[key], rel=1e-12, abs=0.0), (door, key)


def test_the_defaults_are_table_i():
    """No flags, an empty physical table, ``Dimensionless()`` and ``PhysicalParameters()``
    are one point: Table I through Eq. non_dim (vp = 0.149, L/(2 l_c) = 5.30)."""
    assert PhysicalParameters().to_dimensionless() == Dimensionless() == PAPER_DEFAULTS
    assert PAPER_DEFAULTS.vp == pytest.approx(2e-8 * math.sqrt(1e3 * 5e15) / 300, rel=1e-15)
    assert PAPER_DEFAULTS.gc_length_ratio == pytest.approx(1.5e-5 / (2 * math.sqrt(1e3 / 5e14)),
                                                           rel=1e-15)
    s = neurite_state_metamodel(PAPER_DEFAULTS)
    scales = PhysicalParameters().scales
    assert s.length * scales.length.to("um").magnitude == pytest.approx(0.330, abs=5e-4)
    assert scales.force(s.Q_gc).to("pN").magnitude == pytest.approx(11.11, abs=5e-3)


def test_an_empty_physical_table_is_the_default(tmp_path):
    toml = tmp_path / "empty.toml"
    toml.write_text("[physical]\n")
    assert _cli("--params", str(toml)) == _cli()


def test_every_entry_point_blocks_a_new_store_alike():
    """The sweep command, the sweep engine and the uncertainty samples default to one block
    size, :data:`neurogel.limits.CHUNK_POINTS` (the store re-exports it)."""
    import importlib
    import inspect

    from neurogel.cli.sweep import phase_diagram, sweep
    from neurogel.limits import CHUNK_POINTS
    from neurogel.sweep import engine, store

    execute, propagate, sensitivity = (importlib.import_module(f"neurogel.uq.{name}")
                                       for name in ("execute", "propagate", "sensitivity"))
    assert store.CHUNK_POINTS is CHUNK_POINTS
    defaults = {
        "run_sweep": inspect.signature(engine.run_sweep).parameters["chunk_points"].default,
        "sweep": inspect.signature(sweep).parameters["chunk_points"].default,
        "phase-diagram": inspect.signature(phase_diagram).parameters["chunk_points"].default,
        "uq evaluate": inspect.signature(execute.evaluate).parameters["chunk_size"].default,
        "uq propagate": inspect.signature(propagate.propagate).parameters["chunk_size"].default,
        "sobol": inspect.signature(sensitivity.sobol_indices).parameters["chunk_size"].default,
    }
    assert defaults == dict.fromkeys(defaults, CHUNK_POINTS)
