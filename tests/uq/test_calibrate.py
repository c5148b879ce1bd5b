"""Calibration: parameters recovered from synthetic data within their reported uncertainty,
posterior against the Jacobian, the paper's choice of Q_mu, and clear errors."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.stats import chi2 as chi2_law

from neurogel.analytic.neurite import neurite_state_metamodel
from neurogel.neurite.towing import tow
from neurogel.neurite.whole import solve_neurite_full
from neurogel.parameters import ParameterError
from neurogel.physical import PhysicalParameters
from neurogel.results import Status
from neurogel.uq.calibrate import CalibrationProblem, fit, posterior
from neurogel.uq.forward import predict
from neurogel.uq.observations import Observations
from neurogel.uq.space import ParameterSpace

#: The statistics of the fits are checked on the meta-model, asked for by name (closed forms:
#: hundreds of fits and an MCMC run in seconds); the full model's fit is checked by
#: test_paper_choice_of_qmu_by_the_full_model and its predictions by the towing module.
ROUTE = "metamodel"
TRUTH = np.array([60.0, -3.0])  # chi_cbar (Pa), sigma_mu (Pa)
SPACE = ParameterSpace.from_specs(["chi_cbar=10Pa:100Pa", "sigma_mu=-30Pa:30Pa"])


def towing_data(rng: np.random.Generator, with_length: bool = True) -> Observations:
    """Velocities above the growth threshold and static lengths below it, with noise."""
    rows = [("velocity", f, 0.0, 1.0) for f in np.linspace(20.0, 60.0, 6)]
    if with_length:
        rows += [("length", f, 0.0, 1.0) for f in np.linspace(-2.0, 2.0, 5)]
    template = Observations.from_rows(rows)
    exact = predict(SPACE, TRUTH, template, ROUTE)
    sigma = np.where(np.array(template.observable) == "velocity", 0.5, 0.05 * exact)
    noisy = exact + sigma * rng.standard_normal(template.size)
    return Observations(template.observable, template.force_pN, noisy, sigma, True)


@pytest.mark.parametrize("route", ["metamodel", "full"])
def test_predictions_agree_with_the_towing_module_and_the_neurite_solvers(route):
    """Each force solved alone by tow (its pint scales, its own threshold) against the
    predictions of one parameter set (the threshold once, the forces continued in order);
    the full route to its solver tolerance."""
    obs = Observations.from_rows([("velocity", 40.0, 0, 1), ("length", 1.0, 0, 1),
                                  ("velocity", 30.0, 0, 1), ("length", 0.5, 0, 1),
                                  ("velocity", -5.0, 0, 1), ("length", -5.0, 0, 1),
                                  ("neurite_velocity", None, 0, 1)])
    space = ParameterSpace.from_specs(["E", "chi_cbar", "sigma_mu=-30Pa:30Pa", "zeta_c"])
    x = np.array([250.0, 60.0, -3.0, 3e14])
    got = predict(space, x, obs, route)
    phys = space.point(x)
    p = phys.to_dimensionless()
    rel = 1e-10 if route == "metamodel" else 1e-7
    towed = [tow(p, f, route, physical=phys) for f in obs.force_pN[:6]]
    assert [r.state.value for r in towed] == ["motile", "static"] * 2 + ["collapse"] * 2
    for k, r in enumerate(towed):
        want = r.velocity_um_per_h if obs.observable[k] == "velocity" else r.length_um
        assert got[k] == pytest.approx(want, rel=rel, abs=1e-300), k
    neurite = (neurite_state_metamodel(p) if route == "metamodel"
               else solve_neurite_full(p).state)
    assert got[6] == pytest.approx(neurite.velocity * phys.scales.velocity.magnitude, rel=rel)
    assert got[6] > 0


def test_parameters_are_recovered_within_their_reported_uncertainty(rng):
    res = fit(CalibrationProblem(SPACE, towing_data(rng), ROUTE))
    assert res.success and res.identifiable
    assert np.all(np.abs(res.values - TRUTH) <= 3 * res.std)
    assert np.all(res.std < [2.0, 0.1])  # informative, not vacuous
    assert chi2_law.ppf(0.001, res.dof) < res.chi2 < chi2_law.ppf(0.999, res.dof)


def test_reported_uncertainty_matches_the_scatter_over_noise_draws(rng):
    fits = np.array([fit(CalibrationProblem(SPACE, towing_data(rng), ROUTE), n_starts=8).values
                     for _ in range(12)])
    reported = fit(CalibrationProblem(SPACE, towing_data(rng), ROUTE), n_starts=8).std
    scatter = fits.std(axis=0, ddof=1)
    assert np.all(scatter / reported > 0.5) and np.all(scatter / reported < 1.6)


def test_unknown_sigma_is_estimated_from_the_residuals(rng):
    obs = towing_data(rng, with_length=False)
    blind = Observations(obs.observable, obs.force_pN, obs.value, np.ones(obs.size), False)
    space = ParameterSpace.from_specs(["chi_cbar=10Pa:100Pa"],
                                      base=PhysicalParameters(sigma_mu=f"{TRUTH[1]} Pa"))
    res = fit(CalibrationProblem(space, blind, ROUTE))
    assert res.sigma_scale == pytest.approx(0.5, rel=0.6)  # the velocity noise is 0.5 um/h
    assert abs(res.value("chi_cbar") - TRUTH[0]) <= 3 * res.stddev("chi_cbar")
    assert res.stddev("chi_cbar") < 2.0


def test_velocity_alone_cannot_separate_contractility_and_stall_stress(rng):
    # both enter the velocity only through Q_s: the Jacobian is singular
    res = fit(CalibrationProblem(SPACE, towing_data(rng, with_length=False), ROUTE))
    assert not res.identifiable and not res.success
    assert res.status is Status.UNDETERMINED
    assert np.all(np.isinf(res.std))
    assert "do not determine ['chi_cbar', 'sigma_mu']" in res.message


def test_posterior_agrees_with_the_jacobian_and_is_reproducible(rng):
    problem = CalibrationProblem(SPACE, towing_data(rng), ROUTE)
    best = fit(problem)
    post = posterior(problem, best, n_steps=300, burn=100, seed=3)
    assert np.all(np.abs(post["mean"].values - best.values) < 0.5 * best.std)
    assert np.allclose(post["std"].values, best.std, rtol=0.35)
    assert 0.2 < post.attrs["acceptance_fraction"] < 0.9
    short = [posterior(problem, best, n_steps=20, burn=5, seed=4) for _ in range(2)]
    np.testing.assert_array_equal(short[0]["samples"].values, short[1]["samples"].values)


def test_paper_choice_of_qmu_by_the_metamodel():
    """About 10 um/h at the other Table I values needs sigma_mu ~ -4.7 Pa (Qmu ~ -0.016);
    the paper's Qmu = 0.03 (9 Pa) gives a static neurite in the meta-model."""
    space = ParameterSpace.from_specs(["sigma_mu=-90Pa:90Pa"])
    obs = Observations.from_rows([("neurite_velocity", None, 10.0, 1.0)])
    res = fit(CalibrationProblem(space, obs, "metamodel"))
    assert res.success and res.route == "metamodel"
    assert res.groups["Qmu"] == pytest.approx(-0.0158, abs=5e-4)
    assert predict(space, res.values, obs, "metamodel")[0] == pytest.approx(10.0, rel=1e-6)
    assert neurite_state_metamodel(PhysicalParameters().to_dimensionless()).state.value == \
        "static"


def test_bad_input_is_refused():
    one = Observations.from_rows([("neurite_velocity", None, 10.0, None)])
    with pytest.raises(ParameterError, match="without sigma"):
        CalibrationProblem(ParameterSpace.from_specs(["sigma_mu=-9Pa:9Pa"]), one)
    with pytest.raises(ParameterError, match="valid routes"):
        CalibrationProblem(SPACE, one, route="exact")
    with pytest.raises(ParameterError, match="n_starts"):
        fit(CalibrationProblem(SPACE, Observations.from_rows(
            [("velocity", 40.0, 5.0, 1.0)] * 3)), n_starts=0)
    with pytest.raises(ParameterError, match="outside the bounds"):
        fit(CalibrationProblem(SPACE, one.__class__.from_rows(
            [("velocity", 40.0, 5.0, 1.0)] * 3)), x0=np.array([500.0, 0.0]))


def test_unreachable_data_give_a_status_not_an_exception():
    # a static length at a force where every parameter in the bounds is motile
    obs = Observations.from_rows([("length", 500.0, 1.0, 0.1)])
    res = fit(CalibrationProblem(ParameterSpace.from_specs(["sigma_mu=-9Pa:9Pa"]), obs), n_starts=8)
    assert not res.success and "no starting point" in res.message


@pytest.mark.slow
def test_paper_choice_of_qmu_by_the_full_model():
    """The free-boundary model needs a much more negative stall stress than the meta-model
    for 10 um/h; the fit starts from the meta-model's value and matches the target."""
    space = ParameterSpace.from_specs(["sigma_mu=-90Pa:90Pa"])
    obs = Observations.from_rows([("neurite_velocity", None, 10.0, 1.0)])
    full = fit(CalibrationProblem(space, obs))  # the default route: the full model
    assert full.success, full.message
    assert predict(space, full.values, obs, "full")[0] == pytest.approx(10.0, rel=1e-4)
    assert full.route == "full" and full.to_dataset(obs).attrs["route"] == "full"
    meta = fit(CalibrationProblem(space, obs, "metamodel"))
    assert full.value("sigma_mu") < meta.value("sigma_mu") - 3 * full.stddev("sigma_mu")
    assert full.groups["Qmu"] < -0.1


def test_a_fit_stopped_by_a_bound_says_so(rng):
    # truth: 60 Pa, outside the range
    narrow = ParameterSpace.from_specs(["chi_cbar=10Pa:40Pa", "sigma_mu=-30Pa:30Pa"])
    res = fit(CalibrationProblem(narrow, towing_data(rng), ROUTE))
    assert res.value("chi_cbar") == pytest.approx(40.0, rel=1e-4)
    assert "['chi_cbar'] ended on a bound" in res.message
