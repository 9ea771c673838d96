"""Cost of one avalanche (a Table 2 row, S_f* = 3, exact mode), measured side by side.

Cases (column ``case``):

* ``baseline``: :func:`series.model.avalanche.solve` at rtol = 1e-12 (method ``ours``, the
  path it ends on in ``path``) against :func:`papers.bench.baseline.solve` at the
  same rtol (method ``baseline``), one after the other in the same process;
* ``paths``: the float64 path (``Avalanche(rtol=1e-11)``) against the mpmath path
  at the same accuracy (``Avalanche(dps=15)``);
* ``unit``: ``Avalanche(dps=15)``, ``Avalanche(dps=50)`` and (full run only)
  ``Avalanche(dps=100)``, with their cost in units of one mpmath E evaluation at the
  same precision (``cost_in_E``); their ratios are the cost of digits;
* ``critical`` (full run only): the same at S_c + 1e-6 (:func:`papers.bench.honesty.
  near_critical`), 15 and 60 digits;
* ``certified``: the cost of proof at 30 digits: ``Avalanche(dps=30)`` (method
  ``dps30``) against :func:`series.proof.avalanche.certify_avalanche` at 30 digits to arrest
  (``certified30``) and to the onset of detrainment only (``certified30_onset``, no
  t_a*, S_a*: their errors are left out); full run only, the same at 300 digits
  (``dps300``, ``certified300``); ``estimate`` of a certified row is its largest proven
  radius;
* ``sample`` (full run only): ``Avalanche(dps=20)`` solved to arrest (``dps20``) and the
  same avalanche's ``sample`` of :data:`SAMPLE_TIMES` times from 0 to past arrest
  (``sample20``, timed alone, the solve before it not counted).

Every run starts from a fresh object (no cached stage).  ``error`` is the largest
relative error of t_d*, S_d*, q_d*, φ, ψ, t_a*, S_a* (``worst`` names it) against an
Avalanche at ``reference_dps`` digits; ``estimate`` is the run's own largest error
estimate (None for the baseline).  Runtime: about 15 s (full: about 5 min more, most of
it the certified avalanche at 300 digits).
"""

from slump.series.model.avalanche import Avalanche, solve
from slump.series.proof.avalanche import certify_avalanche

from . import baseline, honesty
from .common import measure, reference_avalanche, rel_error, seconds_per_E, write_csv

SF = "3.0"
RTOL = 1e-12
QUANTITIES = ("td", "Sd", "qd", "phi", "psi", "ta", "Sa")
#: extra digits of the reference of the ``unit``, ``critical`` and ``certified`` runs.
REFERENCE_EXTRA = 20
#: digits of the ``certified`` case (a certified solve at 30 digits; 300 in a full run).
CERTIFIED_DPS = 30
CERTIFIED_HIGH_DPS = 300
#: times of the ``sample`` case, and its digits.
SAMPLE_TIMES = 1000
SAMPLE_DPS = 20

COLUMNS = ("case", "method", "path", "dps", "rtol", "reference_dps", "error", "worst",
           "estimate", "seconds", "evaluations", "derivative_evaluations", "float_samples",
           "seconds_per_E", "cost_in_E")


def _full(av):
    for k in QUANTITIES:
        getattr(av, k)
    return av


def _values(result):
    """The quantities' values (None where a certified run left them out: a certificate
    holds its quantities in ``quantities``)."""
    found = getattr(result, "quantities", None)
    pick = (lambda k: found.get(k)) if isinstance(found, dict) else (lambda k: getattr(result, k))
    return {k: (pick(k).value if hasattr(pick(k), "value") else pick(k)) for k in QUANTITIES}


def _reference(dps):
    return _values(reference_avalanche(SF, dps))


def _row(case, method, run, ref, ref_dps, path, dps, rtol, estimate):
    values = _values(run.value)
    errors = {k: rel_error(values[k], ref[k]) for k in QUANTITIES if values[k] is not None}
    worst = max(errors, key=errors.get)
    unit = seconds_per_E(15 if dps is None else max(dps, 15))
    return {"case": case, "method": method, "path": path, "dps": dps, "rtol": rtol,
            "reference_dps": ref_dps, "error": errors[worst], "worst": worst,
            "estimate": estimate, "seconds": run.seconds, "evaluations": run.evaluations,
            "derivative_evaluations": run.derivative_evaluations,
            "float_samples": run.float_samples, "seconds_per_E": unit,
            "cost_in_E": run.seconds / unit}


def _ours(case, method, ref, ref_dps, make, rtol=None):
    run = measure(lambda: _full(make()))
    av = run.value
    estimate = max(e for k, e in av.errors().items() if k in QUANTITIES and e is not None)
    return _row(case, method, run, ref, ref_dps, av.backend, av.dps, rtol or av.rtol, estimate)


def _digits(case, sf, dps):
    ref_dps = dps + REFERENCE_EXTRA
    ref = _values(reference_avalanche(sf, ref_dps))
    return _ours(case, f"dps{dps}", ref, ref_dps, lambda: Avalanche(sf, dps=dps))


def _certified(ref, ref_dps, arrest, dps=CERTIFIED_DPS):
    run = measure(certify_avalanche, SF, dps=dps, arrest=arrest)
    estimate = max(q.error for q in run.value.quantities.values())
    method = f"certified{dps}" + ("" if arrest else "_onset")
    return _row("certified", method, run, ref, ref_dps, "arb", dps, None, estimate)


def _sample():
    """The ``sample`` rows: a solve at SAMPLE_DPS digits, then its sample of SAMPLE_TIMES
    times (errors: the largest estimate of the sample's states)."""
    import numpy as np

    ref_dps = SAMPLE_DPS + REFERENCE_EXTRA
    ref = _reference(ref_dps)
    solved = _ours("sample", f"dps{SAMPLE_DPS}", ref, ref_dps,
                   lambda: Avalanche(SF, dps=SAMPLE_DPS))
    av = _full(Avalanche(SF, dps=SAMPLE_DPS))
    times = np.linspace(0, 1.2 * float(av.ta.value), SAMPLE_TIMES)
    run = measure(av.sample, times)
    sampled = dict(solved, method=f"sample{SAMPLE_DPS}", seconds=run.seconds,
                   evaluations=run.evaluations, cost_in_E=run.seconds / solved["seconds_per_E"])
    return [solved, sampled]


def _certified_high():
    dps = CERTIFIED_HIGH_DPS
    ref_dps = dps + REFERENCE_EXTRA
    ref = _reference(ref_dps)
    return [_ours("certified", f"dps{dps}", ref, ref_dps, lambda: Avalanche(SF, dps=dps)),
            _certified(ref, ref_dps, arrest=True, dps=dps)]


def rows(quick=False):
    out, ref30 = [], _reference(30)
    out.append(_ours("baseline", "ours", ref30, 30, lambda: solve(SF, RTOL), RTOL))
    run = measure(baseline.solve, SF, RTOL)
    out.append(_row("baseline", "baseline", run, ref30, 30, "mpmath+RK45", None, RTOL, None))
    out.append(_ours("paths", "float64", ref30, 30, lambda: Avalanche(SF, rtol=1e-11)))
    out.append(_ours("paths", "mpmath", ref30, 30, lambda: Avalanche(SF, dps=15)))
    out.append(_ours("unit", "dps15", ref30, 30, lambda: Avalanche(SF, dps=15)))
    out.append(_digits("unit", SF, 50))
    ref_dps = CERTIFIED_DPS + REFERENCE_EXTRA
    ref = _reference(ref_dps)
    out.append(_ours("certified", f"dps{CERTIFIED_DPS}", ref, ref_dps,
                     lambda: Avalanche(SF, dps=CERTIFIED_DPS)))
    out += [_certified(ref, ref_dps, arrest=True), _certified(ref, ref_dps, arrest=False)]
    if not quick:
        out.append(_digits("unit", SF, 100))
        sf = honesty.near_critical()
        out += [_digits("critical", sf, 15), _digits("critical", sf, 60)]
        out += _sample() + _certified_high()
    return out


def ratio(table, case, slow, fast, column="seconds"):
    """table[case, slow][column] / table[case, fast][column]."""
    pick = {r["method"]: float(r[column]) for r in table if r["case"] == case}
    return pick[slow] / pick[fast] if slow in pick and fast in pick else None


def write(out_dir, quick=False):
    table = rows(quick)
    write_csv(out_dir / "avalanche.csv", COLUMNS, table)
    return table
