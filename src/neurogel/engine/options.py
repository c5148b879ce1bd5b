"""The stepper's settings, shared by every model's options (one owner of their names,
defaults and checks).

A model's options extend :class:`StepOptions` with its own decisions (the axoplasm's
:class:`neurogel.axoplasm.problem.SolverOptions`) or validate their copy of these fields with
:func:`check_step_options` (the motor model's :class:`neurogel.motors.problem.MotorProblem`,
whose defaults differ).  Light on purpose: the command line lists the methods without
loading numpy.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..parameters import ParameterError, check_finite

__all__ = ["METHODS", "StepOptions", "check_step_options"]

#: Time integrators: the ESDIRK tableaus of :mod:`neurogel.engine.tableaus`.
METHODS = ("esdirk3", "trbdf2")


def check_step_options(*, rtol: float, atol: float, regrid_factor: float, max_steps: int,
                       h0: float | None, fixed_step: float | None, method: str) -> None:
    """Raise :class:`~neurogel.parameters.ParameterError` naming the first invalid setting.

    Parameters
    ----------
    rtol, atol : float
        Tolerances of the local error estimate, in (0, 0.1).
    regrid_factor : float
        Length ratio that triggers a new mesh, > 1 (``inf``: never).
    max_steps : int
        Limit on accepted plus rejected steps, >= 1.
    h0, fixed_step : float or None
        First step and constant step, positive or ``None``.
    method : str
        One of :data:`METHODS`.
    """
    for name, value in (("rtol", rtol), ("atol", atol)):
        value = check_finite(name, value)
        if not 0.0 < value < 0.1:
            raise ParameterError(
                f"option {name!r} given an invalid value: {value!r}; allowed range is (0, 0.1)")
    if not regrid_factor > 1.0:
        raise ParameterError(
            f"option 'regrid_factor' given an invalid value: {regrid_factor!r}; "
            "allowed range is (1, inf]")
    for name, value in (("h0", h0), ("fixed_step", fixed_step)):
        if value is not None and not check_finite(name, value) > 0.0:
            raise ParameterError(f"option {name!r} must be positive or None, got {value!r}")
    if method not in METHODS:
        raise ParameterError(f"option 'method' must be one of {', '.join(METHODS)}, got "
                             f"{method!r}")
    if isinstance(max_steps, bool) or int(max_steps) < 1:
        raise ParameterError(f"option 'max_steps' must be >= 1, got {max_steps!r}")


@dataclass(frozen=True)
class StepOptions:
    """Numerical settings of the engine's steppers.

    Parameters
    ----------
    rtol, atol : float
        Tolerances of the local error estimate (the model's error weights scale them).
    regrid_factor : float
        A new mesh is built when ``l`` has changed by this factor (``inf``: never).
    uniform : bool
        A uniform mesh instead of the model's graded one (no regrids).
    max_steps : int
        Limit on accepted plus rejected steps (status ``MAX_ITERATIONS`` beyond it).
    h0 : float or None
        First step; ``None`` picks :func:`neurogel.axoplasm.timestep.first_step`.
    fixed_step : float or None
        Steps of exactly this size without error control (for measuring the order in
        time); ``None`` (default) for adaptive steps.
    method : str
        The ESDIRK pair (:mod:`neurogel.engine.tableaus`): ``"esdirk3"`` (third order,
        three implicit stages) or ``"trbdf2"`` (second order, two).
    compiled : bool
        Run the compiled stepper (:mod:`neurogel.engine.compiled`) when the model supplies
        compiled kernels; ``False`` uses the Python reference stepper, which gives the same
        steps to round-off.
    """

    rtol: float = 1e-6
    atol: float = 1e-8
    regrid_factor: float = 1.1
    uniform: bool = False
    max_steps: int = 200_000
    h0: float | None = None
    fixed_step: float | None = None
    method: str = "esdirk3"
    compiled: bool = True

    def __post_init__(self) -> None:
        check_step_options(rtol=self.rtol, atol=self.atol, regrid_factor=self.regrid_factor,
                           max_steps=self.max_steps, h0=self.h0, fixed_step=self.fixed_step,
                           method=self.method)
