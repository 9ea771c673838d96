"""Direct numerical solution of the avalanche problem (2.33)–(2.37), independent of paper §3.

Used to verify the semi-analytic solution (entrainment and bypass exactly, detrainment as the
error of the closure (3.31)) and to publish reference data for other solvers.
"""

from .compare import against_semianalytic, compare_table
from .reference import compute_reference
from .richardson import observed_order, order_of, richardson
from .solver import Controls, Resolution, Trajectory, solve
from .summary import Milestones, ladder, milestones, solve_levels

__all__ = [
    "Controls", "Milestones", "Resolution", "Trajectory", "against_semianalytic",
    "compare_table", "compute_reference", "ladder", "milestones", "observed_order", "order_of",
    "richardson", "solve", "solve_levels",
]
