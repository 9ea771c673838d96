"""Direct numerical solution of the avalanche problem (2.33)–(2.37), independent of paper §3.

Two solvers: the spectral one (Chebyshev collocation in η^{3/2}, Radau IIA from t_e*;
``spectral_*``, error bars from three runs, doubles or MPFR digits) and the BDF2 one from rest
(``solver``, Richardson bars over a ladder), the independent check.  Used to verify the
semi-analytic solution (entrainment and bypass exactly, detrainment as the error of the
closure (3.31)), to publish reference data for other solvers, and to measure another solver's
order of accuracy from its files at several resolutions (``verification``).
"""

from .compare import against_semianalytic, compare_table
from .reference import compute_reference
from .richardson import observed_order, order_of, richardson
from .solver import Controls, Resolution, Trajectory, solve
from .spectral_ladder import SpectralLadder, ladder_of, solve_ladder, spectral_milestones
from .spectral_run import SpectralControls, SpectralResolution, SpectralRun, solve_spectral
from .summary import Milestones, ladder, milestones, solve_levels
from .verification import Study, study

__all__ = [
    "Controls", "Milestones", "Resolution", "SpectralControls", "SpectralLadder",
    "SpectralResolution", "SpectralRun", "Study", "Trajectory", "against_semianalytic",
    "compare_table", "compute_reference", "ladder", "ladder_of", "milestones",
    "observed_order", "order_of", "richardson", "solve", "solve_ladder", "solve_levels",
    "solve_spectral", "spectral_milestones", "study",
]
