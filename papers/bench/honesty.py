"""Honesty study: the error each quantity claims against its true error, per backend.

For each case (S_f*, accuracy) an :class:`series.model.avalanche.Avalanche` is computed in full
and every quantity (h_e*, t_e*, q_e*, t_d*, S_d*, q_d*, φ, ψ, t_a*, S_a*) is compared with
an Avalanche at the case's digits + :data:`REFERENCE_EXTRA`: ``true`` =
|value − reference|/|reference|, ``claimed`` = error/|value| (its own estimate), ``ratio``
= true/claimed (honest: ≤ 1).  A claim is ``tight`` unless it exceeds the requested
accuracy ``target`` while the true error is 100 times below it.  Rows with method
``arrest`` test the integrator alone: :func:`series.model.detrainment.arrest.integrate` from the
case's detrainment start with the inputs taken as exact (so t_a*, S_a* claim their
numerical error only), against the same integration :data:`REFERENCE_EXTRA` digits
higher.

Cases: S_f* = 3 at rtol 1e-12 and 1e-10 (float64 backend), dps 15, 30 and 60, and 1e-6
above S_c (where the amplitudes are ~1e-685) at dps 20 and 40; quick: S_f* = 3 at rtol
1e-12 and dps 15.  Runtime: about 1 min (quick: about 3 s).
"""

from slump.eigen.accuracy import Accuracy
from slump.eigen.estimate import Estimate
from slump.eigen.float64 import FLOAT64
from slump.series.model.avalanche import QUANTITIES, Avalanche
from slump.series.model.detrainment import arrest as detrainment
from slump.series.model.regime import critical_point

from .common import context, reference_avalanche, rel_error, write_csv

REFERENCE_EXTRA = 20
#: (case name, S_f* or None for the near-critical slope, rtol, dps).
CASES = (("3.0", "3.0", 1e-12, None), ("3.0", "3.0", 1e-10, None), ("3.0", "3.0", None, 15),
         ("3.0", "3.0", None, 30), ("3.0", "3.0", None, 60),
         ("Sc+1e-6", None, None, 20), ("Sc+1e-6", None, None, 40))
QUICK = (CASES[0], CASES[2])
#: offset of the near-critical case above S_c.
NEAR_CRITICAL = "1e-6"

COLUMNS = ("case", "backend", "dps", "rtol", "method", "quantity", "true", "claimed", "ratio",
           "target", "honest", "tight")


def near_critical():
    """S_c + 1e-6 as a 50-digit decimal string (S_c at 60 digits)."""
    sc, ctx = critical_point(60).sf_crit, context(60)
    return ctx.nstr(ctx.mpmathify(sc) + ctx.mpf(NEAR_CRITICAL), 50)


def _row(case, av, method, quantity, value, claimed_error, reference, target):
    ctx = context(60)
    true = rel_error(value, reference)
    claimed = ctx.mpmathify(claimed_error) / abs(ctx.mpmathify(value))
    ratio = true / claimed if claimed else ctx.inf
    tight = claimed <= target or true * 100 > target
    return {"case": case, "backend": av.backend, "dps": av.dps, "rtol": av.rtol, "method": method,
            "quantity": quantity, "true": true, "claimed": claimed, "ratio": ratio,
            "target": target, "honest": ratio <= 1, "tight": tight}


def _start(av):
    with av.ctx.workdps(av.dps + 10):
        values = (av.td.value, av.Sd.value, av.he.value, av.qd.value / av.he.value,
                  av.phi.value, av.psi.value)
    return detrainment.DetrainmentStart(*(Estimate(v, 0) for v in values))


def case_rows(case, sf, rtol, dps):
    """The rows of one case: the avalanche's quantities, then the integrator alone."""
    sf = sf or near_critical()
    av = Avalanche(sf, rtol=rtol) if rtol is not None else Avalanche(sf, dps=dps)
    av.errors()
    ref = reference_avalanche(sf, av.dps + REFERENCE_EXTRA)
    target = av.accuracy.target
    out = []
    for q in QUANTITIES:
        est = getattr(av, q)
        out.append(_row(case, av, "avalanche", q, est.value, est.error, getattr(ref, q).value,
                        target))
    st = _start(av)
    arrest = detrainment.integrate(st, av.accuracy, FLOAT64 if av.backend == "float64" else None)
    exact = detrainment.integrate(st, Accuracy.of(dps=av.dps + REFERENCE_EXTRA), None)
    for q in ("ta", "Sa"):
        out.append(_row(case, av, "arrest", q, getattr(arrest, q).value,
                        getattr(arrest, q).error, getattr(exact, q).value, target))
    return out


def rows(quick=False):
    out = []
    for case in QUICK if quick else CASES:
        out += case_rows(*case)
    return out


def summary(table, method=None):
    """(largest true/claimed ratio, the claims that are not tight as "quantity@case/dps"),
    over the rows of ``method`` (all rows when None)."""
    rows = [r for r in table if method is None or r["method"] == method]
    worst = max(float(r["ratio"]) for r in rows)
    loose = [f"{r['quantity']}@{r['case']}/{r['dps']}" for r in rows
             if str(r["tight"]) == "False"]
    return worst, loose


def write(out_dir, quick=False):
    table = rows(quick)
    write_csv(out_dir / "honesty.csv", COLUMNS, table)
    return table
