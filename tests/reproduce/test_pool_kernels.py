"""The time solver's kernels are compiled once per run of the pool: by the calling process,
before the figures that need them are queued, while the workers draw the others."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
import time

import pytest

from conftest import FULL
from neurogel.axoplasm import timestep
from neurogel.reproduce.figures import FIGURES
from neurogel.reproduce.figures.registry import FigureSpec
from neurogel.reproduce.run import reproduce


def _errors(out):
    figures = json.loads((out / "manifest.json").read_text())["figures"]
    return {n: e["error"].removeprefix("RuntimeError: ") for n, e in figures.items()}


def test_a_figure_on_the_time_solver_is_queued_after_this_process_compiled_it(
        tmp_path, stable_sources, monkeypatch):
    started = tmp_path / "started"
    warmed = []

    def kernel_free(quick):
        started.write_text("")
        raise RuntimeError("drawn")

    def on_kernels(quick):
        raise RuntimeError(f"{os.getpid()} {time.time()!r}")

    def warm_up():  # returns once the kernel-free figure is being drawn (or after 60 s)
        deadline = time.monotonic() + 60
        while not started.exists() and time.monotonic() < deadline:
            time.sleep(0.02)
        warmed.append((os.getpid(), started.exists(), time.time()))

    monkeypatch.setattr(timestep, "warm_up", warm_up)
    # the costliest first would draw it first: it waits for the kernels all the same
    monkeypatch.setitem(FIGURES, "on_kernels", FigureSpec("on_kernels", "kernels", on_kernels,
                                                          cost=100.0, kernels=True))
    monkeypatch.setitem(FIGURES, "kernel_free", FigureSpec("kernel_free", "free", kernel_free))
    reproduce(tmp_path / "out", only=["on_kernels", "kernel_free"], workers=2)
    [(pid, free_started, compiled_at)] = warmed
    assert pid == os.getpid(), "the calling process compiles"
    assert free_started, "the workers draw the kernel-free figures meanwhile"
    errors = _errors(tmp_path / "out")
    assert errors["kernel_free"] == "drawn"
    worker, drawn_at = errors["on_kernels"].split()
    assert int(worker) != os.getpid() and float(drawn_at) >= compiled_at


def test_kernel_free_figures_alone_compile_nothing(tmp_path, stable_sources, monkeypatch):
    def warm_up():
        raise AssertionError("compiled for figures that do not need it")

    def drawn(quick):
        raise RuntimeError("drawn")

    monkeypatch.setattr(timestep, "warm_up", warm_up)
    for name in ("a", "b"):
        monkeypatch.setitem(FIGURES, name, FigureSpec(name, name, drawn))
    reproduce(tmp_path, only=["a", "b"], workers=2)
    assert _errors(tmp_path) == {"a": "drawn", "b": "drawn"}


#: Draws the two figures on the time solver on two workers (at reduced resolution unless
#: argv[3] is "full"), beside a table row that runs it too, from an empty numba cache; each
#: process that compiled a kernel writes its pid to argv[2].
_FRESH_RUN = """
    import os, sys
    from pathlib import Path
    from numba.core import event

    compiled = set()

    class Compiles(event.Listener):
        def on_start(self, ev):
            pass

        def on_end(self, ev):
            if ev.data["dispatcher"].py_func.__module__.startswith("neurogel."):
                with open(sys.argv[2], "a") as fh:
                    fh.write(f"{os.getpid()}\\n")

    event.register("numba:compile", Compiles())
    from neurogel.reproduce import paper_comparison
    from neurogel.reproduce.paper_comparison import trends
    from neurogel.reproduce import report
    from neurogel.reproduce.run import reproduce

    full = paper_comparison.compare
    paper_comparison.compare = lambda keys=None, progress=None: full(
        keys=["collapse flow profile"], progress=progress)
    trends.drug_report = lambda n_doses: None
    report.drug_section = lambda drugs: "<h2 id='drugs'>none</h2>"
    summary = reproduce(Path(sys.argv[1]), only=["fig5b", "fig_motors"],
                        quick=sys.argv[3] != "full", workers=2)
    print(os.getpid(), summary.failed)
"""


@pytest.mark.slow
def test_a_fresh_install_compiles_the_kernels_in_one_process(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
           "OPENBLAS_NUM_THREADS": "1"}
    log = tmp_path / "compiled"
    done = subprocess.run([sys.executable, "-c", textwrap.dedent(_FRESH_RUN),
                           str(tmp_path / "out"), str(log), "full" if FULL else "quick"],
                          env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    caller, failed = done.stdout.split(maxsplit=1)
    assert failed.strip() == "[]"
    assert set(log.read_text().split()) == {caller}
