"""Precision study: achieved error against cost as the working precision goes 15 → 1000 digits.

For S_f* = 3: the roots λ_1..λ_8 (:func:`eigen.find_roots`), the coefficients C_1..C_8
(roots plus :func:`eigen.projection.project`), S_c (:func:`eigen.critical.find_critical`),
t_d* and the arrest values t_a*, S_a* (:class:`series.model.avalanche.Avalanche`).  Each run at D
digits is compared with an independent run at ``reference_dps(D)`` digits (never with
its own error estimate, which is reported alongside).  Cost: the smallest wall-clock
seconds of :data:`REPEAT` runs, mpmath calls of E and dE/dλ (counted by patching
:mod:`symbolic.generated`; for S_c the critical point's own counter of E-derivative
evaluations), and the seconds expressed in units of one E evaluation at D digits.

The growth exponent of cost with digits is the least-squares slope of log(seconds)
against log(D) over 100 ≤ D ≤ 1000 (:func:`exponents`); for t_a* (the whole avalanche)
over 30 ≤ D ≤ 300 (:data:`ARREST_FIT`).

Digits: λ, C, S_c at 15, 20, 30, 50, 100, 200, 300, 500, 1000; t_d* up to 300; t_a*,
S_a* (one Avalanche computing every stage, Taylor integration to arrest) at 15, 20, 30,
50, 100, 200, 300, 500, 1000, their references at D + :data:`ARREST_EXTRA` digits (the
achieved errors are about 10^-(D+3): twenty more digits resolve them, and a reference at
D + D/4 would cost more than the whole study at 1000 digits).  ``quick``: 15, 30, 60
(t_d*, t_a*, S_a*: 15, 30).  Runtime: dominated by the 1000- and 1020-digit avalanches
(the onset stage t_d* takes most of it at 1000 digits; about 25 min in all on one core;
quick: about 10 s).
"""

from slump.eigen import critical, find_roots
from slump.eigen.projection import project
from slump.series.model.avalanche import Avalanche

from .common import (
    context,
    fit_exponent,
    max_rel_error,
    measure,
    reference_avalanche,
    seconds_per_E,
    write_csv,
)

SF = "3.0"
N_ROOTS = 8
REPEAT = 2
DIGITS = {"lambda": (15, 20, 30, 50, 100, 200, 300, 500, 1000),
          "td": (15, 20, 30, 50, 100, 200, 300),
          "ta": (15, 20, 30, 50, 100, 200, 300, 500, 1000)}
QUICK = {"lambda": (15, 30, 60), "td": (15, 30), "ta": (15, 30)}
#: range of digits of the fitted growth exponent.
FIT_RANGE = (100, 1000)
#: range of digits of the fitted growth exponent of the t_a* cost (one avalanche).
ARREST_FIT = (30, 300)
#: extra digits of the reference avalanche of t_a*, S_a*.
ARREST_EXTRA = 20

COLUMNS = ("quantity", "dps", "reference_dps", "error", "estimate", "seconds",
           "evaluations", "derivative_evaluations", "float_samples", "seconds_per_E",
           "cost_in_E")


def reference_dps(dps, compute=None):
    """Digits of the independent reference run for a run at ``dps`` digits."""
    if compute is _arrest:
        return dps + ARREST_EXTRA
    return dps + max(15, dps // 4)


def _roots(dps):
    return find_roots(SF, N_ROOTS, dps=dps)


def _modes(dps):
    return project(find_roots(SF, N_ROOTS, dps=dps))


def _critical(dps):
    critical.find_critical.cache_clear()
    return critical.find_critical(dps)


def _onset(dps):
    av = Avalanche(SF, dps=dps)
    av.td  # noqa: B018 (runs the bypass stage)
    return av


def _arrest(dps):
    av = Avalanche(SF, dps=dps)
    av.Sa  # noqa: B018 (runs every stage)
    return av


def _reference(compute, dps):
    if compute is _arrest:
        return reference_avalanche(SF, dps)
    return compute(dps)


def _relative_estimate(pairs):
    """Largest |error|/|value| of (value, absolute error) pairs."""
    ctx = context(30)
    return max(ctx.mpmathify(e) / abs(ctx.mpmathify(v)) for v, e in pairs)


#: quantity -> (computation at D digits, values, (value, error) pairs, E counter).
STUDIES = {
    "lambda": (_roots, lambda rs: rs.values(), lambda rs: [(r.value, r.error) for r in rs.roots],
               None),
    "C": (_modes, lambda m: list(m.C), lambda m: list(zip(m.C, m.C_error)), None),
    "Sc": (_critical, lambda cp: [cp.sf_crit], lambda cp: [(cp.sf_crit, cp.sf_error)],
           lambda cp: cp.evaluations),
    "td": (_onset, lambda av: [av.td.value], lambda av: [(av.td.value, av.td.error)], None),
    "ta": (_arrest, lambda av: [av.ta.value], lambda av: [(av.ta.value, av.ta.error)], None),
    "Sa": (_arrest, lambda av: [av.Sa.value], lambda av: [(av.Sa.value, av.Sa.error)], None),
}


def _digits(quantity, quick):
    table = QUICK if quick else DIGITS
    key = {"C": "lambda", "Sc": "lambda", "Sa": "ta"}.get(quantity, quantity)
    return table[key]


def _timed(compute, dps, repeat):
    runs = [measure(compute, dps) for _ in range(repeat)]
    return min(runs, key=lambda m: m.seconds)


def rows(quick=False):
    """One row per (quantity, D); the t_a*/S_a* runs are shared."""
    out, cache = [], {}
    unit = {}
    for quantity, (compute, values, pairs, counter) in STUDIES.items():
        for dps in _digits(quantity, quick):
            key = (compute, dps)
            ref_dps = reference_dps(dps, compute)
            if key not in cache:
                repeat = REPEAT if compute in (_roots, _modes, _critical) else 1
                cache[key] = (_timed(compute, dps, repeat), _reference(compute, ref_dps))
            run, ref = cache[key]
            if dps not in unit:
                unit[dps] = seconds_per_E(dps)
            evaluations = counter(run.value) if counter else run.evaluations
            out.append({"quantity": quantity, "dps": dps, "reference_dps": ref_dps,
                        "error": max_rel_error(values(run.value), values(ref), ref_dps + 10),
                        "estimate": _relative_estimate(pairs(run.value)),
                        "seconds": run.seconds, "evaluations": evaluations,
                        "derivative_evaluations": run.derivative_evaluations,
                        "float_samples": run.float_samples, "seconds_per_E": unit[dps],
                        "cost_in_E": run.seconds / unit[dps]})
    return out


def exponents(table, fit_range=FIT_RANGE):
    """{quantity: (fitted exponent of seconds vs digits, lowest D, highest D)} over the rows
    with D in ``fit_range`` (quantities with at least two such rows)."""
    out = {}
    for quantity in STUDIES:
        pts = [(float(r["dps"]), float(r["seconds"])) for r in table
               if r["quantity"] == quantity and fit_range[0] <= float(r["dps"]) <= fit_range[1]]
        if len(pts) >= 2:
            digits = [d for d, _ in pts]
            out[quantity] = (fit_exponent(*zip(*pts)), int(min(digits)), int(max(digits)))
    return out


def write(out_dir, quick=False):
    """Run the study and write ``precision.csv``; return the rows."""
    table = rows(quick)
    write_csv(out_dir / "precision.csv", COLUMNS, table)
    return table
