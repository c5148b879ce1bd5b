"""Every script in examples/ runs (reduced with --quick) and prints what its docstring promises.

The scripts are executed in this process (``runpy``, as ``__main__``) so that they share the
imports of the test session; each writes into a temporary folder.
"""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

#: Script -> (extra arguments, phrases its output must contain).
EXPECTED: dict[str, tuple[list[str], list[str]]] = {
    "velocity_force.py": (["--out"], ["thresholds: Qmu = 0.03", "wrote"]),
    "stall_threshold.py": ([], ["Qs0 (eps -> 0) = 0.027523", "SUCCESS"]),
    "simulate_neurite.py": (["--out"], ["collapse", "static", "motile", "steady solver at Q",
                                        "growth cone (vp = 0.3): motile"]),
    "phase_diagram.py": (["--out"], ["first run: computed 18, resumed 0",
                                     "second run: computed 0, resumed 18"]),
    "dask_sweep.py": (["--out"], ["32 points on a 1-worker LocalCluster: computed 32"]),
    "drug_treatments.py": ([], ["nocodazole 1.0 then BDM 1.0", "[reproduced] blebbistatin",
                                "static -> collapse at dose 0.3636"]),
    "towing_experiment.py": ([], ["F_mu = 7.07 pN", "F_mu = 28.27 pN", "method='eps0'"]),
    "uncertainty.py": (["--out"], ["P(motile  )", "S_T(velocity"]),
    "towing_protocol.py": ([], ["F_s = 12.69 pN", "threshold of the fitted line 12.6"]),
    "drug_washout.py": (["--out"], ["blebbistatin wash-in / wash-out", "the full route's "
                                    "motile state moves at 8.721 um/h",
                                    "the full route's static length is 0.179 um", "wrote"]),
    "fit_traces.py": (["--out"], ["3 synthetic traces", "synthetic truth 7: inside",
                                  "wrote"]),
}


def test_every_example_is_exercised():
    assert sorted(p.name for p in EXAMPLES.glob("*.py")) == sorted(EXPECTED)


@pytest.mark.slow
@pytest.mark.fp_lenient  # third-party code inside (zarr, dask, SALib) is not under our errstate
@pytest.mark.filterwarnings("ignore")
@pytest.mark.parametrize("script", sorted(EXPECTED))
def test_example_runs(script, tmp_path, monkeypatch, capsys):
    extra, phrases = EXPECTED[script]
    argv = [script, "--quick"] + (["--out", str(tmp_path)] if "--out" in extra else [])
    monkeypatch.setattr(sys, "argv", argv)
    monkeypatch.chdir(tmp_path)
    runpy.run_path(str(EXAMPLES / script), run_name="__main__")
    out = capsys.readouterr().out
    for phrase in phrases:
        assert phrase in out, f"{script}: {phrase!r} missing from\n{out}"
