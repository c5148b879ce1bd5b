"""Each command imports only what it uses: the help page and the closed forms load none of
the heavy libraries (the start-up times are measured by benchmarks/bench_startup.py)."""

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
    ["--help"], ["params"], ["params", "--json"], ["state"],
    ["threshold", "--route", "metamodel"], ["static", "--help"],
])
def test_closed_forms_and_help_load_no_heavy_library(args):
    assert loaded(*args) == []


def test_the_eps0_static_length_loads_numpy_only():
    assert loaded("static", "--Q", "0.04", "--route", "eps0", "--json") == ["numpy"]
