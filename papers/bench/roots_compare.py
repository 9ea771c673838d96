"""Root finders side by side: ours, cxroots and cold-start mpmath.findroot, same roots.

``single`` rows — λ_1..λ_8 at S_f* = 3, measured in the same run:

* ``ours-float64``: :func:`eigen.find_roots` with ``path="float64"`` (its mpmath checks
  at 20 digits included);
* ``cxroots``: all roots in the circle |λ| < R, R midway between the asymptotic λ_8
  and λ_9 (inertia zeros λ(j_7), λ(j_8)), float64 E and dE/dλ (vectorised),
  conjugate symmetry declared (E is real on the real axis), other parameters at
  their defaults (root_err_tol = 1e-10 is an absolute residual; |E| ≈ 1e-13 at the
  float64 roots);
* ``findroot-15``: mpmath.findroot (Newton with dE/dλ) from asymptotic seeds, one
  root at a time, at 15 digits (:func:`papers.bench.baseline.cold_roots`):
  λ(j_{n-1}) for n ≥ 3 and λ(j_1)(1 + i) for the pair (λ_2 is its conjugate, as for
  the other methods' symmetry);
* ``ours-30`` and ``findroot-30``: the same at 30 digits.

``sweep`` rows — the first 8 roots on :data:`SWEEP_POINTS` points of S_f* ∈ [2.2, 4.6]
(the Table 2 range above critical damping, where cxroots needs no double-root
care): :func:`eigen.continuation.track` at 15 digits against cxroots at every point.

Errors: the largest relative distance of the 8 reference roots (find_roots at 40
digits) to the method's nearest root; ``found`` counts roots within 1e-6 of a
reference root.  Cost: seconds; ``evaluations`` = mpmath E calls (and, for the
float64 methods, ``float_samples`` = float64 E and dE/dλ values).  cxroots is an
optional package (the ``bench`` extra): without it its rows are skipped
(:func:`cxroots_missing`).  Runtime: about 30 s (quick: 2 sweep points, about 6 s).
"""

import importlib
import warnings

from slump.eigen import find_roots
from slump.eigen.continuation import track
from slump.eigen.float64 import FLOAT64
from slump.eigen.roots import bessel_zeros, kappa_to_lambda
from slump.symbolic import generated as gen

from .baseline import cold_roots
from .common import context, measure, write_csv

SF = "3.0"
N = 8
SWEEP = ("2.2", "4.6")
SWEEP_POINTS = 9
QUICK_POINTS = 2
REF_DPS = 40

COLUMNS = ("kind", "method", "dps", "points", "error", "found", "seconds", "evaluations",
           "derivative_evaluations", "float_samples")


def _radius(h):
    """|λ| midway between the asymptotic λ_8 and λ_9 (inertia zeros j_7, j_8)."""
    j = bessel_zeros(N + 1)
    return float(kappa_to_lambda((j[N - 2] + j[N - 1]) / 2, float(h)))


#: what to install for the comparisons with cxroots.
CXROOTS_EXTRA = "pip install slump[bench]"


def cxroots_missing():
    """None when cxroots imports, otherwise the reason (and the extra that installs it)."""
    try:
        importlib.import_module("cxroots")
    except ImportError:
        return f"cxroots is not installed, comparison skipped ({CXROOTS_EXTRA})"
    return None


def cxroots_roots(sf):
    """All roots of E in |λ| < R by cxroots (float64), sorted like eigen.roots."""
    from cxroots import Circle

    ctx = context(30)
    h = float(gen.he(ctx, ctx.mpf(sf)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = Circle(0, _radius(h)).roots(
            lambda z: gen.E(FLOAT64, z, h), lambda z: gen.dE(FLOAT64, z, h),
            guess_roots_symmetry=lambda z: [z.conjugate()])
    return sorted((complex(z) for z in result.roots), key=lambda z: (z.real, -z.imag))


def match(found, reference, tol=1e-6):
    """(largest relative error of the reference roots, number matched within ``tol``)."""
    worst, hits, ctx = 0.0, 0, context(REF_DPS)
    for ref in map(ctx.mpmathify, reference):
        err = min(float(abs(ctx.mpmathify(z) - ref) / abs(ref)) for z in found)
        worst, hits = max(worst, err), hits + (err <= tol)
    return worst, hits


def _row(kind, method, dps, points, measured, error, found):
    return {"kind": kind, "method": method, "dps": dps, "points": points, "error": error,
            "found": found, "seconds": measured.seconds, "evaluations": measured.evaluations,
            "derivative_evaluations": measured.derivative_evaluations,
            "float_samples": measured.float_samples}


def single_rows():
    ref = find_roots(SF, N, dps=REF_DPS).values()
    runs = {("ours-float64", 15): lambda: find_roots(SF, N, path="float64").values(),
            ("cxroots", 15): lambda: cxroots_roots(SF),
            ("findroot-15", 15): lambda: cold_roots(SF, N, 15),
            ("ours-30", 30): lambda: find_roots(SF, N, dps=30).values(),
            ("findroot-30", 30): lambda: cold_roots(SF, N, 30)}
    if cxroots_missing():
        del runs[("cxroots", 15)]
    out = []
    for (method, dps), run in runs.items():
        m = measure(run)
        out.append(_row("single", method, dps, 1, m, *match(m.value, ref)))
    return out


def sweep_grid(points):
    ctx = context(30)
    a, b = (ctx.mpf(s) for s in SWEEP)
    return [ctx.nstr(a + (b - a) * k / (points - 1), 20) for k in range(points)]


def sweep_rows(points):
    grid = sweep_grid(points)
    refs = [find_roots(sf, N, dps=REF_DPS).values() for sf in grid]
    cont = measure(track, grid, N, 15)
    errs = [match(p.values(), r) for p, r in zip(cont.value.points, refs, strict=True)]
    out = [_row("sweep", "continuation-15", 15, points, cont, max(e for e, _ in errs),
                min(f for _, f in errs))]
    if cxroots_missing():
        return out
    cx = measure(lambda: [cxroots_roots(sf) for sf in grid])
    errs = [match(f, r) for f, r in zip(cx.value, refs, strict=True)]
    out.append(_row("sweep", "cxroots", 15, points, cx, max(e for e, _ in errs),
                    min(f for _, f in errs)))
    return out


def rows(quick=False):
    return single_rows() + sweep_rows(QUICK_POINTS if quick else SWEEP_POINTS)


def write(out_dir, quick=False):
    table = rows(quick)
    write_csv(out_dir / "roots.csv", COLUMNS, table)
    return table

