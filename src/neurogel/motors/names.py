"""Names of the motor model's choices (integrators, phase-plane axes, threshold routes), in a
module light enough for the command line to list them without loading the solvers."""

from __future__ import annotations

__all__ = ["METHODS", "AXES", "ROUTES"]

#: Time integrators of :func:`neurogel.motors.simulate.simulate`.
METHODS = ("sdirk2", "bdf")
#: Groups that can span a phase plane (:func:`neurogel.motors.phase.phase_diagram`).
AXES = ("w", "a", "eps", "Q", "Qc", "Qmu", "D", "tau_c")
#: Routes to the stalling threshold of the phase diagram.
ROUTES = ("metamodel", "waves")
