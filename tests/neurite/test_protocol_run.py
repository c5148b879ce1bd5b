"""Protocol runs checked against the steady routes, the linear stability and a plain run.

The parameters (eps = 0.2, Qmu = 0.03, Qc = 0.3, the other groups of Table I) give a static
neurite that settles in hours of physical time; a contractility step to chi_cbar = 75 Pa
(Qc = 0.25) keeps it static (longer), to 30 Pa (Qc = 0.1) makes it motile (full route:
Q_s < Q_gc).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from conftest import FULL
from neurogel.axoplasm import SolverOptions, simulate
from neurogel.axoplasm.stability import static_stability
from neurogel.neurite.dynamics import neurite_problem
from neurogel.neurite.protocol_run import run_protocol
from neurogel.neurite.protocols import Event, Protocol
from neurogel.neurite.whole import solve_neurite_full
from neurogel.parameters import Dimensionless, ParameterError
from neurogel.physical import PhysicalParameters
from neurogel.results import STATE_CODES, State, Status

BASE = PhysicalParameters.from_dimensionless(Dimensionless(eps=0.2, Qmu=0.03, Qc=0.3))
GROUPS = BASE.to_dimensionless()   # with the growth cone's finite length L of Table I
SCALES = BASE.scales


@pytest.mark.parametrize("chi, duration, state", [(75.0, "100 h", State.STATIC),
                                                  (30.0, "20 h", State.MOTILE)])
def test_after_a_step_the_run_settles_on_the_steady_full_route(chi, duration, state):
    prot = Protocol(duration, [Event.parameter("chi_cbar", f"{chi} Pa", at="1 h")], base=BASE)
    full = solve_neurite_full(BASE.replace(chi_cbar=f"{chi} Pa").to_dimensionless()).state
    assert full.state is state
    res = run_protocol(prot, n_cells=64, n_saves=11)
    assert res.success and res.state is state
    ds = res.dataset
    assert ds.state.values[-1] == STATE_CODES[state]
    if state is State.STATIC:
        decided = res.runs[-2].length * SCALES.length.magnitude   # extrapolated in time
        for length in (decided, ds.length.values[-1]):   # both within the spatial error
            assert length == pytest.approx(full.length * SCALES.length.magnitude, rel=5e-3)
    else:
        assert ds.velocity.values[-1] == pytest.approx(
            full.velocity * SCALES.velocity.magnitude, rel=5e-3)
        assert ds.tip_load.values[-1] == pytest.approx(full.Q_tip, rel=1e-3)


@pytest.mark.slow
def test_the_settled_static_length_converges_at_second_order_in_space():
    chi = 75.0
    prot = Protocol("100 h", [Event.parameter("chi_cbar", f"{chi} Pa", at="1 h")], base=BASE)
    exact = solve_neurite_full(BASE.replace(chi_cbar=f"{chi} Pa").to_dimensionless()).state.length
    cells = (32, 64, 128) if FULL else (32, 64)
    errors = [abs(run_protocol(prot, n_cells=n, n_saves=3).runs[-2].length - exact)
              for n in cells]
    orders = [math.log2(a / b) for a, b in zip(errors[:-1], errors[1:], strict=True)]
    assert all(1.7 < q < 2.4 for q in orders), (errors, orders)


def test_a_small_force_step_relaxes_at_the_rate_of_the_leading_eigenvalue():
    """Towed (fixed load), a 0.2 % force step: after the fast modes (rates >= 20 eta/E) have
    died out, ``|l - l_s|`` decays at the leading rate of the linearised problem."""
    Q0, Q1 = 0.04, 0.04 * 1.002
    prot = Protocol("12 h", [Event.force(SCALES.force(Q1), at="0.5 h")], base=BASE,
                    initial_force=SCALES.force(Q0))
    # no polish and a strict static tolerance keep the decision (and the run that follows
    # it) late
    res = run_protocol(prot, n_cells=64, save_every="0.1 h", static_tol=1e-9, polish=False)
    assert res.success and res.state is State.STATIC
    rate = static_stability(GROUPS.replace(Q=Q1)).leading_rate
    hours = SCALES.time.to("h").magnitude
    ds = res.dataset
    decided = res.runs[-2]                                   # the run that decided static
    window = (ds.time.values >= 0.7) & (ds.state.values == STATE_CODES[State.UNDECIDED])
    t = ds.time.values[window]
    dl = np.abs(ds.length.values[window] - decided.length * SCALES.length.magnitude)
    assert window.sum() >= 10 and dl[0] / dl[-1] > 100.0     # more than four e-folds seen
    fitted = -np.polyfit(t, np.log(dl), 1)[0] * hours          # per unit time eta/E
    assert fitted == pytest.approx(rate, rel=2e-3)
    assert decided.rate == pytest.approx(rate, rel=2e-3)     # the solver's own estimate
    assert ds.tip_load.values[-1] == pytest.approx(Q1, rel=1e-12)


def _plain(duration_h: float, l0_um: float, save_h: np.ndarray, n_cells: int) -> np.ndarray:
    hours = SCALES.time.to("h").magnitude
    prob = neurite_problem(GROUPS, l0_um / SCALES.length.magnitude, duration_h / hours)
    res = simulate(prob, SolverOptions(n_cells=n_cells, decide=False), save_times=save_h / hours)
    return np.asarray(res.snapshots.data["length"]) * SCALES.length.magnitude


@pytest.mark.parametrize("events", [
    [],
    [Event.drug("BDM", 0.0, at="2 h"), Event.parameter("chi_cbar", BASE.chi_cbar, at="4 h"),
     Event.drug("BDM", 0.0, at="6 h", over="1 h")],
], ids=["no events", "events that change nothing"])
def test_a_protocol_that_changes_nothing_equals_a_plain_run(events):
    prot = Protocol("10 h", events, base=BASE)
    res = run_protocol(prot, start="fresh", l0="2 um", n_cells=64, n_saves=21)
    ds = res.dataset.sel(time=np.linspace(0.0, 10.0, 21))
    plain = _plain(10.0, 2.0, ds.time.values, 64)
    np.testing.assert_allclose(ds.length.values, plain, rtol=3e-5)
    assert res.state is State.STATIC


def test_a_ramp_as_a_staircase_converges_at_second_order_in_its_steps():
    finals = []
    for n in (2, 4, 8, 16):
        prot = Protocol("3 h", [Event.parameter("chi_cbar", "60 Pa", at="0.5 h", over="1 h")],
                        base=BASE, ramp_steps=n)
        finals.append(run_protocol(prot, n_cells=32, n_saves=4).dataset.length.values)
    diffs = [np.max(np.abs(a - b)) for a, b in zip(finals[:-1], finals[1:], strict=True)]
    ratios = [a / b for a, b in zip(diffs[:-1], diffs[1:], strict=True)]
    assert all(3.2 < r < 4.8 for r in ratios), (diffs, ratios)


def test_a_run_that_fails_mid_protocol_keeps_its_trace_and_says_where():
    prot = Protocol("10 h", [Event.drug("blebbistatin", 1.0, at="1 h")], base=BASE)
    res = run_protocol(prot, n_cells=32, n_saves=11, max_steps=60)
    assert not res.success and res.status is Status.MAX_ITERATIONS
    assert res.state is State.FAILED
    assert "segment 2 (1 h to 10 h, after blebbistatin dose 1 at 1 h)" in res.message
    assert "max_steps = 60" in res.message
    ds = res.dataset
    assert ds.time.values.tolist() == [0.0, 1.0]                 # what was computed stays
    assert np.all(np.isfinite(ds.length.values))
    assert 1.0 < res.t_final < 10.0
    assert ds.attrs["status"] == int(Status.MAX_ITERATIONS)


def test_a_collapse_ends_the_protocol_at_its_instant():
    prot = Protocol("30 h", [Event.drug("nocodazole", 1.0, at="1 h")], base=BASE)
    res = run_protocol(prot, n_cells=32, n_saves=31)
    assert res.success and res.state is State.COLLAPSE and res.status is Status.EVENT
    assert "collapsed in segment 2" in res.message
    ds = res.dataset
    assert ds.length.values[-1] == 0.0 and ds.time.values[-1] == pytest.approx(res.t_final)
    assert ds.state.values[-1] == STATE_CODES[State.COLLAPSE]
    assert 1.0 < res.t_final < 30.0


def test_the_length_in_micrometres_is_continuous_when_its_scale_changes():
    prot = Protocol("2 h", [Event.parameter("zeta_mu", "2e16 Pa*s/m**2", at="1 h")],
                    base=BASE)
    res = run_protocol(prot, n_cells=32, n_saves=3)
    k = next(i for i, r in enumerate(res.runs) if r.problem.physical.zeta_mu.magnitude == 2e16)
    before, after = res.runs[k - 1], res.runs[k]   # last run of segment 1, first of segment 2
    s0, s1 = before.problem.physical.scales, after.problem.physical.scales
    assert s1.length.magnitude == pytest.approx(0.5 * s0.length.magnitude)
    end_um = float(before.snapshots.data["length"][-1]) * s0.length.magnitude
    assert after.problem.l0 * s1.length.magnitude == pytest.approx(end_um, rel=1e-12)


def test_the_dataset_carries_units_flags_and_events_and_round_trips(tmp_path):
    prot = Protocol("2 h", [Event.drug("BDM", 1.0, at="0.5 h", over="0.5 h"),
                            Event.force("30 pN", at="1.5 h")], base=BASE, name="demo")
    ds = run_protocol(prot, n_cells=16, save_every="0.25 h").dataset
    assert ds.time.attrs["units"] == "h" and ds.length.attrs["units"] == "um"
    assert ds.velocity.attrs["units"] == "um/h" and ds.tip_force.attrs["units"] == "pN"
    assert ds.tip_stress.attrs["units"] == "Pa"
    assert ds.state.attrs["flag_meanings"].split() == ["collapse", "static", "motile",
                                                       "undecided", "failed"]
    assert set(ds.time.values) >= {0.5, 1.0, 1.5, 2.0}
    assert ds.event_label.values.tolist() == ["BDM dose 1, ramp 0.5-1 h",
                                              "tip force 30 pN at 1.5 h"]
    assert ds.tip_force.sel(time=2.0) == pytest.approx(30.0)
    path = tmp_path / "run.nc"
    ds.to_netcdf(path, engine="h5netcdf")
    back = xr.open_dataset(path, engine="h5netcdf")
    np.testing.assert_array_equal(back.length.values, ds.length.values)
    assert back.event_label.values.tolist() == ds.event_label.values.tolist()
    back.close()


@pytest.mark.parametrize("kwargs, phrase", [
    ({"start": "settled"}, "valid starts"),
    ({"l0": "2 um"}, "give start='fresh'"),
    ({"start": "fresh", "l0": 2.0}, "l0 must carry units of um"),
    ({"save_every": 0.1}, "save_every must carry units of h"),
    ({"n_saves": 1}, "n_saves"),
])
def test_bad_run_settings_are_refused(kwargs, phrase):
    with pytest.raises(ParameterError, match=phrase):
        run_protocol(Protocol("1 h", base=BASE), **kwargs)


def test_a_static_start_needs_a_static_neurite():
    motile = BASE.replace(chi_cbar="30 Pa")
    with pytest.raises(ParameterError, match="needs a static neurite.*'motile'"):
        run_protocol(Protocol("1 h", base=motile))


@pytest.mark.parametrize("duration, settled", [("2 h", False), ("100 h", True)])
def test_the_end_says_settled_or_heading_to_the_predicted_static_state(duration, settled):
    """A contractility step decides static within the hour after it (a prediction, long
    before the neurite gets there): 1 h after the step it is still 28 % short of the steady
    length (the full route's), growing at the decided relaxation rate; 99 h after, it has
    settled within 1 %."""
    prot = Protocol(duration, [Event.parameter("chi_cbar", "75 Pa", at="1 h")], base=BASE)
    res = run_protocol(prot, n_cells=32, n_saves=11)
    end, ds = res.end, res.dataset
    steady = solve_neurite_full(BASE.replace(chi_cbar="75 Pa").to_dimensionless()).state
    assert res.state is State.STATIC and end.predicted is State.STATIC
    assert end.steady_length_um == pytest.approx(
        steady.length * SCALES.length.magnitude, rel=5e-3)       # the spatial error, 32 cells
    length, velocity = float(ds.length[-1]), float(ds.velocity[-1])
    assert (end.length_um, end.velocity_um_per_h) == (length, velocity)
    gap = end.steady_length_um - length
    assert end.distance == pytest.approx(gap / end.steady_length_um, rel=1e-12)
    assert end.settled is settled and end.label == ("settled" if settled else "heading")
    attrs = ds.attrs
    assert (attrs["settled"], attrs["end_state"], attrs["predicted_state"]) == (
        int(settled), end.label, "static")
    assert attrs["steady_length_um"] == end.steady_length_um
    assert attrs["relative_distance"] == end.distance
    if settled:
        assert abs(end.distance) < 0.01 and "ended settled static" in res.message
    else:
        assert 0.2 < end.distance < 0.35 and velocity > 0.0
        # on the way, dl/dt = r (l_s - l) up to terms of the order of the distance
        assert velocity == pytest.approx(end.rate_per_h * gap, rel=0.15)
        assert (f"ended heading to static {end.steady_length_um:.3g} um (now {length:.3g} "
                f"um, {end.distance:.0%} short, growing at {velocity:+.2g} um/h)"
                in res.message)


def test_a_motile_end_is_measured_against_the_wave_velocity():
    prot = Protocol("5 h", [Event.parameter("chi_cbar", "30 Pa", at="1 h")], base=BASE)
    res = run_protocol(prot, n_cells=32, n_saves=11)
    end = res.end
    wave = solve_neurite_full(BASE.replace(chi_cbar="30 Pa").to_dimensionless()).state
    assert end.predicted is State.MOTILE and end.settled and end.label == "settled"
    assert end.steady_velocity_um_per_h == pytest.approx(
        wave.velocity * SCALES.velocity.magnitude, rel=5e-3)
    V = float(res.dataset.velocity[-1])
    assert end.distance == pytest.approx(1.0 - V / end.steady_velocity_um_per_h, rel=1e-12)
    assert math.isnan(end.steady_length_um) and "ended settled motile" in res.message


def test_end_states_without_a_prediction():
    from neurogel.neurite.protocol_end import end_state

    heading = end_state(State.MOTILE, 20.0, 3.0, steady_velocity_um_per_h=4.0)
    assert not heading.settled and heading.distance == pytest.approx(0.25)
    assert heading.describe() == "heading to motile 4 um/h (now 3 um/h, 25% slower, at 20 um)"
    undecided = end_state(State.UNDECIDED, 37.6, -0.23)
    assert not undecided.settled and undecided.label == "undecided"
    assert undecided.describe() == "undecided (still changing: now 37.6 um, -0.23 um/h)"
    collapsed = run_protocol(Protocol("30 h", [Event.drug("nocodazole", 1.0, at="1 h")],
                                      base=BASE), n_cells=32, n_saves=31).end
    assert collapsed.label == "collapsed" and collapsed.settled
    assert collapsed.steady_length_um == 0.0 == collapsed.length_um
