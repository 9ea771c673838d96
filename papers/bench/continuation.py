"""Continuation against a cold start at every point, and S_c across precisions.

The measurements behind docs/method.md, "Critical damping, continuation and certified
tables"; not part of ``slump bench`` (run it on its own).  Writes
``DIR/bench_continuation.csv`` with one row per measurement:

* ``sweep``: a grid of M points on S_f* ∈ [1.2, 2.0] (through S_c ≈ 1.4976),
  N ∈ {3, 8} roots, dps D ∈ {30, 100, 1000}, side by side in the same run:
  the continuation (:func:`eigen.continuation.track`, including its critical
  point, cold start, guard and second-precision checks) and a cold start at every
  point (:func:`eigen.roots.find_roots`, same checks).  Columns: seconds, mpmath E
  evaluations (each method's own counter: E calls, Taylor expansions of E, and the
  E_sf_ij calls of the critical point), derivative evaluations, mpmath ``hyp0f1``
  calls inside the generated closed forms on any mpmath context (the common unit of
  work: every E-family value is a sum of 0F1 values; counted by
  :class:`papers.bench.common.Counted`),
  float64 samples, corrector iterations per root per accepted step, and the
  ratios cold/continuation;
* ``critical``: S_c and λ_c at D and 2D digits for D = 50, 200, 1000, the number
  of agreeing digits and the seconds of each solve.

Command:  ``python -m slump.papers.bench.continuation --out DIR [--quick]``
Runtime: about 1 min (``--quick``: M = 9, D ≤ 200 for ``critical``, about 25 s) on one
core.  Timings are wall-clock and machine dependent; evaluation counts are not.
"""

import argparse
import csv
import time
from pathlib import Path

from slump.eigen import critical
from slump.eigen.continuation import track
from slump.eigen.roots import find_roots

from .common import HYP0F1_CALLS, Counted, context

FIELDS = ("kind", "dps", "n", "points", "seconds_continuation", "seconds_cold",
          "evaluations_continuation", "evaluations_cold",
          "derivative_evaluations_continuation", "derivative_evaluations_cold",
          "hyp0f1_continuation", "hyp0f1_cold",
          "float_evaluations_continuation", "float_evaluations_cold", "ratio_seconds",
          "ratio_evaluations", "ratio_hyp0f1", "mean_iterations", "accepted", "rejected",
          "sf_crit", "digits_agree_sf", "digits_agree_lambda", "seconds_D", "seconds_2D")


def _grid(points):
    ctx = context(30)
    return [ctx.nstr(ctx.mpf("1.2") + ctx.mpf("0.8") * k / (points - 1), 20)
            for k in range(points)]


def sweep(dps, n, points):
    """One side-by-side row; the critical point is computed inside the timing."""
    grid = _grid(points)
    critical.find_critical.cache_clear()
    with Counted(tuple(HYP0F1_CALLS)) as hc:
        t0 = time.perf_counter()
        path = track(grid, n, dps)
        t1 = time.perf_counter()
    with Counted(tuple(HYP0F1_CALLS)) as hk:
        t2 = time.perf_counter()
        sets = [find_roots(sf, n, dps) for sf in grid]
        t3 = time.perf_counter()
    cont, cold_s = t1 - t0, t3 - t2
    cold = sum(rs.evaluations for rs in sets)
    return {"kind": "sweep", "dps": dps, "n": n, "points": points,
            "seconds_continuation": f"{cont:.3f}", "seconds_cold": f"{cold_s:.3f}",
            "evaluations_continuation": path.evaluations, "evaluations_cold": cold,
            "derivative_evaluations_continuation": path.derivative_evaluations,
            "derivative_evaluations_cold": sum(rs.derivative_evaluations for rs in sets),
            "hyp0f1_continuation": hc.hyp0f1, "hyp0f1_cold": hk.hyp0f1,
            "float_evaluations_continuation": path.float_evaluations,
            "float_evaluations_cold": sum(rs.float_evaluations for rs in sets),
            "ratio_seconds": f"{cold_s / cont:.2f}",
            "ratio_evaluations": f"{cold / path.evaluations:.2f}",
            "ratio_hyp0f1": f"{hk.hyp0f1 / hc.hyp0f1:.2f}",
            "mean_iterations": _nstr(path.mean_iterations(), 3),
            "accepted": path.accepted, "rejected": path.rejected}


def _nstr(x, digits):
    """An mpf to ``digits`` digits, printed by its own context."""
    return x.context.nstr(x, digits)


def _digits(a, b, dps):
    ctx = context(2 * dps + 20)
    a, b = ctx.mpmathify(a), ctx.mpmathify(b)
    diff = abs(a - b) / abs(b)
    return "all" if diff == 0 else ctx.nstr(-ctx.log10(diff), 5)


def precision_pair(dps):
    critical.find_critical.cache_clear()
    t0 = time.perf_counter()
    lo = critical.find_critical(dps)
    t1 = time.perf_counter()
    hi = critical.find_critical(2 * dps)
    t2 = time.perf_counter()
    return {"kind": "critical", "dps": dps, "sf_crit": _nstr(lo.sf_crit, 50),
            "digits_agree_sf": _digits(lo.sf_crit, hi.sf_crit, dps),
            "digits_agree_lambda": _digits(lo.lambda_crit, hi.lambda_crit, dps),
            "seconds_D": f"{t1 - t0:.3f}", "seconds_2D": f"{t2 - t1:.3f}"}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    points = 9 if args.quick else 17
    rows = [sweep(dps, n, points) for dps in (30, 100, 1000) for n in (3, 8)]
    rows += [precision_pair(d) for d in ((50, 200) if args.quick else (50, 200, 1000))]
    with open(out / "bench_continuation.csv", "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    for row in rows:
        print(row)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
