"""Brent's method of neurogel.analytic.roots against scipy's brentq."""

import math

import pytest
from scipy.optimize import brentq

from neurogel.analytic.roots import brent

CASES = [
    (lambda x: x**3 - 2 * x - 5, 2.0, 3.0),
    (lambda x: math.cos(x) - x, 0.0, 1.0),
    (lambda x: math.exp(x) - 1e3, -5.0, 20.0),
    (lambda x: math.tanh(50 * (x - 0.3)), -1.0, 1.0),
    (lambda x: (x - 1e-9) * (1 + x * x), -1e3, 1e3),
]


@pytest.mark.parametrize(("f", "a", "b"), CASES)
def test_brent_agrees_with_scipy_to_the_tolerance(f, a, b):
    r = brent(f, a, b, xtol=1e-15)
    ref = brentq(f, a, b, xtol=1e-15)
    assert r.converged
    assert abs(r.root - ref) <= 4e-15 + 1e-14 * abs(ref)
    assert r.iterations <= 200


def test_a_triple_root_is_found_by_bisection_steps():
    r = brent(lambda x: (x - 0.7) ** 3, -1.0, 2.0)  # scipy's brentq gives up at 100 steps
    assert r.converged and abs(r.root - 0.7) < 1e-5


def test_brent_needs_a_sign_change_and_reports_no_convergence():
    with pytest.raises(ValueError, match="differ in sign"):
        brent(lambda x: x * x + 1, -1.0, 1.0)
    assert not brent(lambda x: math.tanh(50 * (x - 0.3)), -1.0, 1.0, maxiter=3).converged
    assert brent(lambda x: x, 0.0, 1.0).root == 0.0


@pytest.mark.parametrize(("f", "a", "b"), CASES)
def test_end_values_given_are_not_evaluated_again(f, a, b):
    calls = []

    def counted(x):
        calls.append(x)
        return f(x)

    plain = brent(counted, a, b, xtol=1e-15)
    n_plain, calls[:] = len(calls), []
    given = brent(counted, a, b, xtol=1e-15, fa=f(a), fb=f(b))
    assert given.root == plain.root and given.iterations == plain.iterations
    assert len(calls) == n_plain - 2 and a not in calls and b not in calls
