"""Problem and option validation, failure statuses, output, coupling and progress."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import xarray as xr

from neurogel.analytic import growth_cone
from neurogel.axoplasm import (
    AxoplasmProblem,
    SolverOptions,
    TipCoupling,
    classify_by_simulation,
    simulate,
    write_dataset,
)
from neurogel.axoplasm.timestep import default_budget, default_start
from neurogel.parameters import Dimensionless, ParameterError
from neurogel.physical import PhysicalParameters
from neurogel.results import State, Status

FAST = Dimensionless(w=0.1, a=0.1, eps=1.0, Q=0.5, Qc=0.3, Qmu=0.03)


@pytest.mark.parametrize("kw, match", [
    (dict(l0=0.0, t_end=1.0), "'l0'.*\\(0, inf\\)"),
    (dict(l0=1.0, t_end=-2.0), "'t_end'.*\\(0, inf\\)"),
    (dict(l0=math.nan, t_end=1.0), "'l0' must be finite"),
    (dict(l0=1.0, t_end=1.0, rho0=np.array([1.0, -1.0])), "'rho0'.*\\(0, inf\\)"),
    (dict(l0=1.0, t_end=1.0, rho0=np.ones((2, 2))), "'rho0'"),
])
def test_invalid_problems_name_the_argument(kw, match):
    with pytest.raises(ParameterError, match=match):
        AxoplasmProblem(FAST, **kw)


def test_invalid_params_type_and_callable_density():
    with pytest.raises(ParameterError, match="'params'"):
        AxoplasmProblem({"w": 0.1}, l0=1.0, t_end=1.0)  # type: ignore[arg-type]
    prob = AxoplasmProblem(FAST, l0=1.0, t_end=1.0, rho0=lambda x: -np.ones_like(x))
    with pytest.raises(ParameterError, match="'rho0'"):
        simulate(prob, n_cells=8)


@pytest.mark.parametrize("kw, match", [
    (dict(n_cells=4), "'n_cells' must be >= 8"),
    (dict(n_cells=10.5), "'n_cells' must be an integer"),
    (dict(rtol=0.5), "'rtol'.*\\(0, 0.1\\)"),
    (dict(atol=0.0), "'atol'"),
    (dict(regrid_factor=1.0), "'regrid_factor'"),
    (dict(fixed_step=-1.0), "'fixed_step'"),
    (dict(max_steps=0), "'max_steps'"),
])
def test_invalid_options_name_the_argument(kw, match):
    with pytest.raises(ParameterError, match=match):
        SolverOptions(**kw)


def test_invalid_save_times():
    prob = AxoplasmProblem(FAST, l0=1.0, t_end=1.0)
    with pytest.raises(ParameterError, match="save_times"):
        simulate(prob, save_times=np.array([0.0, 2.0]))
    with pytest.raises(ParameterError, match="n_saves"):
        simulate(prob, n_saves=1)


def test_step_limit_is_a_failure_status_not_a_state():
    res = simulate(AxoplasmProblem(FAST, l0=10.0, t_end=10.0), n_cells=16, max_steps=5)
    assert res.status is Status.MAX_ITERATIONS and not res.success
    assert res.state is State.FAILED and "max_steps" in res.message
    assert math.isnan(res.velocity)  # a failed run reports no velocity


def test_non_finite_coupling_fails_with_status():
    bad = TipCoupling(lambda Q, V, length: math.nan, name="broken")
    res = simulate(AxoplasmProblem(FAST, l0=10.0, t_end=10.0, coupling=bad), n_cells=16)
    assert res.status < 0 and res.state is State.FAILED and res.message


def test_density_failure_is_reported():
    """A load making the tip density underflow is stopped with a status, not a state."""
    p = FAST.replace(Q=800.0, Qc=800.0)
    res = simulate(AxoplasmProblem(p, l0=1.0, t_end=1.0), n_cells=8)
    assert not res.success and res.state is State.FAILED
    assert res.status in (Status.DENSITY_OUT_OF_RANGE, Status.NON_FINITE,
                          Status.CONVERGENCE_FAILURE, Status.STEP_UNDERFLOW)


def test_growth_cone_coupling_sets_the_load():
    p = FAST.replace(vp=0.5, Q=0.0)
    res = simulate(AxoplasmProblem(p, l0=10.0, t_end=5.0,
                                   coupling=TipCoupling.growth_cone(p)),
                   n_cells=16, decide=False)
    ds = res.to_xarray()
    Q = float(ds.Q[-1])
    assert res.success and Q != p.Q
    assert abs(growth_cone.velocity(p, Q) - res.velocity) < 1e-8


def test_dataset_contents_roundtrip_and_physical_units(tmp_path):
    phys = PhysicalParameters()
    prob = AxoplasmProblem.from_physical(phys, l0=10.0, t_end=50.0)
    res = simulate(prob, n_cells=16, save_times=np.array([0.0, 10.0, 20.0]), decide=False)
    ds = res.to_xarray()
    assert ds.sizes == {"time": 4, "cell": 16, "face": 17}          # 3 saves + final state
    assert ds.attrs["param_eps"] == pytest.approx(phys.to_dimensionless().eps)
    assert ds.attrs["neurogel_version"] and ds.attrs["option_n_cells"] == 16
    s = phys.scales
    physical = res.to_xarray(physical=True)
    np.testing.assert_allclose(physical.length, ds.length * s.length.magnitude)
    np.testing.assert_allclose(physical.time, ds.time * s.time.to("h").magnitude)
    np.testing.assert_allclose(physical.sigma, ds.sigma * 300.0)
    assert physical.v_mu.attrs["units"] == "um/h" and ds.v_mu.attrs["units"] == "1"
    np.testing.assert_allclose(ds.sigma.isel(face=-1), ds.Q)            # sigma(l) = Q
    np.testing.assert_allclose(ds.v_mu.isel(face=-1), ds.velocity, rtol=1e-4)  # Newton tol
    for name in ("run.nc", "run.zarr"):
        path = write_dataset(ds, tmp_path / name)
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # plain xarray, no fallback warnings
            back = (xr.open_dataset(path, engine="h5netcdf") if name.endswith(".nc")
                    else xr.open_zarr(path))
        np.testing.assert_allclose(back.rho, ds.rho)
        assert back.attrs["Conventions"] == "CF-1.10"
        assert all("units" in v.attrs for v in back.variables.values())
        back.close()
    with pytest.raises(ValueError, match="must end in"):
        write_dataset(ds, tmp_path / "run.txt")


def test_progress_callback_and_classify_defaults():
    seen = []
    res = classify_by_simulation(FAST.replace(Q=-0.2), n_cells=16, progress=seen.append)
    assert res.state is State.COLLAPSE and seen and seen[-1].t <= res.problem.t_end
    assert res.problem.l0 == pytest.approx(max(FAST.density_layer_width,
                                               10 * FAST.velocity_layer_width))


@pytest.mark.parametrize("Q", [0.1, 0.045])  # motile after 492 steps, static after 18
def test_saves_over_run_cover_the_span_and_leave_the_run_unchanged(Q):
    p = Dimensionless(Q=Q)
    length, rho0 = default_start(p)
    prob = AxoplasmProblem(p, l0=length, t_end=default_budget(p), rho0=rho0)
    plain = simulate(prob, n_saves=21)
    spread = simulate(prob, n_saves=21, saves_over_run=True)
    assert (spread.state, spread.length, spread.velocity, spread.t_final) == (
        plain.state, plain.length, plain.velocity, plain.t_final)
    times = np.asarray(spread.snapshots.times)
    assert len(plain.snapshots.times) < 21 <= times.size <= 2 * 21
    # the record ends at the decision, where the plain run's does, with the same state
    span = spread.t_final
    assert times[0] == 0.0 and times[-1] == span == spread.decision_time
    assert plain.snapshots.times[-1] == plain.decision_time == span
    assert spread.final_length == pytest.approx(plain.final_length, rel=1e-5)
    assert np.all(np.diff(times) > 0) and np.max(np.diff(times)) < 0.2 * span
