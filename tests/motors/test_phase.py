"""Phase diagram with the contractile-instability region."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.analytic import metamodel
from neurogel.motors import MotorParameters
from neurogel.motors.phase import axoplasm_state, phase_diagram
from neurogel.motors.stability import threshold
from neurogel.parameters import Dimensionless, ParameterError
from neurogel.results import STATE_CODES, State


def test_regions_follow_the_thresholds():
    p, m = Dimensionless(), MotorParameters(D=0.1, tau_c=1.0)
    qcs, qs = np.linspace(0.1, 6.0, 7), np.linspace(-0.05, 0.5, 6)
    ds = phase_diagram(p, m, "Qc", qcs, "Q", qs)
    assert ds.state.shape == (6, 7) and ds.unstable.dtype == bool
    star = threshold(p, m).Qc
    np.testing.assert_array_equal(ds.unstable.values, np.broadcast_to(qcs > star, (6, 7)))
    for i, q in enumerate(qs):
        for j, qc in enumerate(qcs):
            pt = p.replace(Q=q, Qc=qc)
            assert ds.state.values[i, j] == STATE_CODES[axoplasm_state(pt)]
            assert ds.Q_s.values[i, j] == pytest.approx(metamodel.threshold(pt))
    assert np.all(np.isnan(ds.growth_rate.values[~ds.unstable.values]))
    assert np.all(ds.growth_rate.values[ds.unstable.values] > 0)


def test_motor_axes_and_validation():
    ds = phase_diagram(Dimensionless(Qc=3.0), MotorParameters(), "D", [0.01, 1.0], "tau_c",
                       [0.5, 5.0])
    assert bool(ds.unstable.values[1, 0]) and not bool(ds.unstable.values[0, 1])
    assert ds.attrs["x"] == "D"
    with pytest.raises(ParameterError, match="valid names"):
        phase_diagram(Dimensionless(), MotorParameters(), "vp", [0.1], "Q", [0.0])
    with pytest.raises(ParameterError, match="differ"):
        phase_diagram(Dimensionless(), MotorParameters(), "Q", [0.1], "Q", [0.0])
    with pytest.raises(ParameterError, match="'a'"):
        phase_diagram(Dimensionless(), MotorParameters(), "a", [-1.0], "Q", [0.0])


def test_axoplasm_state_three_regions():
    p = Dimensionless()
    assert axoplasm_state(p.replace(Q=0.0)) is State.COLLAPSE
    assert axoplasm_state(p.replace(Q=0.04)) is State.STATIC
    assert axoplasm_state(p.replace(Q=0.5)) is State.MOTILE


def test_wave_route_uses_the_three_field_threshold():
    from neurogel.motors.waves import stalling_threshold

    p, m = Dimensionless(eps=1.0), MotorParameters(D=0.1, tau_c=1.0, c_tip=0.5)
    ds = phase_diagram(p, m, "Q", [0.04, 0.06], "Qc", [0.3], route="waves")
    q_s = stalling_threshold(p, m).Q_s
    np.testing.assert_allclose(ds.Q_s.values, q_s)
    assert ds.state.values.tolist() == [[STATE_CODES[State.STATIC], STATE_CODES[State.MOTILE]]]
    assert ds.attrs["route"] == "waves"
    with pytest.raises(ParameterError, match="route"):
        phase_diagram(p, m, "Q", [0.04], "Qc", [0.3], route="exact")
