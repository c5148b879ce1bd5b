"""The axoplasm free-boundary problem of Sec. II: time-dependent solver and its parts."""

from .grid import Mesh, graded_mesh, remap, uniform_mesh
from .output import SimulationResult, write_dataset
from .problem import AxoplasmProblem, SolverOptions, TipCoupling
from .steady import (
    StaticSolution,
    SteadyClassification,
    ThresholdResult,
    WaveSolution,
    classify_steady,
    solve_static,
    solve_travelling_wave,
    stalling_threshold,
    static_branch,
    velocity_force,
)
from .timestep import ProgressInfo, classify_by_simulation, simulate

__all__ = [
    "AxoplasmProblem", "SolverOptions", "TipCoupling", "SimulationResult", "ProgressInfo",
    "simulate", "classify_by_simulation", "write_dataset",
    "Mesh", "graded_mesh", "uniform_mesh", "remap",
    "solve_static", "static_branch", "stalling_threshold", "solve_travelling_wave",
    "velocity_force", "classify_steady", "StaticSolution", "ThresholdResult", "WaveSolution",
    "SteadyClassification",
]
