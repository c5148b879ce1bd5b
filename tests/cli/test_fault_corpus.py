"""A corpus of malformed inputs, each with the exit code and the words its refusal must say.

Every entry was once a traceback, an unbounded computation or a silent acceptance (see
docs/guarantees.md).  Each is refused before any work, so the corpus runs in seconds: the
command line is driven in-process, as in ``test_faults.py``.
"""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from neurogel.cli.main import app
from neurogel.limits import available_cores, check_workers
from neurogel.parameters import ParameterError
from neurogel.table_i import PLAUSIBLE, SENSIBLE, TABLE_I
from neurogel.units import parse_quantity, registry

runner = CliRunner()

PROTOCOL = """
duration = "3 h"
[run]
n_cells = 16
save_every = "0.5 h"
[[events]]
drug = "blebbistatin"
dose = 1.0
at = "1 h"
"""

#: Files the entries name as ``{NAME}`` (written into the test's folder).
FILES = {
    "bad_E.toml": '[physical]\nE = "1/0 Pa"\n',
    "power_E.toml": '[physical]\nE = "10**400 Pa"\n',
    "tiny_E.toml": '[physical]\nE = "1e-300 Pa"\n',
    "negative_eta.toml": '[physical]\neta = "-1 Pa*s"\n',
    "parsec_L.toml": '[physical]\nL = "10 parsecs"\n',
    "unit_only.toml": '[physical]\nL = "um"\n',
    "p.toml": PROTOCOL,
    "at_power.toml": PROTOCOL.replace('at = "1 h"', 'at = "10**400 h"'),
    "at_paren.toml": PROTOCOL.replace('at = "1 h"', 'at = "(1 h"'),
    "huge_force.toml": PROTOCOL + '[tip]\nforce = "1e30 pN"\n',
    "n_saves.toml": PROTOCOL.replace('save_every = "0.5 h"', "n_saves = 1000000000"),
    "save_every.toml": PROTOCOL.replace('"0.5 h"', '"1e-9 h"'),
    "ramp_steps.toml": "ramp_steps = 1000000000\n" + PROTOCOL,
    "obs.csv": "observable,force_pN,value,sigma\nlength,5,30,1\nlength,10,40,1\n",
    "t.csv": "trace,time_h,length_um\na,0,10\na,1,11\n",
    "dup.json": '{"a": 0.1, "a": 0.2}',
    "empty.toml": "",
    "dupcol.csv": "observable,force_pN,value,sigma,value\nlength,5,30,1,2\n",
    "physical_5.toml": "physical = 5\n",
    "dimensionless_5.toml": "dimensionless = 5\n",
    "wide_row.csv": "Q\n0.01\n0.02,5\n",
    "huge_field.csv": 'Q\n0.01\n"' + "1" * 140_000 + '"\n',
    "huge_obs.csv": 'observable,force_pN,value,sigma\nlength,5,30,1\n"' + "x" * 140_000
                    + '",1,1,1\n',
    "huge_trace.csv": 'trace,time_h,length_um\na,0,10\na,"' + "1" * 140_000 + '",11\n',
    "latin1_pts.csv": b"Q\n\xff\n",
    "latin1_obs.csv": b"observable,force_pN,value,sigma\nlength,5,\xff,1\n",
    "latin1_trace.csv": b"trace,time_h,length_um\na,0,\xff\n",
    "latin1_protocol.toml": b'duration = "3 h"\nname = "\xff"\n',
    "latin1_map.toml": b'[protocols]\na = "\xff"\n',
}

# (arguments, exit code, fragments of the message[, memory limit]); ``{tmp}`` is the test's
# folder.  The memory limit is 64 GB unless given, so that the documented ranges of the counts
# (not this machine's memory) refuse them.
CORPUS = [
    # units are parsed, never evaluated
    (("tow", "--force", "1/0 pN"), 2, ("--force", "cannot read")),
    (("tow", "--force", "10**400 pN"), 2, ("--force", "cannot read")),
    (("tow", "--force", "(1 pN"), 2, ("--force", "cannot read")),
    (("tow", "--force", "10**10**9 pN"), 2, ("--force", "cannot read")),
    (("tow", "--force", "pN"), 2, ("--force", "a unit alone is not read as 1")),
    (("tow", "--force", "5 pN,"), 2, ("--force", "empty item")),
    (("tow", "--force", "1e400 pN"), 2, ("--force", "not finite")),
    (("tow", "--force", "1e30 pN"), 2, ("--force", "physical sense")),
    (("tow", "--force", "10 um"), 2, ("--force", "wrong units")),
    (("tow", "--diameter", "10 parsecs"), 2, ("--diameter", "physical sense")),
    (("tow", "--diameter", "1 um**5"), 2, ("--diameter", "cannot read")),
    (("state", "--params", "{tmp}/bad_E.toml"), 2, ("--params", "'E'", "cannot read")),
    (("state", "--params", "{tmp}/power_E.toml"), 2, ("--params", "'E'", "cannot read")),
    (("state", "--params", "{tmp}/tiny_E.toml"), 2, ("'E'", "physical sense")),
    (("state", "--params", "{tmp}/negative_eta.toml"), 2, ("'eta'", "> 0")),
    (("state", "--params", "{tmp}/parsec_L.toml"), 2, ("'L'", "physical sense")),
    (("state", "--params", "{tmp}/unit_only.toml"), 2, ("'L'", "a unit alone")),
    (("uq", "--fix", "E=1/0 Pa", "--n", "8"), 2, ("'E'", "cannot read")),
    (("fit-traces", "{tmp}/t.csv", "--protocol", "a={tmp}/p.toml", "--fit",
      "sigma_mu=1 Pa:9 Pa", "--x0", "10**400 Pa"), 2, ("--x0", "cannot read")),
    (("fit-traces", "{tmp}/t.csv", "--protocol", "a={tmp}/p.toml", "--fit",
      "sigma_mu=1 Pa:9 Pa", "--l0", "(3 um"), 2, ("--l0", "cannot read")),
    (("uq", "--vary", "L=1/0 um:2 um", "--n", "8"), 2, ("'L'", "cannot read")),
    (("uq", "--vary", "E=1e-300 Pa:1 Pa", "--n", "8"), 2, ("'E'", "physical sense")),
    (("fit", "--data", "{tmp}/obs.csv", "--fit", "L=1 parsecs:2 parsecs"), 2,
     ("'L'", "physical sense")),
    (("protocol", "{tmp}/at_power.toml"), 2, ("event", "cannot read")),
    (("protocol", "{tmp}/at_paren.toml"), 2, ("event", "cannot read")),
    (("protocol", "{tmp}/huge_force.toml"), 2, ("initial tip force", "physical sense")),
    (("fit-traces", "{tmp}/t.csv", "--protocol", "a={tmp}/at_power.toml", "--fit",
      "sigma_mu=1 Pa:9 Pa"), 2, ("event", "cannot read")),
    # every count and size bounded before any work
    (("sweep", "--store", "{tmp}/s.zarr", "--grid", "Q=0.01,0.02", "--route", "eps0",
      "--workers", "100000", "--quiet"), 2, ("--workers 100000", "core")),
    (("sweep", "--store", "{tmp}/s.zarr", "--grid", "Q=0:1:5000000", "--route", "eps0",
      "--quiet"), 2, ("--grid Q=0:1:5000000", "NEUROGEL_MEMORY_LIMIT"), "256MB"),
    (("protocol", "{tmp}/p.toml", "--n-cells", "100000000"), 2, ("--n-cells", "1000000")),
    (("protocol", "{tmp}/n_saves.toml"), 2, ("n_saves 1000000000", "saves")),
    (("protocol", "{tmp}/save_every.toml"), 2, ("save_every '1e-9 h'", "saves")),
    (("protocol", "{tmp}/ramp_steps.toml"), 2, ("ramp_steps", "1000")),
    (("simulate", "--n-cells", "2000000"), 2, ("--n-cells", "1000000")),
    (("simulate", "--n-cells", "20", "--n-saves", "1"), 2, ("--n-saves",)),
    (("treat", "--drug", "taxol", "--dose-response", "--n-doses", "100000000"), 2,
     ("--n-doses", "100000")),
    (("trends", "--n-doses", "100000000"), 2, ("--n-doses", "100000")),
    (("fit-traces", "{tmp}/t.csv", "--protocol", "a={tmp}/p.toml", "--fit",
      "sigma_mu=1 Pa:9 Pa", "--starts", "1000000000"), 2, ("--starts", "100000")),
    (("fit-traces", "{tmp}/t.csv", "--protocol", "a={tmp}/p.toml", "--fit",
      "sigma_mu=1 Pa:9 Pa", "--mcmc", "--steps", "1000000000000"), 2, ("--steps",)),
    (("fit-traces", "{tmp}/t.csv", "--protocol", "a={tmp}/p.toml", "--fit",
      "sigma_mu=1 Pa:9 Pa", "--workers", "100000"), 2, ("--workers 100000", "core")),
    (("fit", "--data", "{tmp}/obs.csv", "--fit", "sigma_mu=-90Pa:90Pa", "--starts",
      "1000000000"), 2, ("--starts", "100000")),
    (("fit", "--data", "{tmp}/obs.csv", "--fit", "sigma_mu=-90Pa:90Pa", "--mcmc", "--steps",
      "1000000000000"), 2, ("--steps", "10000000")),
    (("uq", "--n", "8", "--workers", "100000"), 2, ("--workers 100000", "core")),
    (("sensitivity", "--n", "8", "--workers", "100000"), 2, ("--workers 100000", "core")),
    # every input used or refused
    (("state", "--params", "{tmp}/dup.json"), 2, ("'a'", "more than once")),
    (("state", "--params", "{tmp}/empty.toml"), 2, ("is empty",)),
    (("fit", "--data", "{tmp}/dupcol.csv", "--fit", "sigma_mu=-90Pa:90Pa"), 2,
     ("value", "more than once")),
    (("fit", "--data", "{tmp}/obs.csv", "--fit", "sigma_mu=-90Pa:90Pa", "--posterior-out",
      "{tmp}/post.nc"), 2, ("--posterior-out", "--mcmc")),
    (("sweep", "--grid", "Q=0.01,0.02", "--Q", "0.5", "--route", "eps0", "--store",
      "{tmp}/g.zarr"), 2, ("--Q", "swept")),
    (("sweep", "--grid", "sigma_mu=1Pa,2Pa", "--Qmu", "0.5", "--route", "eps0", "--store",
      "{tmp}/g.zarr"), 2, ("--Qmu", "sigma_mu")),
    # malformed files of any shape: the file, the line or key, and the problem
    (("state", "--params", "{tmp}/physical_5.toml"), 2,
     ("physical_5.toml", "'physical' must be a [physical] table", "got 5")),
    (("state", "--params", "{tmp}/dimensionless_5.toml"), 2,
     ("dimensionless_5.toml", "'dimensionless' must be a [dimensionless] table")),
    (("sweep", "--store", "{tmp}/w.zarr", "--points", "{tmp}/wide_row.csv", "--route", "eps0",
      "--quiet"), 2, ("wide_row.csv", "line 3", "2 fields for the 1 of the header")),
    (("sweep", "--store", "{tmp}/w.zarr", "--points", "{tmp}/huge_field.csv", "--route",
      "eps0", "--quiet"), 2, ("huge_field.csv", "line", "field limit")),
    (("fit", "--data", "{tmp}/huge_obs.csv", "--fit", "sigma_mu=-90Pa:90Pa"), 2,
     ("huge_obs.csv", "data row 2", "field limit")),
    (("fit-traces", "{tmp}/huge_trace.csv", "--protocol", "a={tmp}/p.toml", "--fit",
      "sigma_mu=1 Pa:9 Pa"), 2, ("huge_trace.csv", "line 3", "field limit")),
    (("sweep", "--store", "{tmp}/w.zarr", "--points", "{tmp}/latin1_pts.csv", "--route",
      "eps0", "--quiet"), 2, ("latin1_pts.csv", "not UTF-8 text")),
    (("fit", "--data", "{tmp}/latin1_obs.csv", "--fit", "sigma_mu=-90Pa:90Pa"), 2,
     ("latin1_obs.csv", "not UTF-8 text")),
    (("fit-traces", "{tmp}/latin1_trace.csv", "--protocol", "a={tmp}/p.toml", "--fit",
      "sigma_mu=1 Pa:9 Pa"), 2, ("latin1_trace.csv", "not UTF-8 text")),
    (("protocol", "{tmp}/latin1_protocol.toml"), 2, ("latin1_protocol.toml", "not valid TOML",
                                                     "utf-8")),
    (("fit-traces", "{tmp}/t.csv", "--protocols", "{tmp}/latin1_map.toml", "--fit",
      "sigma_mu=1 Pa:9 Pa"), 2, ("latin1_map.toml", "not valid TOML", "utf-8")),
    # outputs checked before the work
    (("phase-diagram", "--store", "{tmp}/pd.zarr", "--grid", "w=0.1,0.2", "--grid",
      "a=0.1,0.2", "--route", "eps0", "--out", "{tmp}/pd.png"), 2, ("exactly Q and eps",)),
    (("phase-diagram", "--store", "{tmp}/pd.zarr", "--grid", "Q=0.01,0.02", "--grid",
      "eps=0.1,0.2", "--route", "eps0", "--out", "{tmp}/pd3"), 2, ("--out", "must end in")),
    (("simulate", "--n-cells", "20", "--t-end", "3.3 s", "--plot", "{tmp}/run.xyz"), 2,
     ("--plot", "must end in")),
    (("simulate", "--n-cells", "20", "--t-end", "3.3 s", "--out", "{tmp}/a.nc", "--plot",
      "{tmp}/a.nc"), 2, ("--plot",)),
    (("simulate", "--n-cells", "20", "--t-end", "3.3 s", "--out", "{tmp}/" + "x" * 250 + ".nc"),
     2, ("--out", "too long")),
    (("protocol", "{tmp}/p.toml", "--plot", "{tmp}/p.txt"), 2, ("--plot", "must end in")),
    # services stay on this machine unless asked
    (("sweep", "--store", "{tmp}/s.zarr", "--grid", "Q=0.01", "--route", "eps0",
      "--dashboard-address", "0.0.0.0:0"), 2, ("--dashboard-address", "no effect")),
]


@pytest.fixture()
def folder(tmp_path):
    for name, text in FILES.items():
        if isinstance(text, bytes):
            (tmp_path / name).write_bytes(text)
        else:
            (tmp_path / name).write_text(text)
    return tmp_path


@pytest.mark.parametrize("entry", CORPUS, ids=[" ".join(e[0])[:60] for e in CORPUS])
def test_a_malformed_input_is_refused_by_name_before_any_work(folder, entry):
    args, code, fragments, limit = (*entry, "64GB")[:4]
    before = sorted(p.name for p in folder.iterdir())
    result = runner.invoke(app, [a.format(tmp=folder) for a in args],
                           env={"NEUROGEL_MEMORY_LIMIT": limit})
    assert result.exit_code == code, result.output
    assert "Traceback" not in result.output and "error:" in result.output
    for fragment in fragments:
        assert fragment in result.output, (fragment, result.output)
    # nothing written, stores and lock files included
    assert sorted(p.name for p in folder.iterdir()) == before


def test_a_comma_list_of_forces_is_read_item_by_item():
    result = runner.invoke(app, ["tow", "--force", "5pN,10 pN", "--force", "20pN", "--route",
                                 "eps0", "--json"])
    assert result.exit_code == 0, result.output
    forces = [r["force_pN"] for r in json.loads(result.output)["responses"]]
    assert forces == pytest.approx([5.0, 10.0, 20.0])


def test_a_force_beyond_the_plausible_range_is_used_with_a_warning():
    result = runner.invoke(app, ["tow", "--force", "50000 pN", "--route", "eps0", "--json"])
    assert result.exit_code == 0
    assert "warning: --force '50000 pN' = 50000 pN lies outside the plausible range" in \
        result.output
    data = json.loads(result.output[result.output.index("{"):])
    assert data["responses"][0]["force_pN"] == pytest.approx(5e4)


@pytest.mark.parametrize("text, magnitude, unit", [
    ("15 um", 15, "um"), ("2.5e-3 Pa*s/m**2", 2.5e-3, "Pa*s/m**2"),
    ("20 um/min", 20, "um/min"), ("-4.7 Pa", -4.7, "Pa"), ("1e6 Pa s", 1e6, "Pa*s"),
    ("0.06 um^2/s", 0.06, "um**2/s"), (".5 h", 0.5, "h"), ("7", 7, "dimensionless"),
    ("3 hours", 3, "hour"),
])
def test_the_parser_reads_a_number_and_registry_units(text, magnitude, unit):
    """The units are those pint's own parser gives for the unit text alone."""
    q = parse_quantity(text, "x")
    assert q.magnitude == magnitude and q.units == registry().Unit(unit)


@pytest.mark.parametrize("text", [
    "1/0 pN", "10**400 pN", "(1 pN", "10**10**9 pN", "pN", "1e400 pN", "2*3 pN", "1 pN**10",
    "1 pN)", "1 foo", "nan pN", "inf pN", "1 pN/", "__import__('os') pN", "1" * 101,
])
def test_the_parser_evaluates_nothing(text):
    with pytest.raises(ParameterError, match="'x': cannot read|x: cannot read"):
        parse_quantity(text, "x")


def test_every_plausible_range_lies_inside_the_range_of_physical_sense():
    for name, (low, high) in PLAUSIBLE.items():
        sense_low, sense_high = SENSIBLE[name]
        assert sense_low <= low <= high <= sense_high, name
    for name, entry in TABLE_I.items():  # Table I's own (finite) ranges are plausible
        if not math.isfinite(entry.high - entry.low):
            continue
        low, high = PLAUSIBLE[name]
        assert low <= entry.low and entry.high <= high, name
    assert SENSIBLE["L"][1] == SENSIBLE["diameter"][1] == 1.0  # lengths within a metre


def test_workers_never_exceed_the_cores_nor_the_points():
    cores = available_cores()
    assert check_workers(None, 10**6) == cores
    assert check_workers(cores, 2) == min(cores, 2)
    assert check_workers(10**5, 3, scheduler="tcp://cluster:8786") == 3
    with pytest.raises(ParameterError, match="--workers"):
        check_workers(cores + 1, 10**6)
    with pytest.raises(ParameterError, match="--workers"):
        check_workers(cores + 1, 10**6, scheduler="local")


def test_the_lock_holder_file_never_follows_a_link(tmp_path):
    """`ln -s victim.txt .lk.zarr.lock.json; neurogel sweep --store lk.zarr` wrote the victim."""
    victim = tmp_path / "victim.txt"
    victim.write_text("mine")
    for name in (".lk.zarr.lock.json", ".lk.zarr.lock"):
        link = tmp_path / name
        link.symlink_to(victim)
        result = runner.invoke(app, ["sweep", "--store", str(tmp_path / "lk.zarr"), "--grid",
                                     "Q=0.01", "--route", "eps0", "--workers", "1", "--quiet"])
        assert result.exit_code == 2 and "symbolic link" in result.output, result.output
        assert victim.read_text() == "mine" and not (tmp_path / "lk.zarr").exists()
        link.unlink()


def test_an_output_below_a_linked_folder_is_refused(tmp_path):
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "real")
    for args in (("simulate", "--n-cells", "20", "--t-end", "3.3 s", "--out",
                  str(tmp_path / "link" / "a.nc")),
                 ("sweep", "--store", str(tmp_path / "link" / "s.zarr"), "--grid", "Q=0.01",
                  "--route", "eps0", "--workers", "1", "--quiet")):
        result = runner.invoke(app, list(args))
        assert result.exit_code == 2 and "symbolic link" in result.output, result.output
    assert list((tmp_path / "real").iterdir()) == []


def test_overwrite_never_removes_a_file_that_is_not_the_stores(tmp_path):
    """A forged `neurogel_version` marker made thesis.tex deletable; a store holding
    my_notes.txt lost it."""
    forged = tmp_path / "forged.zarr"
    forged.mkdir()
    (forged / "zarr.json").write_text(json.dumps(
        {"zarr_format": 3, "node_type": "group", "attributes": {"neurogel_version": "0"}}))
    (forged / "thesis.tex").write_text("years of work")
    store = tmp_path / "s.zarr"
    made = runner.invoke(app, ["sweep", "--store", str(store), "--grid", "Q=0.01,0.02",
                               "--route", "eps0", "--workers", "1", "--quiet"])
    assert made.exit_code == 0, made.output
    (store / "Q" / "my_notes.txt").write_text("notes")
    for target, kept in ((forged, forged / "thesis.tex"), (store, store / "Q" / "my_notes.txt")):
        result = runner.invoke(app, ["simulate", "--n-cells", "20", "--t-end", "3.3 s", "--out",
                                     str(target), "--overwrite"])
        assert result.exit_code == 2 and kept.name in result.output, result.output
        assert kept.is_file()
    (store / "Q" / "my_notes.txt").unlink()  # a store of its own files only is replaced
    result = runner.invoke(app, ["simulate", "--n-cells", "20", "--t-end", "3.3 s", "--out",
                                 str(store), "--overwrite", "--json"])
    assert result.exit_code in (0, 1), result.output
    assert not (store / "done").exists() and (store / "zarr.json").is_file()


def test_the_dask_dashboard_listens_on_the_loopback_by_default():
    from neurogel.sweep.cluster import DASHBOARD_ADDRESS, hosted_client

    assert DASHBOARD_ADDRESS.startswith("127.0.0.1:")
    with hosted_client(1) as client:
        assert client.scheduler.address.startswith("tcp://127.0.0.1:")
        assert client.dashboard_link.startswith("http://127.0.0.1:")


def test_a_public_dashboard_is_announced(tmp_path):
    result = runner.invoke(app, ["sweep", "--store", str(tmp_path / "s.zarr"), "--grid",
                                 "Q=0.01,0.02", "--route", "eps0", "--executor", "dask",
                                 "--workers", "1", "--dashboard-address", "0.0.0.0:0",
                                 "--quiet", "--json"])
    assert result.exit_code == 0, result.output
    assert "warning: --dashboard-address 0.0.0.0 serves the Dask dashboard to every machine" \
        in result.output


_QUANTITY_TEXT = st.text(alphabet="0123456789.eE+-*/^() _pNumPas", max_size=24)


@settings(max_examples=200, deadline=None)
@given(text=_QUANTITY_TEXT)
def test_any_quantity_text_is_read_or_refused_never_evaluated(text):
    """Whatever the text, the parser returns a finite quantity or a ParameterError naming
    what was given, at once (``10**10**9`` never runs)."""
    try:
        q = parse_quantity(text, "--force")
    except ParameterError as exc:
        assert "--force" in str(exc)
    else:
        assert math.isfinite(float(q.magnitude))
        assert not set(text) & set("()^") or "^" in text  # a parenthesis is never accepted


@settings(max_examples=25, deadline=None)
@given(text=_QUANTITY_TEXT)
def test_any_force_text_exits_0_or_2_without_a_traceback(text):
    result = runner.invoke(app, ["tow", "--force", text, "--route", "eps0", "--json"])
    assert result.exit_code in (0, 2), result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)


def test_a_store_holding_a_link_is_not_resumed(tmp_path):
    """A link planted inside a store would make the sweep write where it points."""
    store = tmp_path / "s.zarr"
    args = ["sweep", "--store", str(store), "--grid", "Q=0.01,0.02", "--route", "eps0",
            "--workers", "1", "--quiet"]
    assert runner.invoke(app, args).exit_code == 0
    (tmp_path / "elsewhere").mkdir()
    (store / "Q" / "sneaky").symlink_to(tmp_path / "elsewhere")
    result = runner.invoke(app, args)
    assert result.exit_code == 2 and "symbolic link" in result.output, result.output


def test_a_sweep_starts_no_more_processes_than_blocks(tmp_path, monkeypatch):
    """`--workers 40` started 40 processes for 2 points."""
    from neurogel.parameters import Dimensionless
    from neurogel.sweep import engine
    from neurogel.sweep.grid import Grid, parse_axis

    started = []
    monkeypatch.setattr(engine, "_local", lambda tasks, n: started.append(n)
                        or engine._serial(tasks))
    grid = Grid(Dimensionless(), (parse_axis("Q=0.01,0.02,0.03"),))
    summary = engine.run_sweep(grid, "eps0", tmp_path / "s.zarr", workers=40)
    blocks = len(list(grid.blocks(summary.store.chunks)))
    assert summary.computed == 3 and started == [blocks] and blocks <= 3


def test_a_failed_coupled_run_reports_null_values_and_its_reason():
    """``state --route simulation --Qc 1000``: the run fails; the length was the initial one
    (99.5, 44.5 um) beside state "failed" and an empty message."""
    result = runner.invoke(app, ["state", "--route", "simulation", "--Qc", "1000", "--json"])
    assert result.exit_code == 1, result.output
    out = json.loads(result.stdout)
    assert out["state"] == "failed" and out["message"]
    assert out["length"] is None and out["velocity"] is None and "length_um" not in out


def test_a_huge_budget_does_not_raise_the_step_floor():
    """``simulate --t-end '1e300 s'`` failed with "the step fell below 1e+286": the floor is
    1e-14 of the shorter of the budget and the model's time scale; the run decides."""
    result = runner.invoke(app, ["simulate", "--Q", "0.1", "--t-end", "1e300 s", "--n-cells",
                                 "32", "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.stdout)
    assert out["state"] == "motile" and out["velocity"] > 0


def test_a_failed_run_prints_no_length_in_any_unit_system():
    """``simulate --l0 '4.47e-10 um'`` fails (the step floor): ``length`` was null beside
    ``length_um`` and ``final_length_um`` 4.47e-10; now every length and velocity is null."""
    result = runner.invoke(app, ["simulate", "--Q", "0.04", "--l0", "4.47e-10 um",
                                 "--n-cells", "32", "--json"])
    assert result.exit_code == 1, result.output
    out = json.loads(result.stdout)
    assert out["state"] == "failed" and out["message"]
    assert not [k for k in out if k.startswith(("length", "final_length", "velocity",
                                                 "final_velocity")) and out[k] is not None]



def test_a_sweep_none_of_whose_points_is_decided_exits_1(tmp_path):
    """``counts {'failed': 3}`` exited 0.  At eps = 1e-300 and 1e-200 the full model's
    stalling threshold does not converge: both points fail, and the sweep (and its resume)
    exits 1 with its counts, as does a phase diagram of such points; a sweep with a decided
    point still answers (exit 0)."""
    store = tmp_path / "f.zarr"
    args = ["sweep", "--store", str(store), "--grid", "eps=1e-300,1e-200", "--route", "full",
            "--workers", "1", "--quiet", "--json"]
    for _ in range(2):  # computed, then resumed
        result = runner.invoke(app, args)
        assert result.exit_code == 1, result.output
        assert json.loads(result.stdout)["counts"] == {"failed": 2}
        assert "error: no point of the sweep was decided" in result.stderr
    pd = runner.invoke(app, ["phase-diagram", "--store", str(tmp_path / "pd.zarr"), "--grid",
                             "Q=0.01,0.02", "--grid", "eps=1e-300,1e-200", "--route", "full",
                             "--out", str(tmp_path / "pd.png"), "--quiet", "--json"])
    assert pd.exit_code == 1, pd.output
    assert json.loads(pd.stdout)["counts"] == {"failed": 4} and json.loads(pd.stdout)["m_fit"] \
        is None
    assert "error: no point of the sweep was decided" in pd.stderr
    mixed = runner.invoke(app, ["sweep", "--store", str(tmp_path / "m.zarr"), "--grid",
                                "eps=1e-300,0.01", "--route", "full", "--workers", "1",
                                "--quiet", "--json"])
    assert mixed.exit_code == 0, mixed.output
    counts = json.loads(mixed.stdout)["counts"]
    assert counts.get("failed") == 1 and sum(counts.values()) == 2


def test_a_fit_whose_data_do_not_determine_a_parameter_exits_1(tmp_path):
    """``velocity,-1e30,10,1``: at a tip force of -1e30 pN the velocity does not depend on
    sigma_mu (a zero Jacobian column); the fit gave 63.1 Pa with std null, status 0, exit 0.
    It now exits 1 with the status UNDETERMINED, a message naming the parameter and no
    value for it."""
    from neurogel.results import Status

    data = tmp_path / "v.csv"
    data.write_text("observable,force_pN,value,sigma\nvelocity,-1e30,10,1\n")
    result = runner.invoke(app, ["fit", "--data", str(data), "--fit", "sigma_mu=-90Pa:90Pa",
                                 "--json"])
    assert result.exit_code == 1, result.output
    out = json.loads(result.stdout)
    assert out["status"] == Status.UNDETERMINED < 0
    assert "do not determine ['sigma_mu']" in out["message"]
    assert out["parameters"]["sigma_mu"] == {"value": None, "std": None, "low": None,
                                             "high": None, "unit": "Pa"}
