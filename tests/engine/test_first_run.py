"""A first run compiles only what it runs, and says so while it compiles."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
import textwrap
import threading

import pytest

from neurogel.engine.compiled import compile_notice


class _Lines(io.StringIO):
    """A stream that sets an event when a line arrives."""

    def __init__(self) -> None:
        super().__init__()
        self.arrived = threading.Event()

    def write(self, text: str) -> int:
        n = super().write(text)
        if "\n" in text:
            self.arrived.set()
        return n


def test_a_long_compilation_is_announced_in_one_line_while_it_runs():
    stream = _Lines()
    with compile_notice("the model's kernels", 12.0, after=0.01, stream=stream):
        assert stream.arrived.wait(30.0)         # the block still runs when the line comes
    lines = stream.getvalue().splitlines()
    assert lines == ["compiling the model's kernels (numba, once: about 12 s of CPU; later "
                     "runs load it from the cache)"]


def test_a_cache_hit_is_silent():
    stream = _Lines()
    with compile_notice("the model's kernels", 12.0, after=30.0, stream=stream):
        pass
    assert stream.getvalue() == ""


#: From an empty numba cache: prepare the axoplasm's run, then decide a static state (by
#: the polish) and a motile one (by the wave polish); list the neurogel functions compiled
#: before and after the runs started.
_FRESH = """
    import json, sys
    from numba.core import event

    phase = ["prepare"]
    compiled = {"prepare": [], "run": []}

    class Compiles(event.Listener):
        def on_start(self, ev):
            pass

        def on_end(self, ev):
            func = ev.data["dispatcher"].py_func
            if func.__module__.startswith("neurogel."):
                compiled[phase[0]].append(f"{func.__module__}.{func.__qualname__}")

    event.register("numba:compile", Compiles())
    from neurogel.axoplasm import AxoplasmProblem, simulate
    from neurogel.axoplasm.timestep import prepare
    from neurogel.parameters import Dimensionless

    prepare()
    phase[0] = "run"
    for p, l0 in ((Dimensionless(w=0.5, a=1.0, eps=0.1, Q=0.08, Qc=0.3, Qmu=0.03), 2.0),
                  (Dimensionless(eps=1.0, a=0.1, w=0.1, Qc=0.3, Qmu=0.0, Q=0.06), 1.0)):
        res = simulate(AxoplasmProblem(p, l0=l0, t_end=400.0), n_cells=24)
        assert res.state.value in ("static", "motile"), res.message
    print(json.dumps(compiled))
"""


@pytest.mark.slow
def test_an_axoplasm_run_compiles_no_other_models_kernels(tmp_path):
    """After a fresh install the axoplasm's first run compiles the engine and the axoplasm,
    nothing of the motor model, and all of it before the run (where the notice is)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(_FRESH)], env=env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    compiled = json.loads(done.stdout.splitlines()[-1])
    modules = {name.rsplit(".", 1)[0] for name in compiled["prepare"]}
    assert "neurogel.axoplasm.kernels" in modules and "neurogel.engine.compiled" in modules
    assert not any(m.startswith("neurogel.motors") for m in modules)
    assert compiled["run"] == []
