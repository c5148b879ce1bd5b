"""Protocol schedules and protocol files: segments, ramps, units and refusals before any work."""

from __future__ import annotations

import math

import pytest

from neurogel.neurite import protocol_run
from neurogel.neurite.protocol_file import parse_protocol, read_protocol
from neurogel.neurite.protocols import Event, Protocol, magnitude
from neurogel.parameters import ParameterError
from neurogel.physical import PhysicalParameters
from neurogel.treatments import treat
from neurogel.units import Quantity


def test_drug_wash_in_and_out_sets_the_table_ii_effect_on_its_segment():
    prot = Protocol("10 h", [Event.drug("nocodazole", 1.0, at="2 h"),
                             Event.drug("nocodazole", 0.0, at="5 h")])
    base = PhysicalParameters().to_dimensionless()
    segs = prot.segments()
    assert [(s.start, s.end) for s in segs] == [(0.0, 2.0), (2.0, 5.0), (5.0, 10.0)]
    assert segs[0].params == base
    assert segs[1].params == treat(base, "nocodazole", 1.0)
    assert segs[2].params == base
    assert not any(s.towed for s in segs)


def test_a_ramp_is_a_midpoint_staircase():
    prot = Protocol("4 h", [Event.force("10 pN", at="1 h", over="2 h")], ramp_steps=4,
                    initial_force="2 pN")
    segs = prot.segments()
    cuts = [s.start for s in segs] + [segs[-1].end]
    assert cuts == [0.0, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0]
    forces = [s.force_pN for s in segs]
    assert forces[0] == 2.0 and forces[-1] == 10.0
    assert forces[1:5] == pytest.approx([2 + 8 * f for f in (0.125, 0.375, 0.625, 0.875)])
    scales = PhysicalParameters().scales
    assert segs[-1].params.Q == pytest.approx(scales.load_from_force(Quantity(10.0, "pN")))


def test_a_parameter_change_keeps_its_units_and_changes_the_groups():
    prot = Protocol("3 h", [Event.parameter("chi_cbar", "0.06 kPa", at="1 h")])
    segs = prot.segments()
    assert segs[1].physical.chi_cbar.to("Pa").magnitude == pytest.approx(60.0)
    assert segs[1].params.Qc == pytest.approx(60.0 / 300.0)


def test_a_force_event_lifts_the_growth_cone_from_its_instant():
    prot = Protocol("3 h", [Event.force("20 pN", at="1 h")])
    first, second = prot.segments()
    assert not first.towed and second.towed
    assert second.params.Q == pytest.approx(PhysicalParameters().scales.load_from_force(
        Quantity(20.0, "pN")))


@pytest.mark.parametrize("make, phrase", [
    (lambda: Event.drug("aspirin", 0.5, at="1 h"), "unknown drug 'aspirin'"),
    (lambda: Event.drug("taxol", 1.5, at="1 h"), "dose of 'taxol'"),
    (lambda: Event.force(10.0, at="1 h"), "tip force must carry units of pN"),
    (lambda: Event.force("10 um", at="1 h"), "tip force given 10 µm with wrong units"),
    (lambda: Event.force("10 pN", at=2.0), "event time 'at' must carry units of h"),
    (lambda: Event.force("10 pN", at="1 h", over="-1 h"), "must be >= 0 h"),
    (lambda: Event.parameter("Q", "1 Pa", at="1 h"), "unknown parameter 'Q'"),
    (lambda: Event.parameter("E", "-3 Pa", at="1 h"), "parameter 'E' must be > 0"),
    (lambda: Protocol("2 h", [Event.drug("BDM", 1.0, at="3 h")]), "lies outside the run"),
    (lambda: Protocol("2 h", [Event.drug("BDM", 1.0, at="1 h", over="2 h")]),
     "lies outside the run"),
    (lambda: Protocol("5 h", [Event.drug("BDM", 1.0, at="1 h", over="2 h"),
                              Event.drug("BDM", 0.0, at="2 h")]), "overlapping events on 'BDM'"),
    (lambda: Protocol("5 h", [Event.force("1 pN", at="1 h"), Event.force("2 pN", at="1 h")]),
     "overlapping events on 'tip force'"),
    (lambda: Protocol(5.0), "protocol duration must carry units of h"),
    (lambda: Protocol("5 h", ramp_steps=0), "ramp_steps"),
])
def test_bad_events_and_protocols_are_refused_by_name(make, phrase):
    with pytest.raises(ParameterError, match=phrase):
        make()


def test_events_of_different_targets_may_overlap_and_steps_may_follow_a_ramp():
    prot = Protocol("5 h", [Event.drug("BDM", 1.0, at="1 h", over="2 h"),
                            Event.drug("BDM", 0.0, at="3 h"),
                            Event.force("5 pN", at="2 h")])
    assert prot.segments()[-1].doses == {"BDM": 0.0}


def test_magnitude_reads_quantities_in_any_unit_of_their_dimension():
    assert magnitude("t", "30 min", "h") == 0.5
    assert magnitude("F", "0.01 nN", "pN") == pytest.approx(10.0)
    with pytest.raises(ParameterError, match="cannot read"):
        magnitude("t", "two hours", "h")


GOOD = """
name = "wash"
duration = "6 h"
[parameters]
chi_cbar = "80 Pa"
[run]
save_every = "0.5 h"
n_cells = 32
[[events]]
drug = "blebbistatin"
dose = 1.0
at = "1 h"
[[events]]
force = "15 pN"
at = "2 h"
over = "1 h"
[[events]]
parameter = "E_tau"
value = "2 MPa*s"
at = "4 h"
"""


def test_a_protocol_file_is_read_with_its_run_settings(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text(GOOD)
    spec = read_protocol(path)
    assert spec.protocol.name == "wash" and spec.protocol.duration == 6.0
    assert [e.kind for e in spec.protocol.events] == ["drug", "force", "parameter"]
    assert spec.protocol.base.chi_cbar.magnitude == 80.0
    assert spec.run == {"save_every": "0.5 h"} and spec.options.n_cells == 32
    assert spec.protocol.segments()[-1].physical.E_tau.magnitude == pytest.approx(2e6)


def _spec(text: str) -> dict:
    import tomllib

    return tomllib.loads(text)


@pytest.mark.parametrize("change, phrase", [
    (GOOD.replace('drug = "blebbistatin"', 'drug = "aspirin"'), "event 1 .*unknown drug"),
    (GOOD.replace('force = "15 pN"', "force = 15"), "event 2 .*must carry units of pN"),
    (GOOD.replace('at = "4 h"', 'at = "7 h"'), "outside the run"),
    (GOOD.replace('force = "15 pN"\nat = "2 h"', 'drug = "blebbistatin"\ndose = 0.0\n'
                                                 'at = "0.5 h"'),
     "overlapping events on 'blebbistatin'"),
    (GOOD.replace('chi_cbar = "80 Pa"', "chi_cbar = 80"), r"\[parameters\] chi_cbar must carry"),
    (GOOD.replace("dose = 1.0", "dose = 1.0\nconcentration = 2"), "unknown key.*concentration"),
    (GOOD.replace("n_cells = 32", "n_cell = 32"), r"\[run\]: unknown key.*n_cell"),
    (GOOD.replace('duration = "6 h"', ""), "needs a 'duration'"),
    (GOOD.replace('at = "1 h"', ""), "event 1 .*needs a time 'at'"),
    (GOOD + '\n[[events]]\ndrug = "BDM"\nforce = "1 pN"\nat = "1 h"\n', "exactly one of"),
])
def test_bad_protocol_files_are_refused_before_any_work(change, phrase, monkeypatch):
    def no_work(*args, **kwargs):
        raise AssertionError("a solve was started")

    monkeypatch.setattr(protocol_run, "simulate", no_work)
    with pytest.raises(ParameterError, match=phrase):
        parse_protocol(_spec(change))


def test_a_missing_or_broken_file_is_named(tmp_path):
    with pytest.raises(ParameterError, match="does not exist"):
        read_protocol(tmp_path / "none.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("duration = ")
    with pytest.raises(ParameterError, match="not valid TOML"):
        read_protocol(bad)


def test_value_at_before_the_first_event_is_the_initial_value():
    prot = Protocol("3 h", [Event.drug("BDM", 1.0, at="1 h", over="1 h")])
    assert prot.value_at("drug", "BDM", 0.5, 0.0) == 0.0
    assert prot.value_at("drug", "BDM", 1.5, 0.0) == pytest.approx(0.5)
    assert prot.value_at("drug", "BDM", 2.5, 0.0) == 1.0
    assert math.isclose(prot.event_times()[-1], 2.0)
