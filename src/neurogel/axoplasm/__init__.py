"""The axoplasm free-boundary problem of Sec. II: time-dependent solver and its parts.

The exported names load their submodule on first use (the compiled stepper costs numba).
"""

from .._lazy import lazy_namespace

__all__ = [
    "AxoplasmProblem", "SolverOptions", "TipCoupling", "SimulationResult", "ProgressInfo",
    "simulate", "classify_by_simulation", "write_dataset",
    "Mesh", "graded_mesh", "uniform_mesh", "remap",
    "solve_static", "static_branch", "stalling_threshold", "solve_travelling_wave",
    "velocity_force", "classify_steady", "StaticSolution", "ThresholdResult", "WaveSolution",
    "SteadyClassification",
]

_OWNERS = {
    "Mesh": "grid",
    "graded_mesh": "grid",
    "remap": "grid",
    "uniform_mesh": "grid",
    "SimulationResult": "output",
    "write_dataset": "output",
    "AxoplasmProblem": "problem",
    "SolverOptions": "problem",
    "TipCoupling": "problem",
    "StaticSolution": "steady",
    "SteadyClassification": "steady",
    "ThresholdResult": "steady",
    "WaveSolution": "steady",
    "classify_steady": "steady",
    "solve_static": "steady",
    "solve_travelling_wave": "steady",
    "stalling_threshold": "steady",
    "static_branch": "steady",
    "velocity_force": "steady",
    "ProgressInfo": "timestep",
    "classify_by_simulation": "timestep",
    "simulate": "timestep",
}
__getattr__, __dir__ = lazy_namespace(__name__, attributes=_OWNERS)
