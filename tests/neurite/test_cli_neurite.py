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
    out = run_json("treat", "--drug", "blebbistatin", "--dose", "0.5",
                   "--params", paper_text_params)
    assert out["before"]["state"] == "static" and out["after"]["state"] == "motile"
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
    assert out["after"]["state"] == neurite_state_metamodel(q).state.value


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
    t = thresholds(PAPER_DEFAULTS)
    assert out["F_mu_pN"] == pytest.approx(t.F_mu_pN) and out["F_s_pN"] == pytest.approx(t.F_s_pN)
    assert [r["state"] for r in out["responses"]] == ["collapse", "static", "motile"]


def test_tow_diameter_and_route():
    out = run_json("tow", "--force", "20pN", "--diameter", "2um", "--route", "eps0")
    assert out["F_mu_pN"] == pytest.approx(4 * 7.0685835, rel=1e-6)
    assert out["responses"][0]["state"] == "collapse"  # 20 pN < F_mu for d = 2 um
    result = runner.invoke(app, ["tow", "--diameter", "-1um"])
    assert result.exit_code == 2 and "'diameter' must be > 0" in result.output
    bare = runner.invoke(app, ["tow", "--force", "20"])
    assert bare.exit_code == 2 and "force needs a unit" in bare.output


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
        assert ds.velocity_um_per_h.attrs["units"] == "um h-1"
    again = runner.invoke(app, ["treat", "--drug", "taxol", "--dose-response", "--out",
                                str(out)])
    assert again.exit_code == 2 and "exists; pass --overwrite" in again.output


def test_treat_dose_response_table_and_errors():
    result = runner.invoke(app, ["treat", "--drug", "BDM", "--dose-response", "--n-doses", "3"])
    assert result.exit_code == 0, result.output
    assert "state changes (full): static -> motile at dose" in result.output
    bad = runner.invoke(app, ["treat", "--drug", "BDM", "--dose-response", "--dose", "0.5"])
    assert bad.exit_code == 2 and "give no --dose" in bad.output
