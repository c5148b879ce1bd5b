"""Each command imports only what it uses: the help pages and ``params`` load none of the heavy
libraries, an answer the full model's solvers only (the start-up times are measured by
benchmarks/bench_startup.py)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

HEAVY = ("numpy", "scipy", "pint", "xarray", "numba", "rich", "matplotlib", "dask", "panel")

PROBE = f"""
import contextlib, io, json, sys
from neurogel.cli.main import app
with contextlib.redirect_stdout(io.StringIO()):
    try:
        app(sys.argv[1:], standalone_mode=False)
    except SystemExit:
        pass
print(json.dumps(sorted({{m.split('.')[0] for m in sys.modules}} & set({HEAVY!r}))))
"""


def loaded(*args: str) -> list[str]:
    out = subprocess.run([sys.executable, "-c", PROBE, *args], capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("args", [
    ["--help"], ["params"], ["params", "--json"], ["state", "--help"], ["static", "--help"],
    ["threshold", "--help"],
])
def test_help_and_params_load_no_heavy_library(args):
    assert loaded(*args) == []


@pytest.mark.parametrize("args", [
    ["state"], ["state", "--route", "metamodel"], ["threshold", "--route", "metamodel"],
    ["static", "--Q", "0.04", "--route", "eps0", "--json"],
])
def test_answers_load_the_full_model_solvers_and_no_table_or_plot_library(args):
    """Every answer is the full model's, or an approximation's with its distance from the
    full model: the steady solvers' libraries load, no table, plot or page library."""
    got = set(loaded(*args))
    assert {"numpy", "scipy"} <= got and not got & {"matplotlib", "rich", "panel"}
