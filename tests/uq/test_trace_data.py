"""Trace files as labs keep them: long and wide CSV, units in the header, gaps, conditions,
the protocol mapping file, and the refusals that name file, line and column."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from neurogel.neurite.protocols import Protocol
from neurogel.parameters import ParameterError
from neurogel.uq.protocol_map import ProtocolMap, protocol_pairs, read_protocol_map
from neurogel.uq.trace_data import Trace, condition_of, read_traces, split_header
from neurogel.uq.traces import initial_runs, protocols_by_trace

DATA = Path(__file__).resolve().parents[2] / "examples" / "data"


def _file(tmp_path: Path, text: str, name: str = "t.csv") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_the_long_layout_of_before_reads_as_before(tmp_path):
    traces = read_traces(_file(tmp_path, "trace,time_h,length_um,sigma_um\na,1,2.0,0.1\n"
                                         "a,0,1.5,0.1\nb,0,3.0,0.2\nb,2,3.5,0.2\n"))
    assert list(traces) == ["a", "b"]
    assert traces["a"].time_h.tolist() == [0.0, 1.0] and traces["a"].length_um.tolist() == [1.5,
                                                                                            2.0]
    assert traces["b"].sigma_um.tolist() == [0.2, 0.2]
    assert traces["a"].condition == "a" and traces["a"].skipped == 0


def test_a_long_file_with_conditions_minutes_and_nanometres(tmp_path):
    traces = read_traces(_file(tmp_path, "trace,condition,t [min],length [nm]\n"
                                         "n1,ctrl,0,2500\nn1,ctrl,90,2600\nn1,ctrl,120,NaN\n"
                                         "n2,ctrl,0,3000\nn2,ctrl,45,\nn2,ctrl,60,3100\n"))
    assert traces["n1"].time_h.tolist() == [0.0, 1.5]           # 90 min = 1.5 h
    assert traces["n1"].length_um.tolist() == [2.5, 2.6]        # 2600 nm = 2.6 um
    assert [t.condition for t in traces.values()] == ["ctrl", "ctrl"]
    assert traces["n1"].skipped == 1 and traces["n2"].skipped == 1


@pytest.mark.parametrize("header, flag, hours", [
    ("time_min", None, 1.5), ("time_h", None, 90.0), ("time_s", None, 0.025),
    ("t [min]", None, 1.5), ("time (h)", None, 90.0), ("time", "min", 1.5),
    ("time_min", "min", 1.5),
])
def test_the_time_unit_comes_from_the_header_or_the_flag(tmp_path, header, flag, hours):
    path = _file(tmp_path, f"{header},c_1\n0,1.0\n90,1.2\n")
    assert read_traces(path, time_unit=flag)["c_1"].time_h[1] == pytest.approx(hours, rel=1e-12)


def test_lengths_are_um_unless_the_header_or_the_flag_says_otherwise(tmp_path):
    assert read_traces(_file(tmp_path, "time_h,c_1\n0,1.5\n1,2\n"))["c_1"].length_um[0] == 1.5
    mm = read_traces(_file(tmp_path, "time_h,c_1 [mm]\n0,1.5\n1,2\n"))
    assert mm["c_1"].length_um[0] == pytest.approx(1500.0)
    nm = read_traces(_file(tmp_path, "time_h,c_1\n0,1500\n1,2000\n"), length_unit="nm")
    assert nm["c_1"].length_um.tolist() == pytest.approx([1.5, 2.0])


def test_the_wide_example_reads_with_its_gaps_counted_and_its_conditions():
    path = DATA / "lab_traces.csv"
    traces = read_traces(path)
    assert {n: t.condition for n, t in traces.items()} == {
        "control_1": "control", "control_2": "control", "control_3": "control",
        "blebbistatin_1": "blebbistatin", "blebbistatin_2": "blebbistatin"}
    lines = [ln for ln in path.read_text().splitlines() if not ln.startswith("#")]
    cells = [ln.split(",") for ln in lines[1:]]
    for k, name in enumerate(lines[0].split(",")[1:], start=1):
        column = [c[k] for c in cells]
        gaps = sum(1 for c in column if c in ("", "NaN"))
        assert traces[name].skipped == gaps
        kept = [(float(c[0]) / 60.0, float(c[k])) for c in cells if c[k] not in ("", "NaN")]
        np.testing.assert_array_equal(traces[name].time_h, [t for t, _ in kept])
        np.testing.assert_array_equal(traces[name].length_um, [y for _, y in kept])
    assert sum(t.skipped for t in traces.values()) == 5


def test_a_spreadsheet_export_with_a_byte_order_mark_and_crlf_lines_reads(tmp_path):
    path = tmp_path / "t.csv"
    path.write_bytes("time_min,a_1\r\n0,1\r\n60,2\r\n".encode("utf-8-sig"))
    assert read_traces(path)["a_1"].time_h.tolist() == [0.0, 1.0]


def test_gaps_of_every_spelling_are_skipped_and_blank_lines_ignored(tmp_path):
    traces = read_traces(_file(tmp_path, "# comment\ntime_min;a_1;a_2\n0;1;2\n10;;nan\n\n"
                                         "20;NA;N/A\n30;1.3;2.3\n;;\n"))
    assert traces["a_1"].length_um.tolist() == [1.0, 1.3] and traces["a_1"].skipped == 2
    assert traces["a_2"].skipped == 2 and traces["a_2"].time_h[-1] == pytest.approx(0.5)


def test_column_names_give_the_condition_and_a_mapping_names_the_others():
    assert split_header("t [min]") == ("t", "min") and split_header("time_h") == ("time", "h")
    assert split_header("control_1") == ("control_1", None)
    assert condition_of("blebbistatin_12") == "blebbistatin"
    assert condition_of("bleb/cell A") == "bleb" and condition_of("nocodazole") == "nocodazole"
    assert condition_of("cell A", {"cell A": "control"}) == "control"


def test_a_mapping_of_conditions_applies_and_must_name_real_columns(tmp_path):
    path = _file(tmp_path, "time_h,cell A,cell B\n0,1,2\n1,1.1,2.1\n")
    traces = read_traces(path, conditions={"cell A": "control", "cell B": "control"})
    assert {t.condition for t in traces.values()} == {"control"}
    with pytest.raises(ParameterError, match=r"names trace\(s\) \['cell C'\]"):
        read_traces(path, conditions={"cell C": "control"})


@pytest.mark.parametrize("text, phrase", [
    ("time_min,a_1,a_1\n0,1,2\n1,1,2\n", r"line 1, column 3 \('a_1'\): duplicate column: 'a_1' "
                                         r"is also column 2"),
    ("time_min,a_1,a_1 [um]\n0,1,2\n1,1,2\n", "duplicate column"),
    ("minutes,a_1\n0,1\n1,2\n", r"line 1: no time column"),
    ("time_min,t [h],a_1\n0,0,1\n1,1,2\n", "two time columns"),
    ("time,a_1\n0,1\n1,2\n", r"column 1 \('time'\): the time column states no unit"),
    ("time_kg,a_1\n0,1\n1,2\n", "'kg' is not a unit of time"),
    ("time_min,a_1\n0,1\n30,x\n", r"line 3, column 2 \('a_1'\): 'x' is not a number"),
    ("time_min,a_1\n0,1\n,2\n", r"line 3, column 1 \('time'\): the time is empty"),
    ("time_min,a_1\n0,1\n30,2,3\n", "line 3: has 3 cells for 2 columns"),
    ("time_min,a_1,b_1\n0,1,2\n30,,2\n", r"trace 'a_1' \(column 2\) has 1 point\(s\) after 1 "
                                         r"gap\(s\); a trace needs at least 2"),
    ("time_min,a_1\n0,1\n30,2\n0,2\n", r"line 4: trace 'a_1' \(column 2\): the time of line "
                                       "2 appears again"),
    ("trace,time_h,length_um\na,0,1\na,1,1\na,1,2\n", "line 4: trace 'a' .*the time of line 3"),
    ("time_min,a_1\n-5,1\n0,2\n", "times must be >= 0 h"),
    ("time_min\n0\n", "no neurite column"),
    ("time_min,a_1,sigma_um\n0,1,0.1\n1,2,0.1\n", r"column 3 \('sigma'\): a 'sigma' column "
                                                   "belongs to a long file"),
    ("time_min,a_1\n", "has no rows"),
    ("# nothing\n", "has no header line"),
    ("trace,time_h,length_um,weight\na,0,1,1\n", "needs the columns"),
    ("trace,time_h,length_um\n,0,1\n", r"line 2, column 1 \('trace'\): the trace name is empty"),
    ("trace,condition,time_h,length_um\na,x,0,1\na,y,1,2\n",
     "trace 'a' has condition 'y' here and 'x' on line 2"),
    ("trace,time_h,length_um,sigma_um\na,0,1,0.1\na,1,2,\n", "the sigma is empty"),
    ("trace,time_h,length_um,sigma_um\na,0,1,0\na,1,1,0\n", "sigma_um must be > 0"),
])
def test_bad_files_are_refused_naming_file_line_and_column(tmp_path, text, phrase):
    path = _file(tmp_path, text)
    with pytest.raises(ParameterError, match=phrase) as err:
        read_traces(path)
    assert str(path) in str(err.value)


def test_a_header_unit_against_the_flag_and_spreadsheets_are_refused(tmp_path):
    with pytest.raises(ParameterError, match="the header states 'min' but --time-unit 'h'"):
        read_traces(_file(tmp_path, "time_min,a_1\n0,1\n1,2\n"), time_unit="h")
    with pytest.raises(ParameterError, match="save the sheet as CSV"):
        read_traces(_file(tmp_path, "", "t.xlsx"))


def test_each_trace_starts_from_its_first_observation_unless_l0_is_given(tmp_path):
    traces = read_traces(_file(tmp_path, "time_min,a_1,a_2\n0,,3.25\n30,2.5,3.5\n60,2.75,\n"
                                         "90,3,4\n"))
    assert initial_runs(traces) == {"a_1": {"start": "fresh", "l0": "2.5 um"},
                                    "a_2": {"start": "fresh", "l0": "3.25 um"}}
    assert {r["l0"] for r in initial_runs(traces, 4.0).values()} == {"4.0 um"}


def test_the_mapping_file_reads_paths_relative_to_itself(tmp_path):
    (tmp_path / "p").mkdir()
    (tmp_path / "p" / "a.toml").write_text('duration = "2 h"\n')
    path = _file(tmp_path, '[protocols]\nctrl = "p/a.toml"\n[conditions]\n"cell A" = "ctrl"\n',
                 "map.toml")
    mapping = read_protocol_map(path)
    assert mapping.protocols == {"ctrl": tmp_path / "p" / "a.toml"}
    assert mapping.conditions == {"cell A": "ctrl"}
    merged = mapping.merged(protocol_pairs(["bleb=x.toml"]))
    assert merged.protocols["bleb"] == Path("x.toml") and "ctrl" in merged.protocols
    with pytest.raises(ParameterError, match=r"given twice for \['ctrl'\]"):
        mapping.merged(protocol_pairs(["ctrl=x.toml"]))


@pytest.mark.parametrize("text, phrase", [
    ('[protocols]\nctrl = "missing.toml"\n', "protocol file .*missing.toml' does not exist"),
    ('[protocol]\nctrl = "a.toml"\n', r"unknown key\(s\) \['protocol'\]"),
    ('[conditions]\na = "b"\n', "needs a \\[protocols\\] table"),
    ('[protocols]\nctrl = 3\n', r"\[protocols\] ctrl must be a non-empty string"),
    ('[protocols\n', "is not valid TOML"),
])
def test_bad_mapping_files_are_refused_by_entry(tmp_path, text, phrase):
    path = _file(tmp_path, text, "map.toml")
    with pytest.raises(ParameterError, match=phrase):
        read_protocol_map(path)


def test_each_trace_runs_under_its_conditions_protocol():
    traces = {n: Trace(n, [0.0, 1.0], [1.0, 1.1], condition=c)
              for n, c in (("c_1", "c"), ("c_2", "c"), ("d_1", "d"))}
    protocols = {"c": Protocol("2 h"), "d": Protocol("3 h")}
    by_trace = protocols_by_trace(traces, protocols)
    assert by_trace["c_1"] is by_trace["c_2"] is protocols["c"]
    assert by_trace["d_1"] is protocols["d"]
    with pytest.raises(ParameterError, match=r"conditions without protocol \['d'\]"):
        protocols_by_trace(traces, {"c": protocols["c"]})
    with pytest.raises(ParameterError, match=r"protocols without trace \['e'\]"):
        protocols_by_trace(traces, {**protocols, "e": Protocol("1 h")})
    assert ProtocolMap({}).merged(ProtocolMap({})).protocols == {}
