"""Integrator study: error of t_a*, S_a* against the integrator tolerance 1e-4 → 1e-14.

The detrainment start (t_d*, S_d*, q_d*, φ, ψ) of S_f* = 3 comes from a 30-digit
:class:`series.avalanche.Avalanche`, whose t_a*, S_a* (extrapolation integrator, about
10^-38) are the reference.  Two rows per tolerance:

* ``dop853``: one run of :func:`series.detrainment._solve_float` (SciPy DOP853 in the
  arrest variables) at that tolerance — the raw integrator;
* ``integrate``: :func:`series.detrainment.integrate` with ``rtol`` = that tolerance
  (the library's route: two runs, tolerance clipped to its float range), with its
  own error estimate.

Cost: seconds (best of 3) and right-hand-side evaluations (calls of the generated
arrest_dt_dxi).  Runtime: about 4 s (quick: three tolerances, about 2 s) plus the
30-digit reference (about 3 s).
"""

import warnings

import mpmath
from slump.series import detrainment

from .common import Counted, best_of, reference_avalanche, rel_error, write_csv

SF = "3.0"
REF_DPS = 30
TOLERANCES = tuple(10.0 ** -k for k in range(4, 15))
QUICK = (1e-4, 1e-8, 1e-12)
METHODS = ("dop853", "integrate")

COLUMNS = ("method", "tol", "ta_error", "Sa_error", "ta_estimate", "Sa_estimate", "seconds",
           "rhs_evaluations")


def start_and_reference(dps=REF_DPS):
    """(DetrainmentStart, t_a*, S_a*) of a ``dps``-digit avalanche."""
    av = reference_avalanche(SF, dps)
    traj = av.detrainment[0]
    return traj.start, av.ta.value, av.Sa.value


def _run(method, start, tol):
    """(t_a*, S_a*, estimates or None) of one method at ``tol``.

    SciPy raises a tolerance below 100 eps (2.2e-14) to that value, with a warning
    that is silenced here (the 1e-14 row therefore runs at 2.2e-14).
    """
    if method == "dop853":
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="At least one element of `rtol`")
            traj = detrainment._solve_float(start, tol)
        return traj.ta, traj.Sa, None, None
    _, ta, Sa = detrainment.integrate(start, 15, tol)
    return ta.value, Sa.value, ta.error / abs(ta.value), Sa.error / abs(Sa.value)


def rows(quick=False, reference=None):
    """One row per (method, tolerance)."""
    start, ta_ref, Sa_ref = reference or start_and_reference()
    out = []
    for tol in QUICK if quick else TOLERANCES:
        for method in METHODS:
            with Counted(("arrest_dt_dxi",)) as c:
                ta, Sa, ta_est, Sa_est = _run(method, start, tol)
            seconds = best_of(_run, 3, method, start, tol)
            out.append({"method": method, "tol": tol, "ta_error": rel_error(ta, ta_ref),
                        "Sa_error": rel_error(Sa, Sa_ref),
                        "ta_estimate": None if ta_est is None else float(ta_est),
                        "Sa_estimate": None if Sa_est is None else float(Sa_est),
                        "seconds": seconds, "rhs_evaluations": c.float_samples})
    return out


def write(out_dir, quick=False):
    with mpmath.workdps(15):
        table = rows(quick)
    write_csv(out_dir / "integrator.csv", COLUMNS, table)
    return table
