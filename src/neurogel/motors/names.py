"""Names of the motor model's choices (phase-plane axes, threshold routes), in a module light
enough for the command line to list them without loading the solvers.  Its time integrators
are the axoplasm's (:data:`neurogel.axoplasm.names.METHODS`): both run on one engine."""

from __future__ import annotations

__all__ = ["AXES", "ROUTES"]

#: Groups that can span a phase plane (:func:`neurogel.motors.phase.phase_diagram`).
AXES = ("w", "a", "eps", "Q", "Qc", "Qmu", "D", "tau_c")
#: Routes to the stalling threshold of the phase diagram.
ROUTES = ("metamodel", "waves")
