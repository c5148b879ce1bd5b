"""The axoplasm free-boundary problem of Sec. II: time-dependent solver and its parts."""

from .grid import Mesh, graded_mesh, remap, uniform_mesh
from .output import SimulationResult, write_dataset
from .problem import AxoplasmProblem, SolverOptions, TipCoupling
from .timestep import ProgressInfo, classify_by_simulation, simulate

__all__ = [
    "AxoplasmProblem", "SolverOptions", "TipCoupling", "SimulationResult", "ProgressInfo",
    "simulate", "classify_by_simulation", "write_dataset",
    "Mesh", "graded_mesh", "uniform_mesh", "remap",
]
