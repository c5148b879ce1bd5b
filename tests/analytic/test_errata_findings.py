"""Findings of docs/errata.md, entries 2, 12 and 13, each shown by the model's own solvers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from neurogel.analytic import metamodel, static_eps0
from neurogel.parameters import Dimensionless
from neurogel.routes import get_route

WEDGE = Dimensionless(Qc=0.01, Qmu=0.05)  # Qc < Qmu: Qs0 lies between them, below Qmu


@pytest.mark.parametrize("Q", [0.02, 0.04, 0.0463, 0.0465, 0.049])
def test_appendix_a_psi_is_monotone_with_the_sign_of_qc_minus_q(Q):
    """Entry 2: d psi/dl has the sign of f0 (Qc - Q), whatever the order of Qmu and Qc, so
    the mass residual log(mean rho) is monotone in l for every load."""
    for p in (WEDGE.replace(Q=Q), Dimensionless(Q=Q)):
        lengths = np.geomspace(1e-3, 1e3, 200)
        r = np.array([static_eps0.mass_residual(float(x), p) for x in lengths])
        steps = np.diff(r) * math.copysign(1.0, p.Qc - p.Q)
        assert np.all(steps >= -1e-14)


def test_the_static_state_exists_between_qmu_and_qs0_in_either_order():
    """Entry 2: with Qc < Qmu the root of Eq. eq_integ_length exists for Qs0 < Q < Qmu (the
    printed condition Q_hat < Qs0 - Qmu would exclude every such load), decreasing from
    infinity at Qs0 to 0 at Qmu; outside that interval there is none."""
    qs0 = static_eps0.threshold(WEDGE)
    assert WEDGE.Qc < qs0 < WEDGE.Qmu
    loads = np.linspace(qs0, WEDGE.Qmu, 12)[1:-1]
    lengths = [static_eps0.static_length(WEDGE.replace(Q=float(q))).length for q in loads]
    assert all(math.isfinite(x) and x > 0 for x in lengths)
    assert np.all(np.diff(lengths) < 0)
    assert lengths[0] > 10 * lengths[-1]
    for q in (qs0 - 1e-3, WEDGE.Qmu + 1e-3):
        assert not static_eps0.static_length(WEDGE.replace(Q=q)).success


def test_the_metamodel_velocity_does_not_vanish_as_eps_goes_to_zero():
    """Entry 12: the full model's wave velocity falls like sqrt(eps) as eps -> 0 (the
    microtubule density layer, as in the w -> 0 limit V = p sqrt(eps (1 + 1/a))/sqrt(1 + p)),
    while the meta-model's tends to (1 - w)(1 + f0)(Q - Qs0): at eps = 1e-3 it is more than
    five times the full model's, at the axoplasm under Q = 0.1 and at the motile neurite."""
    full, meta = get_route("full"), get_route("metamodel")

    def velocities(eps: float) -> tuple[float, float]:
        p = Dimensionless(eps=eps, Q=0.1)
        return (full.point(p, full.threshold(p)).velocity,
                meta.point(p, meta.threshold(p)).velocity)

    (f4, m4), (f3, m3) = velocities(1e-4), velocities(1e-3)
    assert f3 / f4 == pytest.approx(math.sqrt(10.0), rel=0.05)
    assert m3 / m4 == pytest.approx(1.0, abs=1e-3)
    assert m3 / f3 > 5.0
    motile = Dimensionless(eps=1e-3, Qmu=-0.0158)
    vf = full.neurite(motile).velocity  # type: ignore[misc]
    vm = meta.neurite(motile).velocity  # type: ignore[misc]
    assert vf > 0 and vm / vf > 5.0


def test_the_metamodel_velocity_limit_at_eps_zero():
    """Entry 12: eta_eff -> 1 and f_eff -> f0 = w/((1 + a)(1 - w)) as eps -> 0 (n = 2), so
    V_n -> (1 - w)(1 + f0)(Q - Qs0), a finite velocity."""
    p = Dimensionless(eps=1e-12, Q=0.1)
    f0 = p.w / ((1 + p.a) * (1 - p.w))
    expected = (1 - p.w) * (1 + f0) * (p.Q - static_eps0.threshold(p))
    assert metamodel.motile_velocity(p) == pytest.approx(expected, rel=1e-9)
