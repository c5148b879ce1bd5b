"""The ``treat``, ``tow`` and ``trends`` commands: JSON content, units and input errors."""

from __future__ import annotations

import dataclasses
import json

import pytest
from typer.testing import CliRunner

from neurogel.analytic.neurite import neurite_state_metamodel
from neurogel.cli.main import app
from neurogel.neurite.towing import thresholds
from neurogel.parameters import PAPER_DEFAULTS, PAPER_TEXT
from neurogel.treatments import apply_treatments

runner = CliRunner()


def run_json(*args: str) -> dict:
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)


def test_treat_from_the_paper_text_point_before_and_after(paper_text_params):
    """The meta-model asked for by name: its values (the paper's 0.2529 um), each state with
    its distance from the full model."""
    out = run_json("treat", "--drug", "blebbistatin", "--dose", "0.5",
                   "--params", paper_text_params, "--route", "metamodel")
    assert out["route"] == "metamodel" and out["after"]["route"] == "metamodel"
    assert out["before"]["state"] == "static" and out["after"]["state"] == "motile"
    assert out["before"]["compared_quantity"] == "length"
    assert out["after"]["compared_quantity"] == "velocity"
    full_after = run_json("treat", "--drug", "blebbistatin", "--dose", "0.5",
                          "--params", paper_text_params)["after"]
    assert out["after"]["full_model_value"] == full_after["velocity"]
    assert out["after"]["relative_difference_from_full"] == pytest.approx(
        out["after"]["velocity"] / full_after["velocity"] - 1, rel=1e-12)
    assert out["parameters_before"]["Qc"] == pytest.approx(0.3)
    assert out["parameters_after"]["Qc"] == pytest.approx(0.165)
    after = neurite_state_metamodel(PAPER_TEXT.replace(Qc=0.165))
    assert out["after"]["velocity"] == pytest.approx(after.velocity)
    assert out["after"]["velocity_um_per_h"] == pytest.approx(after.velocity * 482.9907, rel=1e-6)
    assert out["before"]["length_um"] == pytest.approx(0.2529, abs=1e-4)
    assert out["before"]["Q_gc_pN"] == pytest.approx(10.43, abs=0.01)


def test_treat_sequence_with_parameters():
    out = run_json("treat", "--drug", "nocodazole", "--dose", "0.25", "--drug", "BDM",
                   "--dose", "1", "--a", "0.2")
    q = apply_treatments(PAPER_DEFAULTS.replace(a=0.2), [("nocodazole", 0.25), ("BDM", 1.0)])
    assert out["treatments"] == ["nocodazole 0.25", "BDM 1"]
    assert out["parameters_after"]["Qmu"] == pytest.approx(q.Qmu)
    # the full model by default: the state of the three loads with its stalling threshold
    from neurogel.axoplasm.steady import stalling_threshold
    from neurogel.results import classify

    assert out["route"] == "full" and "relative_difference_from_full" not in out["after"]
    expected = classify(q.Qmu, float(stalling_threshold(q).Q_s), q.Q_gc)
    assert out["after"]["state"] == expected.value


def test_treat_reports_the_changed_physical_parameters():
    """Trypsin at full effect: zeta_c 5e14 -> 5e13 Pa s m^-2 (Table I), nothing else physical;
    a = zeta_c/zeta_mu and L/(2 l_c) = (15 um/2) sqrt(zeta_c/(1e3 Pa s)) follow."""
    out = run_json("treat", "--drug", "trypsin", "--dose", "1")
    changed = out["physical_changed"]
    assert list(changed) == ["zeta_c"] and changed["zeta_c"]["unit"] == "Pa*s/m**2"
    assert (changed["zeta_c"]["before"], changed["zeta_c"]["after"]) == pytest.approx((5e14,
                                                                                      5e13))
    after = out["parameters_after"]
    assert after["a"] == pytest.approx(5e13 / 5e15, rel=1e-14)
    assert after["gc_length_ratio"] == pytest.approx(15e-6 / 2 * (5e13 / 1e3) ** 0.5, rel=1e-14)
    text = runner.invoke(app, ["treat", "--drug", "trypsin", "--dose", "1"]).output
    assert "gc_length_ratio: 5.3033 -> 1.67705" in text and "zeta_c: 5e+14 -> 5e+13" in text


def test_treat_table_output(paper_text_params):
    result = runner.invoke(app, ["treat", "--drug", "cytochalasin", "--dose", "0.9",
                                 "--params", paper_text_params])
    assert result.exit_code == 0
    assert "cytochalasin 0.9 (high)" in result.output and "vp: 0.14 -> 0.07" in result.output


@pytest.mark.parametrize(("args", "message"), [
    (["--drug", "aspirin", "--dose", "0.5"], "aspirin"),
    (["--drug", "taxol", "--dose", "1.5"], "allowed range is [0, 1]"),
    (["--drug", "taxol", "--drug", "BDM", "--dose", "0.5"], "one --dose per --drug"),
])
def test_treat_input_errors(args, message):
    result = runner.invoke(app, ["treat", *args])
    assert result.exit_code == 2
    assert message in result.output


def test_tow_default_forces_cover_the_three_regimes():
    out = run_json("tow")
    t = thresholds(PAPER_DEFAULTS, "full")
    assert out["route"] == "full" and "relative_difference_from_full" not in out
    assert out["F_mu_pN"] == pytest.approx(t.F_mu_pN) and out["F_s_pN"] == pytest.approx(t.F_s_pN)
    assert [r["state"] for r in out["responses"]] == ["collapse", "static", "motile"]


def test_tow_diameter_and_route():
    out = run_json("tow", "--force", "20pN", "--diameter", "2um", "--route", "eps0")
    assert out["F_mu_pN"] == pytest.approx(4 * 7.0685835, rel=1e-6)
    assert out["responses"][0]["state"] == "collapse"  # 20 pN < F_mu for d = 2 um
    q_s = thresholds(PAPER_DEFAULTS, "full").Q_s
    assert out["full_model_value"] == q_s
    assert out["relative_difference_from_full"] == pytest.approx((out["Q_s"] - q_s) / q_s)
    collapsed = out["responses"][0]
    assert collapsed["full_model_state"] == "collapse"
    assert collapsed["relative_difference_from_full"] is None
    assert "both collapse" in collapsed["not_compared_because"]
    text = runner.invoke(app, ["tow", "--force", "10pN", "--route", "metamodel"]).output
    assert "towing thresholds (route metamodel)" in text
    assert "metamodel vs the full model (static): length" in text
    result = runner.invoke(app, ["tow", "--diameter", "-1um"])
    assert result.exit_code == 2 and "'diameter' must be > 0" in result.output
    bare = runner.invoke(app, ["tow", "--force", "20"])
    assert bare.exit_code == 2 and "--force '20' needs a unit" in bare.output


def test_treat_lists_its_drugs_in_the_help():
    result = runner.invoke(app, ["treat", "--help"])
    for drug in ("blebbistatin", "BDM", "cytochalasin", "nocodazole", "taxol", "trypsin"):
        assert drug in result.output


def test_trends_strict_exits_1_when_a_trend_is_not_reproduced(monkeypatch):
    from neurogel.neurite import trends as trends_module

    real = trends_module.run_trends

    def one_failure(*args, **kwargs):
        results = real(*args, **kwargs)
        return [dataclasses.replace(r, verdict="not reproduced") if i == 0 else r
                for i, r in enumerate(results)]

    monkeypatch.setattr(trends_module, "run_trends", one_failure)
    args = ["trends", "--only", "epothilone B", "--route", "metamodel", "--n-doses", "5"]
    assert runner.invoke(app, args).exit_code == 0
    strict = runner.invoke(app, [*args, "--strict"])
    assert strict.exit_code == 1 and "not reproduced: epothilone B" in strict.output
    assert runner.invoke(app, [*args, "--strict", "--json"]).exit_code == 1


def test_trends_json_and_text():
    out = run_json("trends", "--only", "epothilone B", "--n-doses", "5")
    assert out["dose_ranges"][""] == [0.0, 1.0]
    assert [r["verdict"] for r in out["results"]] == ["reproduced", "not testable here"]
    assert out["counts"]["reproduced"] == 1 and out["results"][0]["method"] == "full"
    result = runner.invoke(app, ["trends", "--only", "taxol high", "--route", "metamodel",
                                 "--n-doses", "5"])
    assert result.exit_code == 0
    assert "[not testable here] taxol high" in result.output
    assert "1 reproduced, 0 not reproduced, 1 not testable here" in result.output
    bad = runner.invoke(app, ["trends", "--only", "coffee"])
    assert bad.exit_code == 2 and "unknown trend" in bad.output


def test_treat_dose_response_json_and_file(tmp_path):
    out = tmp_path / "cyto.nc"
    data = run_json("treat", "--drug", "cytochalasin", "--dose-response", "--n-doses", "5",
                    "--out", str(out))
    assert data["doses"] == [0.0, 0.25, 0.5, 0.75, 1.0]
    (change,) = data["state_changes"]["full"]
    assert (change["from"], change["to"]) == ("static", "collapse")
    p = PAPER_DEFAULTS
    assert change["dose"] == pytest.approx(1 - p.Qmu / p.Q_gc, abs=1e-6)  # vp x (1 - d)
    import xarray as xr

    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.velocity_um_per_h.attrs["units"] == "um/h"
        assert ds.attrs["route"] == "full" and ds.route.values.tolist() == ["full"]
    assert data["route"] == "full" and list(data["routes"]) == ["full"]
    again = runner.invoke(app, ["treat", "--drug", "taxol", "--dose-response", "--out",
                                str(out)])
    assert again.exit_code == 2 and "exists; pass --overwrite" in again.output


def test_treat_dose_response_table_and_errors():
    result = runner.invoke(app, ["treat", "--drug", "BDM", "--dose-response", "--n-doses", "3"])
    assert result.exit_code == 0, result.output
    assert "state changes (full): static -> motile at dose" in result.output
    bad = runner.invoke(app, ["treat", "--drug", "BDM", "--dose-response", "--dose", "0.5"])
    assert bad.exit_code == 2 and "give no --dose" in bad.output


def test_treat_dose_response_of_the_metamodel_beside_the_full_model():
    """An approximation's dose-response carries the full model's beside it and, per dose,
    the relative difference of the deciding value computed from the two columns."""
    data = run_json("treat", "--drug", "blebbistatin", "--dose-response", "--n-doses", "3",
                    "--route", "metamodel")
    assert data["route"] == "metamodel" and list(data["routes"]) == ["metamodel", "full"]
    meta, full = data["routes"]["metamodel"], data["routes"]["full"]
    assert meta["state_name"] == full["state_name"] == ["static", "motile", "motile"]
    rel = [d["relative_difference_from_full"] for d in data["difference_from_full"]]
    assert rel[0] == pytest.approx(meta["length_um"][0] / full["length_um"][0] - 1, rel=1e-9)
    assert rel[2] == pytest.approx(
        meta["velocity_um_per_h"][2] / full["velocity_um_per_h"][2] - 1, rel=1e-9)
    text = runner.invoke(app, ["treat", "--drug", "blebbistatin", "--dose-response",
                               "--n-doses", "3", "--route", "metamodel"]).output
    assert "route metamodel" in text and "vs full" in text


def test_compare_routes_prints_the_deciding_difference_and_no_nan():
    from neurogel.neurite.whole import neurite_state

    result = runner.invoke(app, ["compare-routes"])
    assert result.exit_code == 0, result.output
    assert "nan" not in result.output and "sim:" not in result.output
    meta, full = neurite_state(PAPER_DEFAULTS, "metamodel"), neurite_state(PAPER_DEFAULTS)
    rel = meta.length / full.length - 1  # eps = 1e-3, Qmu = 0.03: the defaults, static
    line = next(x for x in result.output.splitlines() if x.startswith("eps=0.001 Qmu=0.03 "))
    assert line.endswith(f"meta vs full: length {100 * rel:+.3g} %")
    data = run_json("compare-routes")
    assert data["route"] == "metamodel, full"
    point = data["points"]["eps=0.001 Qmu=0.03"]
    assert point["relative_difference_metamodel_from_full"] == pytest.approx(rel, rel=1e-12)


def test_trends_json_gives_dose_intervals_as_number_pairs():
    """``holds_for_doses``: a list of ``[lo, hi]`` numbers (the doses scanned where the claim
    holds), ``null`` where no dose was tested; the text keeps ``[lo, hi]``."""
    out = run_json("trends", "--route", "metamodel", "--n-doses", "5")
    by_key = {r["key"]: r for r in out["results"] if r["reference"] == "paper defaults"}
    bleb = by_key["blebbistatin"]["holds_for_doses"]
    assert bleb == [[0.5, 1.0]]   # 5 doses 0, .25, .5, .75, 1: motile from 0.5 (Qc* ~ 0.44)
    for r in out["results"]:
        spans = r["holds_for_doses"]
        assert spans is None or all(
            isinstance(lo, float) and isinstance(hi, float) and lo <= hi for lo, hi in spans)
        if spans:
            lo, hi = r["doses"]
            assert all(lo <= a <= b <= hi for a, b in spans)
    assert by_key["towing"]["holds_for_doses"] is None
    text = runner.invoke(app, ["trends", "--route", "metamodel", "--n-doses", "5", "--only",
                               "blebbistatin"]).output
    assert "claim holds for blebbistatin doses: [0.5, 1]" in text


def test_tow_takes_a_ramp_of_forces_beside_single_forces():
    out = run_json("tow", "--force", "0pN:30pN:7", "--force", "12pN", "--route", "metamodel")
    assert [r["force_pN"] for r in out["responses"]] == pytest.approx(
        [0.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 12.0])
    t = thresholds(PAPER_DEFAULTS, "metamodel")
    expected = ["collapse" if f < t.F_mu_pN else "static" if f < t.F_s_pN else "motile"
                for f in (0, 5, 10, 15, 20, 25, 30, 12)]
    assert [r["state"] for r in out["responses"]] == expected
    for bad in ("0pN:30pN:1", "0pN:30pN", "0pN:30pN:x", "0pN:30pN:3:4"):
        result = runner.invoke(app, ["tow", "--force", bad])
        assert result.exit_code == 2 and "START:STOP:N" in result.output, bad
    bare = runner.invoke(app, ["tow", "--force", "0:30pN:3"])
    assert bare.exit_code == 2 and "needs a unit" in bare.output
