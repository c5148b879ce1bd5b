"""The three-field model with motor dynamics (Eq. Model_final with Eq. mot_bal).

Parameters (:mod:`.parameters`), the time-dependent problem (:mod:`.problem`), the model on
the axoplasm's engine (:mod:`.discretization`: the axoplasm plus a motor field per cell) and
its time-dependent solution by that engine (:mod:`.simulate`), static states (:mod:`.steady`,
and those of the scheme in :mod:`.discrete_steady`), travelling waves (:mod:`.waves`), the
linear stability of the homogeneous cortex (:mod:`.stability`) and the phase diagram
(:mod:`.phase`).
"""

from .._lazy import lazy_namespace

__all__ = ["MotorParameters", "motor_groups", "MotorProblem", "MotorResult", "simulate",
           "METHODS", "static_state", "travelling_wave", "threshold"]
__getattr__, __dir__ = lazy_namespace(__name__, attributes={
    "MotorParameters": "parameters", "motor_groups": "parameters", "MotorProblem": "problem",
    "MotorResult": "result", "simulate": "simulate", "METHODS": "simulate",
    "static_state": "steady", "travelling_wave": "waves", "threshold": "stability",
})
