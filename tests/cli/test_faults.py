"""Fault suite of the command line: nothing lost, bounded work, honest failures, every input
used or refused, no tracebacks for ordinary failures (docs/guarantees.md).

Each test quotes the faulty command it guards against.
"""

from __future__ import annotations

import json
import math
import socket

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from typer.testing import CliRunner

from neurogel.cli.main import app

runner = CliRunner()


def invoke(*args: str, env: dict[str, str] | None = None):
    return runner.invoke(app, list(args), env=env)


def no_traceback(result) -> bool:
    """The command ended through the exit-code policy (no exception escaped)."""
    return (result.exception is None or isinstance(result.exception, SystemExit)) \
        and "Traceback" not in result.output


def refused(result, *names: str) -> bool:
    """Exit 2, one ``error:`` line naming every one of ``names``, no traceback."""
    return (result.exit_code == 2 and no_traceback(result) and "error:" in result.output
            and all(n in result.output for n in names))


def sweep_store(path, *grid: str) -> None:
    result = invoke("sweep", "--route", "eps0", *(a for g in grid for a in ("--grid", g)),
                    "--store", str(path), "--workers", "1", "--quiet")
    assert result.exit_code == 0, result.output


# ------------------------------------------------------------------ outputs never destroy
def test_simulate_out_refuses_to_replace_a_sweep_store(tmp_path):
    """`cp -r refsim.zarr s.zarr && neurogel simulate --Q 0.1 --out s.zarr` replaced it."""
    store = tmp_path / "s.zarr"
    sweep_store(store, "Q=0.04,0.05")
    before = sorted(p.relative_to(store) for p in store.rglob("*"))
    result = invoke("simulate", "--Q", "0.1", "--n-cells", "20", "--t-end", "17 s", "--out",
                    str(store))
    assert refused(result, "--out", "exists", "--overwrite")
    assert sorted(p.relative_to(store) for p in store.rglob("*")) == before


def test_uq_out_never_empties_a_folder_it_did_not_write(tmp_path):
    """`uq --out mydata.zarr` deleted mydata.zarr/sub/results.csv."""
    mine = tmp_path / "mydata.zarr" / "sub" / "results.csv"
    mine.parent.mkdir(parents=True)
    mine.write_text("a,b\n1,2\n")
    for extra in ((), ("--overwrite",)):
        result = invoke("uq", "--n", "8", "--out", str(tmp_path / "mydata.zarr"), *extra)
        assert refused(result, "--out"), result.output
        assert mine.read_text() == "a,b\n1,2\n"


def test_simulate_out_does_not_follow_a_symbolic_link(tmp_path):
    """`simulate --out link.nc`, a link to another file, overwrote the target."""
    target = tmp_path / "precious.nc"
    target.write_bytes(b"not mine to replace")
    link = tmp_path / "link.nc"
    link.symlink_to(target)
    result = invoke("simulate", "--n-cells", "20", "--t-end", "3.3 s", "--out", str(link))
    assert refused(result, "--out", "symbolic link")
    assert target.read_bytes() == b"not mine to replace" and link.is_symlink()


@pytest.mark.parametrize("command", [
    ("simulate", "--n-cells", "16", "--t-end", "1.7 s", "--out", "{}.nc"),
    ("simulate", "--n-cells", "16", "--t-end", "1.7 s", "--plot", "{}.png"),
    ("uq", "--n", "8", "--out", "{}.nc"),
])
def test_existing_outputs_are_kept_unless_overwrite(tmp_path, command):
    """`simulate --out/--plot`, `uq --out` overwrote existing files without a word."""
    name = str(tmp_path / "result")
    args = [a.format(name) for a in command]
    target = next(a for a in args if a.startswith(name))
    with open(target, "wb") as fh:
        fh.write(b"old")
    assert refused(invoke(*args), "exists", "--overwrite")
    with open(target, "rb") as fh:
        assert fh.read() == b"old"
    result = invoke(*args, "--overwrite")
    assert result.exit_code in (0, 1), result.output   # an undecided short run exits 1
    with open(target, "rb") as fh:
        assert fh.read() != b"old"
    assert [p.name for p in tmp_path.iterdir()] == [target.rsplit("/", 1)[1]]


def test_phase_diagram_out_is_kept_unless_overwrite(tmp_path):
    store, out = tmp_path / "pd.zarr", tmp_path / "pd.png"
    out.write_bytes(b"old")
    result = invoke("phase-diagram", "--route", "metamodel", "--grid", "Q=0:0.06:4",
                    "--grid", "eps=1e-3,1", "--store", str(store), "--out", str(out),
                    "--workers", "1", "--quiet")
    assert refused(result, "--out", "exists")
    assert out.read_bytes() == b"old" and not store.exists()   # refused before any work


def test_missing_output_folder_is_refused_before_the_computation(tmp_path):
    """`simulate --out nodir/run.nc` printed a traceback after the whole computation."""
    result = invoke("simulate", "--out", str(tmp_path / "nodir" / "run.nc"))
    assert refused(result, "--out", "does not exist")
    assert "simulation" not in result.output   # no result table: nothing was computed


# ------------------------------------------------------------------------- bounded work
@pytest.mark.parametrize("args, option", [
    (("simulate", "--n-cells", "100000000"), "--n-cells 100000000"),
    (("simulate", "--n-saves", "100000000"), "--n-saves 100000000"),
    (("velocity", "--n", "20000"), "--n 20000"),
    (("stability", "--n", "20000"), "--n 20000"),
    (("sweep", "--store", "{}", "--grid", "Q=0:0.06:100000000"), "--grid Q=0:0.06:100000000"),
    (("uq", "--n", "100000000"), "--n 100000000"),
    (("sensitivity", "--n", "100000000"), "--n 100000000"),
])
def test_work_beyond_the_memory_limit_is_refused_before_it_starts(tmp_path, args, option):
    """Each of these grew to gigabytes until killed."""
    store = tmp_path / "s.zarr"
    result = invoke(*(a.format(store) for a in args))
    assert refused(result, option, "NEUROGEL_MEMORY_LIMIT")
    assert not store.exists()


def test_the_memory_limit_is_configurable():
    result = invoke("simulate", "--n-cells", "400", env={"NEUROGEL_MEMORY_LIMIT": "64KB"})
    assert refused(result, "--n-cells 400", "64 KB")
    assert refused(invoke("simulate", env={"NEUROGEL_MEMORY_LIMIT": "plenty"}),
                   "NEUROGEL_MEMORY_LIMIT")


# ------------------------------------------------------------------------ honest failures
def test_no_static_state_at_Q_equal_Qmu_even_at_tiny_eps():
    """`simulate --Q 0.03 --eps 1e-8` (Q = Qmu) said static, l = 0.303; every other route
    says no static state exists there."""
    result = invoke("simulate", "--Q", "0.03", "--eps", "1e-8", "--json")
    data = json.loads(result.stdout)
    assert data["state"] in ("collapse", "undecided")
    assert result.exit_code == (0 if data["state"] == "collapse" else 1)


def test_a_failed_simulation_reports_no_velocity():
    """`simulate --a 1e6` failed at t = 0 yet reported a velocity of 10175.  With its first
    step taken from the initial rates it now collapses there, as every route says (Q = 0 <
    Qmu); at a = 1e12 the density leaves (0, inf), and that run must report no values."""
    result = invoke("simulate", "--a", "1e6", "--json")
    assert result.exit_code == 0 and json.loads(result.stdout)["state"] == "collapse"
    result = invoke("simulate", "--a", "1e12", "--json")
    data = json.loads(result.stdout)
    assert result.exit_code == 1 and data["state"] == "failed"
    assert data["velocity"] is None and data["length"] is None and data["message"]


@pytest.mark.parametrize("args", [("--Q", "50"), ("--Q", "0.1", "--w", "0.999")])
def test_velocity_failure_is_null_and_exits_1(args):
    """`velocity --Q 50` and `--Q 0.1 --w 0.999` said "velocity": 0.0 and exited 0."""
    result = invoke("velocity", *args, "--n", "32", "--json")
    data = json.loads(result.stdout)
    assert result.exit_code == 1 and data["state"] == "failed" and data["status"] < 0
    assert data["velocity"] is None and data["velocity_um_per_h"] is None and data["message"]


def test_stability_failure_claims_no_stability():
    """`stability --Q 0.045 --eps 1e-8` had status -2 but said stable false, n_unstable 0."""
    result = invoke("stability", "--Q", "0.045", "--eps", "1e-8", "--json")
    data = json.loads(result.stdout)
    assert result.exit_code == 1 and data["status"] < 0 and data["message"]
    assert data["stable"] is None and data["n_unstable"] is None


def test_state_full_failure_says_why_and_exits_1():
    """`state --a 1e6 --method full` said failed with no reason (and exited 0).  (At
    eps = 1e-3 the coupling now never solves the wave at Q_gc, where it failed, and answers:
    see the next test; at eps = 1e-6 the coupled wave answers where a wave on the way of
    the coupling equation failed: see the test after it.  At w = 0.999 both fail.)"""
    result = invoke("state", "--a", "1e6", "--w", "0.999", "--route", "full", "--json")
    data = json.loads(result.stdout)
    assert result.exit_code == 1 and data["state"] == "failed"
    assert "did not converge" in data["message"]


def test_state_full_at_a_1e6_agrees_with_the_coupled_simulation():
    """Second method: the long-time limit of the coupled time-dependent run."""
    from neurogel.neurite.whole import neurite_state
    from neurogel.parameters import PAPER_DEFAULTS

    result = invoke("state", "--a", "1e6", "--route", "full", "--json")
    data = json.loads(result.stdout)
    assert result.exit_code == 0 and data["state"] == "motile"
    run = neurite_state(PAPER_DEFAULTS.replace(a=1e6), "simulation")
    assert run.state.value == "motile"
    assert data["velocity"] == pytest.approx(run.velocity, rel=1e-5)
    assert data["Q_tip"] == pytest.approx(run.Q_tip, rel=1e-3)


def test_state_full_at_a_1e6_eps_1e_6_is_the_wave_at_its_own_tip_load():
    """The coupled wave answers where the coupling equation failed on its way (and the
    coupled simulation fails); second method: the fixed-load wave at the answer's tip load,
    on a finer mesh, moves at the answer's velocity within the mesh error at n = 64."""
    from neurogel.axoplasm import solve_travelling_wave
    from neurogel.parameters import PAPER_DEFAULTS

    result = invoke("state", "--a", "1e6", "--eps", "1e-6", "--route", "full", "--json")
    data = json.loads(result.stdout)
    assert result.exit_code == 0 and data["state"] == "motile"
    p = PAPER_DEFAULTS.replace(a=1e6, eps=1e-6, Q=data["Q_tip"])
    wave = solve_travelling_wave(p, n=128)
    assert wave.success and data["velocity"] == pytest.approx(wave.velocity, rel=1e-6)


def test_static_near_w_1_answers_instead_of_a_math_domain_error():
    """`static --Q 0.1 --w 0.999` printed `error: math domain error` and exited 2."""
    result = invoke("static", "--Q", "0.1", "--w", "0.999", "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["state"] == "static" and data["status"] == 0
    assert 0.0 < data["length"] < math.inf


def test_decided_answers_exit_0_whatever_the_state():
    for args in (("static", "--Q", "0.0"), ("static", "--Q", "0.04"), ("state",),
                 ("threshold",)):
        assert invoke(*args).exit_code == 0, args


# -------------------------------------------------------------- every input used or refused
def test_params_file_with_both_tables_is_refused(tmp_path):
    """`--params` with [physical] and [dimensionless] silently ignored one."""
    f = tmp_path / "both.toml"
    f.write_text('[physical]\nE = "300 Pa"\n[dimensionless]\na = 0.2\n')
    assert refused(invoke("params", "--params", str(f)), "both", "[physical]",
                   "[dimensionless]")


def test_params_given_a_folder_is_refused(tmp_path):
    """`--params DIR` printed a traceback."""
    folder = tmp_path / "p.toml"
    folder.mkdir()
    assert refused(invoke("state", "--params", str(folder)), "not a file")


@pytest.mark.parametrize("args", [
    ("uq", "--n", "8", "--vary", "chi_cbar", "--fix", "chi_cbar=90 Pa"),
    ("uq", "--n", "8", "--fix", "chi_cbar=90 Pa"),
    ("sensitivity", "--n", "8", "--vary", "E", "--fix", "E=300 Pa"),
])
def test_fix_of_a_varied_parameter_is_refused(args):
    """`uq --vary chi_cbar --fix chi_cbar=90` ignored the --fix."""
    assert refused(invoke(*args), "--fix", "chi_cbar" if "chi_cbar=90 Pa" in args else "E")


def test_fix_of_a_fitted_parameter_is_refused(tmp_path):
    """`fit --fit sigma_mu=... --fix sigma_mu=5` ignored the --fix."""
    data = tmp_path / "obs.csv"
    data.write_text("observable,force_pN,value\nvelocity,0,10\n")
    result = invoke("fit", "--data", str(data), "--fit", "sigma_mu=1Pa:20Pa", "--fix",
                    "sigma_mu=5 Pa")
    assert refused(result, "--fix", "sigma_mu", "--fit")


def test_grid_with_an_empty_value_is_refused(tmp_path):
    """`--grid Q=0.01,,0.02` dropped the empty value."""
    store = tmp_path / "s.zarr"
    for spec in ("Q=0.01,,0.02", "Q=0.01,0.02,", "Q=,0.01"):
        assert refused(invoke("sweep", "--store", str(store), "--grid", spec), "--grid",
                       "empty value")
    assert not store.exists()


def test_points_with_a_repeated_column_is_refused(tmp_path):
    """A `--points` CSV with header `Q,Q` kept one of the two columns."""
    pts = tmp_path / "pts.csv"
    pts.write_text("Q,Q\n0.01,0.02\n")
    assert refused(invoke("sweep", "--store", str(tmp_path / "s.zarr"), "--points", str(pts)),
                   "--points", "Q")


# ------------------------------------------------ no tracebacks for ordinary failures
def test_a_corrupt_chunk_is_reported_in_one_line(tmp_path):
    """A corrupt zarr chunk gave a traceback."""
    store = tmp_path / "s.zarr"
    sweep_store(store, "Q=0.04,0.05")
    chunks = [p for p in (store / "state").rglob("*") if p.is_file() and p.name != "zarr.json"]
    assert chunks
    for chunk in chunks:
        chunk.write_bytes(b"\x00garbage")
    result = invoke("sweep", "--route", "eps0", "--grid", "Q=0.04,0.05", "--store",
                    str(store), "--workers", "1", "--quiet")
    assert result.exit_code != 0 and no_traceback(result)
    assert "damaged" in result.output or "corrupt" in result.output


def test_a_store_in_a_missing_folder_is_refused(tmp_path):
    result = invoke("sweep", "--route", "eps0", "--grid", "Q=0.04", "--store",
                    str(tmp_path / "nodir" / "s.zarr"))
    assert refused(result, "--store", "does not exist")


def test_an_unreachable_scheduler_fails_quickly_and_writes_nothing(tmp_path):
    """An unreachable --scheduler failed after 30 s with a traceback, leaving an empty store."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    store = tmp_path / "s.zarr"
    result = invoke("sweep", "--route", "eps0", "--grid", "Q=0.04", "--store", str(store),
                    "--scheduler", f"tcp://127.0.0.1:{port}", "--quiet")
    assert refused(result, "--scheduler", "could not be reached")
    # only the (empty, reusable) lock file beside the store remains
    assert not store.exists() and [p.name for p in tmp_path.iterdir()] == [".s.zarr.lock"]


def test_explore_on_a_port_in_use_or_a_bad_host_says_so():
    pytest.importorskip("panel")
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = str(s.getsockname()[1])
        assert refused(invoke("explore", "--port", port), "--port", port)
    assert refused(invoke("explore", "--host", "no-such-host.invalid"), "--host")


def test_explore_warns_when_it_listens_beyond_localhost(monkeypatch):
    pytest.importorskip("panel")
    from neurogel.explorer import server

    calls = []
    monkeypatch.setattr(server, "serve", lambda **kw: calls.append(kw))
    result = invoke("explore", "--host", "0.0.0.0", "--port", "0")
    assert result.exit_code == 0 and calls and "warning" in result.output
    assert "network" in result.output
    quiet = invoke("explore", "--port", "0")
    assert quiet.exit_code == 0 and "warning" not in quiet.output


# ------------------------------------------------------------------ property-based checks
_GROUPS = {"--a": "a", "--eps": "eps", "--w": "w"}
_BAD = {"--a": st.floats(max_value=0.0) | st.sampled_from(["nan", "inf", "-inf"]),
        "--eps": st.floats(max_value=0.0) | st.sampled_from(["nan", "inf"]),
        "--w": st.floats(min_value=1.0) | st.floats(max_value=0.0) | st.just("nan")}
_FAST = ["params", "state", "static", "threshold", "treat --drug taxol --dose 0.5"]


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(command=st.sampled_from(_FAST), option=st.sampled_from(sorted(_BAD)), data=st.data())
def test_an_invalid_parameter_is_refused_by_name(command, option, data):
    value = data.draw(_BAD[option])
    text = value if isinstance(value, str) else repr(value)
    result = invoke(*command.split(), option, text)
    assert refused(result, f"'{_GROUPS[option]}'"), result.output


_SPEC_TEXT = st.text(alphabet="Qeps=:,.-0123456789logxz ", max_size=16)


@settings(max_examples=40, deadline=None)
@given(spec=_SPEC_TEXT)
def test_any_grid_spec_is_refused_by_name(spec):
    """A --grid spec is refused naming --grid, or (when it parses) the sweep goes on to the
    store, refused here because its folder is missing; never a traceback."""
    result = invoke("sweep", "--store", "/nonexistent-folder/s.zarr", "--grid", spec)
    assert refused(result, "--grid") or refused(result, "--store", "does not exist")


@settings(max_examples=30, deadline=None)
@given(spec=st.text(alphabet="EchizLtau_=:0123456789.elogunifrm- ", max_size=20))
def test_any_vary_spec_is_used_or_refused(spec):
    from neurogel.parameters import ParameterError
    from neurogel.uq.space import parse_range

    try:
        r = parse_range(spec, "uniform")
    except ParameterError as exc:
        assert str(exc)
    else:
        assert r.name == spec.partition("=")[0].strip()
