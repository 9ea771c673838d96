"""Integrator study: the arrest stage alone, error and cost against the accuracy asked for.

The detrainment start (t_d*, S_d*, h_e*, ū_d* = q_d*/h_e*, φ, ψ) of S_f* = 3 comes from a
:data:`START_DPS`-digit :class:`series.model.avalanche.Avalanche`, taken as exact (zero input
errors: the study measures the integrator, not its inputs).  The reference t_a*, S_a* is
:func:`series.model.detrainment.arrest.integrate` from that start at :data:`REF_DPS` digits
(Newton's
iteration; its numerical errors are about 1e-95).  Rows (column ``method``):

* ``dop853``: SciPy's DOP853 on the same arrest system in float64 (the generated
  closed forms d/dξ of t*, S*, w; rtol = tol, atol = tol·1e-2 per component), to
  s = ln(10)·18/min(1, rate), with the local tail of t* — the straightforward way;
* ``taylor-float64``: ``integrate`` on the float64 backend (Taylor recurrences in
  float64) asked for rtol = tol;
* ``taylor-recurrences`` / ``taylor-newton``: the mpmath backend asked for dps digits
  (tol = 10^-dps), the coefficients from the generated recurrences below
  NEWTON_DPS digits and from Newton's iteration on power series above.

``ta_estimate``, ``Sa_estimate``: the run's own relative error estimates (empty for
DOP853, which has none).  Cost: seconds (best of :data:`REPEAT` for runs under a
second), right-hand-side evaluations (DOP853: calls; Taylor: passes through the
recurrence graph, (order + 1) per step; Newton: the same count for its series), steps
and the Taylor order.  Runtime: about 1 min (quick: about 2 s).
"""

import math
import time
import warnings

import numpy as np
from scipy.integrate import solve_ivp
from slump.eigen.accuracy import Accuracy
from slump.eigen.estimate import Estimate
from slump.eigen.float64 import FLOAT64
from slump.series.model.detrainment import arrest as detrainment
from slump.symbolic import generated as gen

from .common import best_of, context, reference_avalanche, rel_error, write_csv

SF = "3.0"
START_DPS = 40
REF_DPS = 100
REPEAT = 3
FLOAT_TOLERANCES = tuple(10.0 ** -k for k in range(4, 13))
DIGITS = (15, 20, 30, 50, 60, 80, 100)
QUICK_FLOAT, QUICK_DIGITS = (1e-4, 1e-8, 1e-12), (15, 30)

COLUMNS = ("method", "tol", "ta_error", "Sa_error", "ta_estimate", "Sa_estimate", "seconds",
           "rhs_evaluations", "steps", "order")


def start(dps=START_DPS):
    """The (unscaled) detrainment start of a ``dps``-digit avalanche, inputs taken as exact."""
    av = reference_avalanche(SF, dps)
    with av.ctx.workdps(dps + 10):
        ubd = av.qd.value / av.he.value
        values = (av.td.value, av.Sd.value, av.he.value, ubd, av.phi.value, av.psi.value)
    return detrainment.DetrainmentStart(*(Estimate(v, 0) for v in values))


def dop853(st, tol):
    """(t_a*, S_a*, rhs calls, steps) by SciPy's DOP853 in the arrest variables."""
    phi, psi = float(st.phi.value), float(st.psi.value)
    k = abs(float(st.Sd.value))
    u0 = float(st.ubd.value) / k
    y0 = [0.0, float(st.Sd.value) / k, float(st.he.value) ** 1.5 / u0]
    calls = [0]

    def rhs(s, y):
        calls[0] += 1
        t, S, w = y
        ub = u0 * math.exp(-s)
        return [-gen.arrest_dt_dxi(FLOAT64, S, w, ub, phi, psi),
                -gen.arrest_dS_dxi(FLOAT64, S, w, ub, phi, psi),
                -gen.arrest_dw_dxi(FLOAT64, S, w, phi, psi)]

    length = math.log(10) * 18 / min(1.0, float(gen.arrest_rate(FLOAT64, phi)))
    atol = [tol * 1e-2 * max(abs(v), 1e-3) for v in y0]
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="At least one element of `rtol`")
        sol = solve_ivp(rhs, (0.0, length), y0, method="DOP853", rtol=tol, atol=atol)
    t, S, w = sol.y[:, -1]
    ub = u0 * math.exp(-length)
    tail = ub / -gen.arrest_dub_dt(FLOAT64, S, w, phi, psi)
    ctx = context(30)
    return (ctx.mpmathify(st.td.value) + (t + tail), ctx.mpf(S) * k, calls[0],
            int(np.size(sol.t)) - 1)


def _taylor(st, accuracy):
    return detrainment.integrate(st, accuracy, FLOAT64 if accuracy.backend == "float64"
                                 else None)


def _timed(fn, *args):
    t0 = time.perf_counter()
    value = fn(*args)
    seconds = time.perf_counter() - t0
    if seconds < 1:
        seconds = min(seconds, best_of(fn, REPEAT - 1, *args))
    return value, seconds


def _row(method, tol, ta, Sa, ref, estimates, seconds, rhs, steps, order):
    return {"method": method, "tol": tol, "ta_error": rel_error(ta, ref.ta.value),
            "Sa_error": rel_error(Sa, ref.Sa.value),
            "ta_estimate": estimates and estimates[0], "Sa_estimate": estimates and estimates[1],
            "seconds": seconds, "rhs_evaluations": rhs, "steps": steps, "order": order}


def rows(quick=False):
    """One row per (method, accuracy)."""
    st = start()
    ref = _taylor(st, Accuracy.of(dps=REF_DPS))
    out = []
    for tol in QUICK_FLOAT if quick else FLOAT_TOLERANCES:
        (ta, Sa, calls, steps), seconds = _timed(dop853, st, tol)
        out.append(_row("dop853", tol, ta, Sa, ref, None, seconds, calls, steps, None))
        arrest, seconds = _timed(_taylor, st, Accuracy.of(rtol=tol, backend="float64"))
        out.append(_row("taylor-float64", tol, arrest.ta.value, arrest.Sa.value, ref,
                        (arrest.ta.relative, arrest.Sa.relative), seconds,
                        arrest.rhs_evaluations, arrest.steps, arrest.order))
    for dps in QUICK_DIGITS if quick else DIGITS:
        arrest, seconds = _timed(_taylor, st, Accuracy.of(dps=dps))
        method = f"taylor-{arrest.expansion}"
        out.append(_row(method, 10.0 ** -dps, arrest.ta.value, arrest.Sa.value, ref,
                        (arrest.ta.relative, arrest.Sa.relative), seconds,
                        arrest.rhs_evaluations, arrest.steps, arrest.order))
    return out


def write(out_dir, quick=False):
    table = rows(quick)
    write_csv(out_dir / "integrator.csv", COLUMNS, table)
    return table
