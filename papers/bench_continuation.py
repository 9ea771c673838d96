"""Benchmark of issue 3: continuation vs cold start, and S_c across precisions.

Writes ``DIR/bench_continuation.csv`` with one row per measurement:

* ``sweep`` (E evaluations at working precision and float64 samples counted apart):
  a grid of M points on S_f* ∈ [1.2, 2.0] (through S_c ≈ 1.4976), N = 3
  roots, at dps D ∈ {30, 100}: seconds and E evaluations of the continuation
  (:func:`eigen.continuation.track`, including its cold start and guard) and of a
  cold start at every point (:func:`eigen.roots.find_roots`), their ratios, and
  the mean corrector iterations per tracked root per accepted step;
* ``critical``: S_c and λ_c at D and 2D digits for D = 50, 200, 1000, the number
  of agreeing digits and the seconds of each solve.

Command:  ``python -m papers.bench_continuation --out DIR [--quick]``
Runtime: about 2 min (``--quick``: D ≤ 200, M = 9, about 20 s) on one core.
Timings are wall-clock and machine dependent; evaluation counts are not.
"""

import argparse
import csv
import time
from pathlib import Path

import mpmath

from eigen import critical
from eigen.continuation import track
from eigen.roots import find_roots

FIELDS = ("kind", "dps", "points", "seconds_continuation", "seconds_cold",
          "evaluations_continuation", "evaluations_cold",
          "float_evaluations_continuation", "float_evaluations_cold", "ratio_seconds",
          "ratio_evaluations", "mean_iterations", "accepted", "rejected",
          "sf_crit", "digits_agree_sf", "digits_agree_lambda", "seconds_D", "seconds_2D")


def _grid(points):
    with mpmath.workdps(30):
        return [mpmath.nstr(mpmath.mpf("1.2") + mpmath.mpf("0.8") * k / (points - 1), 20)
                for k in range(points)]


def sweep(dps, points):
    grid = _grid(points)
    t0 = time.perf_counter()
    path = track(grid, 3, dps)
    t1 = time.perf_counter()
    sets = [find_roots(sf, 3, dps) for sf in grid]
    cold = sum(rs.evaluations for rs in sets)
    t2 = time.perf_counter()
    cont, cold_s = t1 - t0, t2 - t1
    return {"kind": "sweep", "dps": dps, "points": points, "seconds_continuation": f"{cont:.3f}",
            "seconds_cold": f"{cold_s:.3f}", "evaluations_continuation": path.evaluations,
            "evaluations_cold": cold, "float_evaluations_continuation": path.float_evaluations,
            "float_evaluations_cold": sum(rs.float_evaluations for rs in sets),
            "ratio_seconds": f"{cold_s / cont:.2f}",
            "ratio_evaluations": f"{cold / path.evaluations:.2f}",
            "mean_iterations": mpmath.nstr(path.mean_iterations(), 4),
            "accepted": path.accepted, "rejected": path.rejected}


def _digits(a, b, dps):
    with mpmath.workdps(2 * dps + 20):
        diff = abs(a - b) / abs(b)
        return "all" if diff == 0 else mpmath.nstr(-mpmath.log10(diff), 5)


def precision_pair(dps):
    critical.find_critical.cache_clear()
    t0 = time.perf_counter()
    lo = critical.find_critical(dps)
    t1 = time.perf_counter()
    hi = critical.find_critical(2 * dps)
    t2 = time.perf_counter()
    return {"kind": "critical", "dps": dps, "sf_crit": mpmath.nstr(lo.sf_crit, 50),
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
    rows = [sweep(dps, 9 if args.quick else 17) for dps in (30, 100)]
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
