"""The three-field model with motor dynamics (Eq. Model_final with Eq. mot_bal).

Parameters (:mod:`.parameters`), the time-dependent problem (:mod:`.problem`), the model on
the axoplasm's engine (:mod:`.discretization`: the axoplasm plus a motor field per cell) and
its time-dependent solution by that engine (:mod:`.simulate`), static states (:mod:`.steady`,
and those of the scheme in :mod:`.discrete_steady`), travelling waves (:mod:`.waves`), the
linear stability of the homogeneous cortex (:mod:`.stability`) and the phase diagram
(:mod:`.phase`).
"""

from .parameters import MotorParameters, motor_groups
from .problem import MotorProblem
from .result import MotorResult
from .simulate import METHODS, simulate
from .stability import threshold
from .steady import static_state
from .waves import travelling_wave

__all__ = ["MotorParameters", "motor_groups", "MotorProblem", "MotorResult", "simulate",
           "METHODS", "static_state", "travelling_wave", "threshold"]
