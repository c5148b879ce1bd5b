"""The three-field model with motor dynamics (Eq. Model_final with Eq. mot_bal).

Parameters (:mod:`.parameters`), the time-dependent problem (:mod:`.problem`), its
finite-volume discretisation (:mod:`.discretisation`) and time integrator (:mod:`.stepper`,
:mod:`.simulate`; names of the choices in :mod:`.names`), static states (:mod:`.steady`,
and those of the scheme in :mod:`.discrete_steady`), travelling waves (:mod:`.waves`), the
linear stability of the homogeneous cortex (:mod:`.stability`) and the phase diagram
(:mod:`.phase`).
"""

from .._lazy import lazy_namespace

__all__ = ["MotorParameters", "motor_groups", "MotorProblem", "MotorResult", "simulate",
           "METHODS", "static_state", "travelling_wave", "threshold"]
__getattr__, __dir__ = lazy_namespace(__name__, attributes={
    "MotorParameters": "parameters", "motor_groups": "parameters", "MotorProblem": "problem",
    "MotorResult": "result", "simulate": "simulate", "METHODS": "names",
    "static_state": "steady", "travelling_wave": "waves", "threshold": "stability",
})
