"""Deciding a motile state by polishing the run's state to the travelling wave of its scheme.

A motile run approaches a travelling wave: in the frame of the tip its profile settles while
``l`` grows, and ``V`` converges at a rate set by the far field (the density tail,
:func:`~neurogel.axoplasm.events.tail_length`), so that waiting until the extrapolation of
``V(t)`` is certain to ``motile_tol`` takes many tail-growth times.  The wave itself is a zero
of the same finite-volume scheme written in the tip frame
(:class:`~neurogel.axoplasm.discretization.Discretization` with ``tip_frame``: the mesh
translates with the tip instead of stretching, the material leaves through the base face,
``l`` is fixed), and :class:`WavePolisher`

1. carries the run's state onto a mesh graded for a domain of ``WAVE_WIDTHS`` slowest
   far-field decay lengths behind the tip at the run's trend of ``V`` (:func:`wave_domain`;
   the run's profile, tip-aligned, continued by its base values where the run is shorter),
2. solves for the wave by the pseudo-transient Newton steps of the static polish
   (:func:`neurogel.axoplasm.polish.steady_newton`) on ``N`` cells, again on the domain for
   the wave's own velocity when that differs (:func:`~neurogel.axoplasm.waves.domain_settled`),
   once per run: later attempts check against the same wave,
3. accepts it only when the run is heading there: the Aitken limit of the run's ``V``
   samples over a window in which ``l`` grew by a tail length
   (:meth:`~neurogel.axoplasm.events.StateMonitor.velocity_trend`) must close all but
   ``AGREEMENT`` of the gap between the run's ``V`` and the wave's, give or take the wave's
   mesh error (the run's own scheme, on its stretching mesh, converges to the same wave at
   the same order but not to the same digits).  A trend from an earlier transient, or
   towards another state, does not point at the wave.

The decided velocity is the wave of the ``N``-cell scheme.  Its error is the Richardson
estimate from the waves on ``N/2``, ``N`` and ``2N`` cells, with a margin
(:func:`mesh_error`): the scheme
is of second order, but on the graded meshes the errors fall by only 1.6 - 3.9 per doubling
of the cells (``N = 200`` to 800 over the long domains of small ``eps``, 50 to 800 at
``eps = 1``), so the ratio is measured, not assumed.

A refused polish changes nothing: the run goes on, and the extrapolation of
:mod:`neurogel.axoplasm.events` (or a later polish) decides.  The polish covers the axoplasm
under a tip load that does not depend on ``l``: fixed, or an affine coupling in ``Q`` and
``V`` (the growth cone's), whose wave is then the coupled one.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..engine.protocol import BorderedBandModel
from ..parameters import Dimensionless
from .collocation import far_field_decay_rate
from .discretization import Discretization
from .grid import Mesh
from .polish import H_GROWTH, SteadyNewton, steady_newton
from .waves import domain_settled

__all__ = ["WavePolish", "WavePolisher", "wave_domain", "tip_frame_state", "mesh_error",
           "WAVE_WIDTHS", "AGREEMENT", "RATIO_MIN", "SAFETY"]

Array = NDArray[np.float64]

#: domain of the wave in slowest far-field decay lengths: the base reflects each far-field
#: mode into one decaying towards the tip at least as fast, so the truncation changes ``V``
#: by ~ exp(-2 WAVE_WIDTHS)
WAVE_WIDTHS = 10.0
#: largest part of the gap between the run's ``V`` and the wave's that its trend may miss
AGREEMENT = 0.1
#: smallest ratio of successive changes :func:`mesh_error` takes (an error at most 5 times
#: the last change)
RATIO_MIN = 1.25
#: factor on the Richardson estimate of :func:`mesh_error`: with the measured ratio the
#: estimate is nearly exact (the errors of 62 polished runs across eps = 1e-3 - 10, a, w and
#: loads were 0.29 - 1.00 of it, most 0.99 - 1.00), so without a margin it is no bound
SAFETY = 1.25


@dataclass(frozen=True)
class WavePolish:
    """Outcome of :meth:`WavePolisher.polish`: ``accepted`` with the wave's ``velocity`` on ``N``
    cells and its estimated spatial ``error`` (``nan`` if another wave failed), or why
    not (``reason``)."""

    accepted: bool
    velocity: float
    error: float
    reason: str


def wave_domain(p: Dimensionless, velocity: float) -> float:
    """Length of the wave's domain at ``velocity``: ``WAVE_WIDTHS`` slowest decay lengths
    ``1/k`` of the linearised far field
    (:func:`~neurogel.axoplasm.collocation.far_field_decay_rate`: the density tail, or the
    cortex flow's ``sqrt(w/a)`` where that is longer)."""
    return WAVE_WIDTHS / far_field_decay_rate(p, max(velocity, 0.0))


def tip_frame_state(disc: Discretization, z: Array, mesh: Mesh, length: float
                    ) -> tuple[Discretization, Array]:
    """The run's state ``z`` carried, aligned at the tip, onto ``mesh`` for a domain of
    ``length``, as the first iterate of the tip-frame scheme: density and velocity
    interpolated in ``x - l``, continued by the run's base values (``rho_1``, ``v = 0``)
    behind its base; ``V`` and ``Q`` kept."""
    fields = disc.fields(z)
    l_run = float(fields["length"])
    rho = np.asarray(fields["rho"])
    wave = Discretization(disc.p, mesh, disc.coupling, tip_frame=True)
    xi_cells = length * (mesh.centers - 1.0)
    xi_faces = length * (mesh.faces[1:] - 1.0)
    rho_w = np.interp(xi_cells, np.asarray(fields["x_cell"]) - l_run, rho, left=rho[0])
    v_w = np.interp(xi_faces, np.asarray(fields["x_face"]) - l_run, np.asarray(fields["v"]),
                    left=0.0)
    return wave, wave.pack(length * rho_w, v_w, length, float(z[disc.iV]), 0.0,
                           float(z[disc.iQ]))


class WavePolisher:
    """The wave polish of one run: the wave is solved for once, at the first attempt, and
    kept; each attempt checks the run's trend against it (module docstring).

    Parameters
    ----------
    stepper_for : callable
        ``stepper_for(model)``: the run's stepper for another model.
    mesh_for : callable
        ``mesh_for(n, length)``: the run's mesh of ``n`` cells for a length.
    rtol, atol : float
        The run's tolerances (the error weights of the Newton steps).
    """

    def __init__(self, stepper_for: Callable[[BorderedBandModel], SteadyNewton],
                 mesh_for: Callable[[int, float], Mesh], rtol: float, atol: float) -> None:
        self.stepper_for, self.mesh_for = stepper_for, mesh_for
        self.rtol, self.atol = rtol, atol
        self.wave: tuple[float, float] | None = None   # velocity and mesh error

    def _solve(self, wave: Discretization, z0: Array, H: float) -> Array | None:
        found = steady_newton(self.stepper_for(wave), wave, z0, H,
                              wave.error_weights(z0, self.rtol, self.atol))
        return None if found is None else found[0]

    def polish(self, disc: Discretization, z: Array, trend: tuple[float, float],
               h: float) -> WavePolish:
        """Polish the run's state ``z`` (current step ``h``) to the travelling wave it
        approaches; ``trend`` is the run's ``(limit, rate)`` of ``V``."""
        if self.wave is None:
            H = H_GROWTH * max(h, 1e-300)
            found = self._wave(disc, z, wave_domain(disc.p, trend[0]), H)
            if found is not None and not domain_settled(
                    disc.p, float(found[1][found[0].il]), float(found[1][found[0].iV]),
                    WAVE_WIDTHS):
                # the tail at the wave's own velocity is longer: again, from that wave
                wave, z_wave = found
                found = self._wave(wave, z_wave,
                                   wave_domain(disc.p, float(z_wave[wave.iV])), H)
            if found is None:
                return WavePolish(False, math.nan, math.nan,
                                  "the wave's Newton did not converge")
            wave, z_wave = found
            self.wave = (float(z_wave[wave.iV]), self._mesh_error(wave, z_wave, H))
        V_wave, error = self.wave
        gap = abs(V_wave - float(z[disc.iV]))
        miss = abs(trend[0] - V_wave)
        if not miss <= AGREEMENT * gap + (error if math.isfinite(error) else 0.0):
            return WavePolish(False, V_wave, math.nan, f"the run's trend misses the wave by "
                              f"{miss:.3g} of a gap {gap:.3g} (mesh error {error:.3g})")
        return WavePolish(True, V_wave, error, "")

    def _wave(self, disc: Discretization, z: Array, length: float, H: float
              ) -> tuple[Discretization, Array] | None:
        """The wave on ``N`` cells over ``length``, started from the state ``z`` of
        ``disc`` (the run's, or a wave's)."""
        wave, z0 = tip_frame_state(disc, z, self.mesh_for(disc.N, length), length)
        z_wave = self._solve(wave, z0, H)
        return None if z_wave is None else (wave, z_wave)

    def _mesh_error(self, wave: Discretization, z_wave: Array, H: float) -> float:
        """:func:`mesh_error` of the wave ``z_wave``, from the waves on half and twice its
        cells (each started from it)."""
        others = []
        for n in (max(wave.N // 2, 2), 2 * wave.N):
            other, z0 = wave.remapped(z_wave, self.mesh_for(n, float(z_wave[wave.il])))
            z_other = self._solve(other, z0, H)
            others.append(math.nan if z_other is None else float(z_other[other.iV]))
        return mesh_error(others[0], float(z_wave[wave.iV]), others[1])


def mesh_error(coarse: float, value: float, fine: float) -> float:
    """Error of ``value`` (``N`` cells) from the values on ``N/2`` (``coarse``) and ``2N``
    (``fine``) cells: ``SAFETY d r / (r - 1)``, with ``d = |value - fine|`` and the measured
    ratio ``r`` of the changes ``coarse - value`` and ``value - fine``, taken within
    ``[RATIO_MIN, 4]`` (4: the scheme's second order); the errors of the finer meshes fall
    at least as fast as that ratio says.  ``nan`` when a value is missing.

    Examples
    --------
    >>> round(mesh_error(1.0 + 4e-4, 1.0 + 1e-4, 1.0 + 0.25e-4), 12)   # second order
    0.000125
    """
    change = value - fine
    ratio = (coarse - value) / change if change != 0.0 else 4.0
    r = min(max(ratio, RATIO_MIN), 4.0) if math.isfinite(ratio) else math.nan
    return SAFETY * abs(change) * r / (r - 1.0)
