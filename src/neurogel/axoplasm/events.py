"""State decisions of a time-dependent run: collapse, static, motile or undecided.

The run is sampled every ``monitor_interval`` (default ``min(0.25/eps, t_end/40)``, the
turnover time ``1/eps`` being the slowest physical relaxation time away from the stalling
threshold).  From the samples ``(t_k, l_k, V_k)``:

* **collapse** -- ``l`` falls below ``collapse_length`` (default ``1e-3 min(l0, sqrt(w/a))``);
  the crossing time is interpolated within the step.  A collapse is also decided when ``l``
  decays geometrically (criteria below) to a limit below ``collapse_length``: short
  neurites shrink exponentially, at a rate ~ eps (Q_mu - Q), and the reported time is the
  extrapolated time at which ``l`` reaches ``collapse_length``.
* **static** -- ``l`` converges.  At some lag ``L`` (1, 2, 4, ... samples) the last four
  samples ``l_{k-3L}, ..., l_k`` decay geometrically: two consistent ratios
  ``q = (l_k - l_{k-L}) / (l_{k-L} - l_{k-2L})`` (rates within 10 %, ``0 < q < 0.9`` so the
  rate is measured, not guessed).  The Aitken limit ``l_k + (l_k - l_{k-L}) q / (1 - q)``
  must be confirmed by the same extrapolation one and two lags earlier; the uncertainty
  (the smaller of the remaining change and the larger change of the extrapolated limit
  between these windows, :func:`stable_limit`) must be below ``static_tol * l_inf``, and
  ``l_inf`` must exceed ten collapse lengths.  The change of ``l``
  over one large implicit step is never used: a slow mode (rate ~ eps, -> 0 near ``Q_s``)
  would pass such a test, while here the slow mode is measured and extrapolated.  If the
  differences are at round-off (``< 1e-12 l``) over three intervals the state is static as
  well.  The residual reported is the scaled residual of the steady equations at the end.
* **motile** -- ``V = dl/dt`` converges the same way to ``V_inf``.  The finite-length
  correction of ``V`` decays as ``l`` grows over the tail length ``1/k`` of the wave's
  density, ``k = (sqrt(V^2 + 4 D eps) - V) / (2 D)``, ``D = (1 - w)(1 + 1/a)`` (the
  linearised far field of the travelling wave, Sec. II.E): at slow points (``V`` small,
  near ``Q_s``) this takes a time ``~ 1/(k V)`` far longer than the turnover time.  So the
  samples used must span a growth of ``l`` of at least one tail length (the rate fitted is
  then that of this mode, not of an earlier transient).  The error of the decision is the
  larger (not the smaller, as for the static length) of the Aitken remaining change and the
  change of the extrapolated limit between two windows (the error of the extrapolation in
  time; the run adds its estimate of the spatial error before reporting it, see
  :func:`neurogel.axoplasm.timestep.spatial_error`).  Motile is decided only when this
  error is below ``motile_tol V_inf / 2``, ``V_inf`` exceeds ``1e-3 sqrt(eps (1 + 1/a))`` (a
  thousandth of the velocity scale of the travelling wave) and ten times the
  error.  A plateau also counts: ``V`` within ``motile_tol / 2`` of its mean over samples
  over which ``l`` grew by at least three tail lengths (the remaining correction is then
  below the spread / 19).
* a static state is never decided at a tip load at rest ``Q <= Q_mu`` (the collapse side of
  the microtubule stall load, :func:`neurogel.results.classify`): there the static
  length of Eq. eq_integ_length is zero, and at small ``eps`` the shrinking is so slow
  (rate ~ eps (Q_mu - Q)) that its slow mode alone would look converged.  Such a run ends
  collapsed or undecided, as the eps -> 0, meta-model and full routes say.
* **undecided** -- none of these before ``t_end``: near ``Q_s`` the rates vanish and the
  solver says so rather than guess.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..parameters import Dimensionless
from ..results import State, classify

__all__ = ["Decision", "StateMonitor", "tail_length"]

RATIO_MAX = 0.9
RATE_AGREEMENT = 0.1
ROUND_OFF = 1e-12


@dataclass(frozen=True)
class Decision:
    """A decided state with its limit value (length or velocity) and the measured rate."""

    state: State
    value: float
    rate: float
    remaining: float


def geometric_limit(x: list[float], lag: int) -> tuple[float, float, float] | None:
    """Aitken limit of the last four samples at ``lag``: ``(limit, rate per lag, remaining)``.

    ``None`` unless the two successive ratios of differences agree (rates within 20 %) and
    lie in (0, 0.9).

    Examples
    --------
    >>> xs = [1.0 - 0.5 ** k for k in range(8)]
    >>> lim, q, rem = geometric_limit(xs, 1)
    >>> round(lim, 12), round(q, 12)
    (1.0, 0.5)
    """
    if len(x) < 3 * lag + 1:
        return None
    x0, x1, x2, x3 = x[-1 - 3 * lag], x[-1 - 2 * lag], x[-1 - lag], x[-1]
    d1, d2, d3 = x1 - x0, x2 - x1, x3 - x2
    if d1 == 0.0 or d2 == 0.0:
        return None
    q1, q2 = d2 / d1, d3 / d2
    if not (0.0 < q1 < RATIO_MAX and 0.0 < q2 < RATIO_MAX):
        return None
    r1, r2 = -math.log(q1), -math.log(q2)
    if abs(r1 - r2) > RATE_AGREEMENT * max(r1, r2):
        return None
    remaining = d3 * q2 / (1.0 - q2)
    return x3 + remaining, q2, abs(remaining)


def stable_limit(x: list[float], lag: int, cautious: bool = False
                 ) -> tuple[float, float, float] | None:
    """Aitken limit at ``lag`` that the two previous windows (one and two lags earlier)
    confirm.

    Returns ``(limit, ratio, uncertainty)`` where ``uncertainty`` is the smaller (the larger
    when ``cautious``) of the remaining change and the larger change of the extrapolated
    limit between successive windows, or ``None`` when a window is not a consistent
    geometric decay.  Two changes, not one: a slower second mode makes the limits drift,
    and one change between two windows can vanish by chance (a static run at 64 cells saw
    the changes 2.7e-6, 2.2e-6, then 3.9e-8, and decided a length 4.8e-6 off).
    """
    now = geometric_limit(x, lag)
    if now is None:
        return None
    limit, q, remaining = now
    if remaining <= ROUND_OFF * abs(limit):
        return limit, q, remaining
    before, earlier = geometric_limit(x[:-lag], lag), geometric_limit(x[:-2 * lag], lag)
    if before is None or earlier is None:
        return None
    change = max(abs(limit - before[0]), abs(before[0] - earlier[0]))
    pick = max if cautious else min
    return limit, q, pick(remaining, change)


def tail_length(p: Dimensionless, velocity: float) -> float:
    """Decay length ``1/k`` of the density tail behind a wave moving at ``velocity``.

    ``rho - 1 ~ exp(k xi)`` with ``D k^2 + V k = eps``, ``D = (1 - w)(1 + 1/a)`` (the far
    field of the travelling wave, where ``a v ~ -(1 - w)(log rho)'``).

    Examples
    --------
    >>> p = Dimensionless(eps=1e-3)
    >>> round(tail_length(p, 0.0) / p.density_layer_width, 12)
    1.0
    """
    D = (1.0 - p.w) * (1.0 + 1.0 / p.a)
    V = max(velocity, 0.0)
    k = 2.0 * p.eps / (math.sqrt(V * V + 4.0 * D * p.eps) + V)
    return 1.0 / k


@dataclass
class StateMonitor:
    """Collects samples and decides the state (criteria in the module docstring).

    ``rest_load`` is the tip load when the tip is at rest (``Q`` for a fixed load; ``nan``
    when a coupling leaves it unknown, and then no static state is excluded).
    """

    params: Dimensionless
    static_tol: float
    motile_tol: float
    interval: float
    collapse_length: float
    rest_load: float = math.nan
    times: list[float] = field(default_factory=list)
    lengths: list[float] = field(default_factory=list)
    velocities: list[float] = field(default_factory=list)

    @cached_property
    def velocity_floor(self) -> float:
        """``1e-3 sqrt(eps (1 + 1/a))``."""
        p = self.params
        return 1e-3 * math.sqrt(p.eps * (1.0 + 1.0 / p.a))

    def add(self, t: float, length: float, velocity: float) -> Decision | None:
        """Record a sample; return a decision when one is reached."""
        self.times.append(t)
        self.lengths.append(length)
        self.velocities.append(velocity)
        return self._length() or self._motile()
    def _lags(self, every: bool = False) -> list[int]:
        """Lags 1, 2, 4, ... with three full windows (:func:`stable_limit`: ``5 L + 1``
        samples); lag ``L`` is examined every ``L`` samples only (when it has new data), so
        a check costs O(1) on average, or with ``every`` at every sample."""
        k = len(self.times)
        lags, lag = [], 1
        while 5 * lag + 1 <= k:
            if every or (k - 1) % lag == 0:
                lags.append(lag)
            lag *= 2
        return lags

    @cached_property
    def static_possible(self) -> bool:
        """False on the collapse side of ``Q_mu`` (``rest_load <= Q_mu``), where no stable
        static state exists (an unstable one may, :func:`neurogel.results.bistable`: a run
        leaves it)."""
        load = self.rest_load
        return math.isnan(load) or classify(self.params.Qmu, math.inf, load) is not \
            State.COLLAPSE

    def _length(self) -> Decision | None:
        """Static (converged positive limit) or collapse (geometric decay to zero)."""
        ls = self.lengths
        if len(ls) >= 4 and self.static_possible:
            diffs = [abs(b - a) for a, b in zip(ls[-4:-1], ls[-3:], strict=True)]
            if max(diffs) <= ROUND_OFF * ls[-1]:
                return Decision(State.STATIC, ls[-1], math.inf, diffs[-1])
        for lag in self._lags():
            out = stable_limit(ls, lag)
            if out is None:
                continue
            limit, q, uncertainty = out
            rate = -math.log(q) / (lag * self.interval)
            if (limit > 10.0 * self.collapse_length and uncertainty <= self.static_tol * limit
                    and self.static_possible):
                return Decision(State.STATIC, limit, rate, uncertainty)
            if (abs(limit) < self.collapse_length and ls[-1] < ls[-1 - lag]
                    and uncertainty <= 0.1 * ls[-1]):
                t_c = self.times[-1] + math.log(ls[-1] / self.collapse_length) / rate
                return Decision(State.COLLAPSE, t_c, rate, uncertainty)
        return None

    def _grown_lags(self, every: bool = False) -> list[tuple[int, float]]:
        """``(lag, tails)`` of the lags (:meth:`_lags`) over whose window (``4 lag``
        samples) ``l`` grew by ``tails >= 1`` tail lengths: V must stay converged while
        ``l`` grows."""
        vs, ls = self.velocities, self.lengths
        if len(vs) < 4 or vs[-1] <= self.velocity_floor:
            return []
        grown = tail_length(self.params, vs[-1])
        out = []
        for lag in self._lags(every):
            tails = (ls[-1] - ls[-1 - 4 * lag]) / grown
            if tails >= 1.0:
                out.append((lag, tails))
        return out

    def velocity_trend(self) -> tuple[float, float] | None:
        """``(limit, rate)`` of ``V``: the Aitken limit (:func:`geometric_limit`) of the
        shortest window over which ``l`` grew by a tail length and ``V`` decays
        geometrically, however far it still is; None when there is none.  Unconfirmed: a
        trend to be checked against the state it points at
        (:mod:`neurogel.axoplasm.wave_polish`)."""
        for lag, _ in self._grown_lags(every=True):
            out = geometric_limit(self.velocities, lag)
            if out is not None:
                limit, q, _ = out
                return limit, -math.log(q) / (lag * self.interval)
        return None

    def _motile(self) -> Decision | None:
        vs = self.velocities
        for lag, tails in self._grown_lags():
            plateau = self._plateau(lag, tails)
            if plateau is not None:
                return plateau
            out = stable_limit(vs, lag, cautious=True)
            if out is None:
                continue
            limit, q, uncertainty = out
            error = uncertainty
            if (limit > self.velocity_floor and limit > 10.0 * error
                    and error <= 0.5 * self.motile_tol * limit):
                rate = -math.log(q) / (lag * self.interval)
                return Decision(State.MOTILE, limit, rate, error)
        return None

    def _plateau(self, lag: int, tails: float) -> Decision | None:
        """Motile when ``V`` stays within ``motile_tol / 2`` of its mean over the last ``4 lag``
        samples over which ``l`` grew by ``tails >= 3`` tail lengths: a correction decaying
        over one tail length changes by ``e^3 - 1 = 19`` times what remains of it, so what
        remains is below the spread (reported as the error)."""
        if tails < 3.0:
            return None
        window = np.asarray(self.velocities[-1 - 4 * lag:])
        mean = float(np.mean(window))
        error = float(np.max(window) - np.min(window))
        if mean > self.velocity_floor and error <= 0.5 * self.motile_tol * mean:
            return Decision(State.MOTILE, mean, math.nan, error)
        return None
