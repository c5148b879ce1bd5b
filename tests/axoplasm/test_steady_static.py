"""Static states at finite eps: limits, an independent solver, convergence, invariances."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_bvp

from neurogel.analytic import static_eps0
from neurogel.axoplasm.static import branch_load, solve_static, static_branch
from neurogel.axoplasm.waves import stalling_threshold
from neurogel.parameters import Dimensionless
from neurogel.results import Status


def _bvp_length(p: Dimensionless) -> float:
    """Static length by scipy's solve_bvp on the first-order system in y = x / l."""
    w, a, eps = p.w, p.a, p.eps
    l0 = static_eps0.static_length(p).length
    y = np.linspace(0.0, 1.0, 200)
    u0 = np.log(static_eps0.density(l0 * y, l0, p))
    v0 = static_eps0.velocity(l0 * y, l0, p)

    def rhs(y, Y, q):
        u, J, v, s = Y
        length = q[0]
        return np.vstack([length / (1 - w) * (v - J * np.exp(-u)),
                          length * eps * (1 - np.exp(u)), s,
                          length**2 * ((1 + a) * v - J * np.exp(-u)) / w])

    def bc(Ya, Yb, q):
        return np.array([Ya[1], Ya[2], Yb[0] - (p.Qmu - p.Q), Yb[1], Yb[3] - q[0] * (p.Q - p.Qc)])

    Y0 = np.vstack([u0, np.zeros_like(y), v0, l0 * np.gradient(v0, y)])
    sol = solve_bvp(rhs, bc, y, Y0, p=[l0], tol=1e-10, max_nodes=100000)
    assert sol.success, sol.message
    return float(sol.p[0])


@pytest.mark.parametrize("eps,Q", [(0.1, 0.045), (1.0, 0.04), (10.0, 0.045)])
def test_static_length_agrees_with_independent_bvp_solver(eps, Q):
    p = Dimensionless(eps=eps, Q=Q)
    s = solve_static(p)
    assert s.success, s.message
    assert s.length == pytest.approx(_bvp_length(p), rel=1e-7)


@pytest.mark.parametrize("Q", [0.031, 0.045, 0.054])
def test_eps_to_zero_recovers_the_eps0_length_with_order_one_in_eps(Q):
    p = Dimensionless(Q=Q)
    exact = static_eps0.static_length(p).length
    err = [solve_static(p.replace(eps=e)).length / exact - 1 for e in (1e-5, 1e-6)]
    assert abs(err[1]) < 1e-5
    assert err[0] / err[1] == pytest.approx(10.0, rel=0.05)  # first order in eps


def test_profiles_meet_boundary_conditions_and_mass_balance():
    p = Dimensionless(eps=0.3, Q=0.045)
    s = solve_static(p)
    assert s.success
    assert s.x[0] == 0.0 and s.x[-1] == pytest.approx(s.length)
    assert s.rho[-1] == pytest.approx(p.tip_density, rel=1e-13)
    assert s.v[0] == pytest.approx(0.0, abs=1e-14)
    assert s.sigma[-1] == pytest.approx(p.Q, abs=1e-12)
    assert abs(s.v_mu[-1]) < 1e-10 and abs(s.v_mu[0]) < 1e-10  # no flux at either end
    # int_0^l rho dx = l (Sec. II.F), by Clenshaw-Curtis quadrature on the mesh
    mean = s.mesh.integrate(s.rho)
    assert mean == pytest.approx(1.0, abs=1e-11)
    ds = s.to_xarray()
    assert set(ds.data_vars) == {"rho", "v", "v_mu", "sigma"}
    assert ds.attrs["length"] == s.length and "neurogel_version" in ds.attrs


def test_spectral_convergence_under_mesh_refinement():
    p = Dimensionless(eps=1e-2, Q=0.05)
    ref = solve_static(p, n=96).length
    degrees = [8, 12, 16, 20]
    errs = np.array([abs(solve_static(p, n=n).length - ref) for n in degrees])
    assert np.all(np.diff(np.log(errs)) < 0)
    slope = np.polyfit(degrees, np.log(errs), 1)[0]
    assert slope < -0.5  # error ~ exp(-c n): faster than any power of 1/n
    assert errs[-1] < 1e-6 * ref


def test_no_static_state_outside_the_thresholds():
    p = Dimensionless(eps=1.0)
    below = solve_static(p.replace(Q=p.Qmu - 0.01))
    assert below.status is Status.NO_SOLUTION and "collapse" in below.message
    Q_s = stalling_threshold(p).Q_s
    above = solve_static(p.replace(Q=Q_s + 1e-4))
    assert above.status is Status.NO_SOLUTION and "motile" in above.message
    assert math.isnan(above.length)


def test_near_the_threshold_the_length_is_long_but_finite():
    p = Dimensionless(eps=1e-2)
    Q_s = stalling_threshold(p).Q_s
    s = solve_static(p.replace(Q=Q_s - 1e-5))
    assert s.success and s.length > 10 * p.velocity_layer_width
    Q, status, _ = branch_load(p, s.length)
    assert status.success and Q == pytest.approx(Q_s - 1e-5, abs=1e-11)


def test_static_branch_rises_from_Qmu_to_Q_s():
    p = Dimensionless(eps=0.1)
    ds = static_branch(p, n_points=25, n=40)
    Q = ds.Q.values
    assert np.all(ds.status.values >= 0)
    assert np.all(np.diff(Q) > -1e-11)  # increasing, flat to round-off once l >> layer
    assert np.all(np.diff(Q)[:15] > 0)
    assert Q[0] - p.Qmu < 1e-3 * (ds.attrs["Q_s"] - p.Qmu)
    assert ds.attrs["Q_s"] - Q[-1] < 1e-9
    assert ds.attrs["Q_mu"] == p.Qmu and "neurogel_version" in ds.attrs
    # each point lies on the branch that solve_static inverts
    mid = ds.isel(length=12)
    s = solve_static(p.replace(Q=float(mid.Q)))
    assert s.length == pytest.approx(float(mid.length), rel=1e-8)


@settings(max_examples=6, deadline=None)
@given(shift=st.floats(-0.25, 0.5))
def test_only_load_differences_matter(shift):
    p = Dimensionless(eps=0.2, Q=0.045)
    q = p.replace(Q=p.Q + shift, Qc=p.Qc + shift, Qmu=p.Qmu + shift)
    assert solve_static(q, n=32).length == pytest.approx(solve_static(p, n=32).length,
                                                          rel=1e-9)


def test_invalid_arguments_raise_before_work():
    p = Dimensionless(Q=0.04)
    with pytest.raises(ValueError, match="length_guess"):
        solve_static(p, length_guess=-1.0)
    with pytest.raises(ValueError, match="valid options"):
        solve_static(p, resolution=3)
    with pytest.raises(ValueError, match="lengths"):
        static_branch(p, lengths=np.array([2.0, 1.0]))
    with pytest.raises(ValueError, match="length"):
        branch_load(p, 0.0)
