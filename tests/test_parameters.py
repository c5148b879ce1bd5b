"""Validation, round-trips and scales of the parameter objects (Table I, Eq. non_dim)."""

from __future__ import annotations

import json
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from neurogel import Dimensionless, ParameterError, PhysicalParameters
from neurogel.physical import TABLE_I
from neurogel.units import Quantity


@pytest.mark.parametrize(
    ("name", "value", "fragment"),
    [
        ("w", 0.0, "(0, 1)"),
        ("w", 1.0, "(0, 1)"),
        ("w", float("nan"), "finite"),
        ("a", -0.1, "(0, inf)"),
        ("a", 0.0, "(0, inf)"),
        ("eps", float("inf"), "finite"),
        ("eps", 0.0, "(0, inf)"),
        ("Qc", -1.0, "[0, inf)"),
        ("vp", -0.1, "[0, inf)"),
        ("Q", "abc", "real number"),
        ("Qmu", True, "real number"),
    ],
)
def test_invalid_dimensionless_value_names_parameter_and_range(name, value, fragment):
    with pytest.raises(ParameterError) as info:
        Dimensionless(**{name: value})
    assert repr(name) in str(info.value)
    assert fragment in str(info.value)


def test_unknown_name_lists_valid_names():
    with pytest.raises(ParameterError, match="unknown parameter name.*'bogus'.*valid names"):
        Dimensionless.from_dict({"bogus": 1.0})
    with pytest.raises(ParameterError, match="unknown"):
        Dimensionless().replace(eta=3.0)


def test_frozen():
    p = Dimensionless()
    with pytest.raises(AttributeError):
        p.a = 2.0  # type: ignore[misc]


finite = st.floats(-5, 5, allow_nan=False)


@settings(max_examples=40, deadline=None)
@given(w=st.floats(0.01, 0.99), a=st.floats(1e-3, 1e3), eps=st.floats(1e-6, 1e4), Q=finite,
       Qc=st.floats(0, 5), Qmu=finite, vp=st.floats(0, 2))
def test_toml_and_json_round_trip(tmp_path_factory, w, a, eps, Q, Qc, Qmu, vp):
    p = Dimensionless(w=w, a=a, eps=eps, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp)
    d = tmp_path_factory.mktemp("p")
    for suffix in (".toml", ".json"):
        path = d / f"params{suffix}"
        p.to_file(path)
        assert Dimensionless.from_file(path) == p


def test_bad_file_suffix_and_missing_file(tmp_path):
    with pytest.raises(ParameterError, match="must end in .toml or .json"):
        Dimensionless().to_file(tmp_path / "x.yaml")
    with pytest.raises(ParameterError, match="does not exist"):
        Dimensionless.from_file(tmp_path / "missing.toml")


def test_paper_defaults_from_table_one():
    p = PhysicalParameters().to_dimensionless()
    assert p.a == pytest.approx(0.1, rel=1e-12)
    assert p.eps == pytest.approx(1e-3, rel=1e-12)
    assert p.Qc == pytest.approx(0.3, rel=1e-12)
    assert p.Qmu == pytest.approx(0.03, rel=1e-12)
    assert p.w == 0.1
    # the paper quotes vp ~ 0.14 for v_p = 2e-8 m/s and a velocity scale ~ 1.5e-7 m/s
    assert p.vp == pytest.approx(0.149, abs=0.001)


def test_characteristic_scales_match_table_one():
    """Eq. non_dim at Table I (eta = 1e3 Pa s, E = 300 Pa, zeta_c = 5e14 Pa s/m^2,
    zeta_mu = 10 zeta_c): the exact scales, and the paper's rounded ones (l_c ~ 1.5 um,
    0.44 um, eta/E ~ 3 s, 1.5e-7 m/s; errata entry 10) within their rounding."""
    s = PhysicalParameters().scales
    eta, E, zeta_c = 1e3, 300.0, 5e14
    zeta_mu = 10 * zeta_c
    assert s.hydrodynamic_length.to("m").magnitude == pytest.approx(math.sqrt(eta / zeta_c),
                                                                    rel=1e-14)
    assert s.length.to("m").magnitude == pytest.approx(math.sqrt(eta / zeta_mu), rel=1e-14)
    assert s.time.to("s").magnitude == pytest.approx(eta / E, rel=1e-14)
    assert s.velocity.to("m/s").magnitude == pytest.approx(E / math.sqrt(eta * zeta_mu),
                                                           rel=1e-14)
    assert s.stress.to("Pa").magnitude == 300.0
    assert s.hydrodynamic_length.to("um").magnitude == pytest.approx(1.5, rel=0.06)
    assert s.length.to("um").magnitude == pytest.approx(0.44, rel=0.02)
    assert s.time.to("s").magnitude == pytest.approx(3.0, rel=0.12)
    assert s.velocity.to("m/s").magnitude == pytest.approx(1.5e-7, rel=0.11)


def test_units_are_converted_and_checked():
    p = PhysicalParameters(E="0.3 kPa", L=Quantity(15, "um"))
    assert p.E.to("Pa").magnitude == pytest.approx(300.0)
    assert p.L.to("m").magnitude == pytest.approx(1.5e-5)
    wrong = r"'eta' given .* wrong units; expected units of Pa\*s"
    with pytest.raises(ParameterError, match=wrong):
        PhysicalParameters(eta="3 m")
    with pytest.raises(ParameterError, match="'zeta_c' must be > 0"):
        PhysicalParameters(zeta_c="-1 Pa*s/m**2")
    with pytest.raises(ParameterError, match="'w'.*\\(0, 1\\)"):
        PhysicalParameters(w=1.2)
    with pytest.raises(ParameterError, match="'E' must be finite"):
        PhysicalParameters(E=Quantity(float("inf"), "Pa"))
    with pytest.raises(ParameterError, match="unknown physical parameter"):
        PhysicalParameters.from_dict({"viscosity": "1 Pa"})


@pytest.mark.parametrize(("name", "unit"), [("L", "m"), ("E", "Pa"), ("Q", "Pa"),
                                            ("zeta_c", "Pa\\*s/m\\*\\*2"), ("v_p", "m/s")])
def test_bare_number_for_a_dimensional_parameter_is_rejected_by_name(name, unit):
    with pytest.raises(ParameterError, match=f"'{name}' needs a unit \\(Table I: {unit}\\)"):
        PhysicalParameters(**{name: 15})
    assert PhysicalParameters(w=0.2).w.magnitude == 0.2  # the ratio w stays a bare number


def test_from_si_is_the_explicit_door_for_si_magnitudes():
    p = PhysicalParameters.from_si({"L": 2e-5, "E": 250.0})
    assert p.L.to("um").magnitude == pytest.approx(20.0)
    assert p.si()["E"] == 250.0


def test_table_range_flags():
    assert PhysicalParameters().outside_table_range() == {}
    flagged = PhysicalParameters(E="1000 Pa").outside_table_range()
    assert set(flagged) == {"E"} and "Table I range" in flagged["E"]


@settings(max_examples=30, deadline=None)
@given(w=st.floats(0.01, 0.99), a=st.floats(1e-3, 1e2), eps=st.floats(1e-5, 1e3),
       Q=finite, Qc=st.floats(0, 5), Qmu=finite, vp=st.floats(0, 2), ratio=st.floats(0.1, 50))
def test_physical_dimensionless_round_trip(w, a, eps, Q, Qc, Qmu, vp, ratio):
    p = Dimensionless(w=w, a=a, eps=eps, Q=Q, Qc=Qc, Qmu=Qmu, vp=vp, gc_length_ratio=ratio)
    back = PhysicalParameters.from_dimensionless(p).to_dimensionless()
    for name in p.names():
        assert getattr(back, name) == pytest.approx(getattr(p, name), rel=1e-12, abs=1e-15)


def test_physical_file_round_trip(tmp_path):
    p = PhysicalParameters(E="250 Pa", chi_cbar="50 Pa")
    for suffix in (".toml", ".json"):
        path = tmp_path / f"phys{suffix}"
        p.to_file(path)
        q = PhysicalParameters.from_file(path)
        assert q.to_dimensionless() == p.to_dimensionless()
    assert "physical" in json.loads((tmp_path / "phys.json").read_text())


def test_force_conversion_round_trip():
    s = PhysicalParameters().scales
    f = s.force(0.03)  # 9 Pa on a 1 um diameter
    assert f.to("pN").magnitude == pytest.approx(9.0 * math.pi * 0.25, rel=1e-12)
    assert s.load_from_force(f) == pytest.approx(0.03)
    assert s.load_from_force_pN(7.0685834705770345) == pytest.approx(0.03)
    with pytest.raises(ParameterError, match="wrong units"):
        s.load_from_force(Quantity(1.0, "m"))
    assert s.load_from_force("7.0685834705770345 pN") == pytest.approx(0.03)
    with pytest.raises(ParameterError, match="force needs a unit"):
        s.load_from_force(7.0)
    assert set(TABLE_I) == set(PhysicalParameters.names())


@settings(max_examples=40, deadline=None)
@given(eps=st.floats(1e-6, 10.0), Qmu=st.floats(-0.2, 0.2), vp=st.floats(0.0, 1.0))
def test_replace_is_the_constructor(eps, Qmu, vp):
    """``replace`` (which validates only the changed groups and copies the instance's dict)
    gives what the constructor gives, derived groups included: nothing derived is cached in
    an instance, so no value of the old groups can travel into the copy."""
    p = Dimensionless(w=0.2, a=0.3)
    derived = [name for name, attr in vars(Dimensionless).items()
               if isinstance(attr, property)]
    for name in derived:
        getattr(p, name)
    assert set(vars(p)) == set(Dimensionless.names())
    new = p.replace(eps=eps, Qmu=Qmu, vp=vp)
    made = Dimensionless(**{**p.to_dict(), "eps": eps, "Qmu": Qmu, "vp": vp})
    assert new == made and hash(new) == hash(made)
    assert all(getattr(new, name) == getattr(made, name) for name in derived)


def test_replace_checks_the_changed_groups():
    with pytest.raises(ParameterError, match="'eps'"):
        Dimensionless().replace(eps=-1.0)
    with pytest.raises(ParameterError, match="parameter name"):
        Dimensionless().replace(epsilon=1.0)
