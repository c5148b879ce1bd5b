"""Figures drawn on a pool of processes: the same files and manifest as one after the other,
errors and Ctrl-C handled in the calling process."""

from __future__ import annotations

import json
import multiprocessing
import os
import time

import pytest

from neurogel.parameters import ParameterError
from neurogel.reproduce import paper_comparison
from neurogel.reproduce.figures import FIGURES
from neurogel.reproduce.figures.registry import FigureSpec
from neurogel.reproduce.pool import sweep_workers
from neurogel.reproduce.report import REPORT_NAME
from neurogel.reproduce.run import reproduce

NAMES = ["fig4", "fig3"]


def _manifest(out):
    m = json.loads((out / "manifest.json").read_text())
    for entry in m["figures"].values():
        entry.pop("seconds")
    return m


def test_pool_draws_the_files_of_a_serial_run(tmp_path, stable_sources):
    serial, pooled = tmp_path / "serial", tmp_path / "pooled"
    a = reproduce(serial, only=NAMES, quick=True, workers=1)
    b = reproduce(pooled, only=NAMES, quick=True, workers=2)
    assert (a.drawn, a.failed) == (b.drawn, b.failed) == (2, [])
    for name in NAMES:
        assert (serial / f"{name}.png").read_bytes() == (pooled / f"{name}.png").read_bytes()
    assert _manifest(serial) == _manifest(pooled)
    assert list(_manifest(pooled)["figures"]) == NAMES, "the report keeps the order asked for"
    assert (pooled / REPORT_NAME).exists()


def _reporting(what):
    def make(quick):
        raise RuntimeError(str(what()))
    return make


def test_each_figure_is_drawn_in_a_worker_whose_sweeps_stay_in_it(tmp_path, stable_sources,
                                                                   monkeypatch):
    monkeypatch.setitem(FIGURES, "pid", FigureSpec("pid", "pid", _reporting(os.getpid)))
    monkeypatch.setitem(FIGURES, "sweeps", FigureSpec("sweeps", "sweeps",
                                                      _reporting(sweep_workers)))
    summary = reproduce(tmp_path, only=["pid", "sweeps"], workers=2)
    assert sorted(summary.failed) == ["pid", "sweeps"] and summary.drawn == 0
    errors = {n: e["error"] for n, e in _manifest(tmp_path)["figures"].items()}
    pid = int(errors["pid"].removeprefix("RuntimeError: "))
    assert pid != os.getpid()
    assert errors["sweeps"] == "RuntimeError: 1", "a worker's sweep runs in the worker"
    assert sweep_workers() is None and sweep_workers(quick=True) == 1


def test_ctrl_c_ends_the_workers_and_records_only_finished_figures(tmp_path, stable_sources,
                                                                   monkeypatch):
    def slow(quick):
        time.sleep(120)

    def recorded():
        try:
            return "fig3" in json.loads((tmp_path / "manifest.json").read_text())["figures"]
        except (OSError, ValueError):  # not written yet, or being written
            return False

    def interrupted(keys=None, progress=None):  # Ctrl-C once fig3 is done
        deadline = time.monotonic() + 60
        while not recorded() and time.monotonic() < deadline:
            time.sleep(0.05)
        raise KeyboardInterrupt

    monkeypatch.setitem(FIGURES, "slow", FigureSpec("slow", "sleeps", slow, cost=100.0))
    monkeypatch.setattr(paper_comparison, "compare", interrupted)
    with pytest.raises(KeyboardInterrupt):
        reproduce(tmp_path, only=["slow", "fig3"], quick=True, workers=2)
    deadline = time.monotonic() + 30  # the pool's own thread may still be reaping them
    while multiprocessing.active_children() and time.monotonic() < deadline:
        time.sleep(0.1)
    assert multiprocessing.active_children() == []
    figures = json.loads((tmp_path / "manifest.json").read_text())["figures"]
    assert "slow" not in figures and figures["fig3"]["files"] == ["fig3.png", "fig3.pdf"]


def test_workers_must_be_positive(tmp_path):
    with pytest.raises(ParameterError, match="workers"):
        reproduce(tmp_path, only=["fig3"], workers=0)
