"""The targets of the cost report, evaluated from the studies' rows (``targets.csv``).

Two groups: the cost of roots, modes and start-up, and the cost and honesty of an
avalanche at any precision (arrest by Taylor series).  Every ratio is of two timings
measured in the same run; a target whose measurement is not in the run (a --quick run,
or an optional package missing) says so in its note.
"""

import csv
import math
from pathlib import Path

from . import avalanche_cost, direct_solvers, honesty, precision, roots_compare, startup
from .common import Target, context, write_csv

COLUMNS = ("target", "measured", "goal", "met", "note")
#: wall-clock budgets of ``slump solve --sf 3.0`` at 1000 and 300 digits (seconds).
SOLVE_1000_SECONDS = 40
SOLVE_300_SECONDS = 3
#: the committed run the no-slowdown targets compare with (avalanche.csv).
PREVIOUS = Path(__file__).resolve().parents[1] / "bench_results" / "avalanche.csv"


def _at_most(name, measured, goal, note):
    ok = measured is not None and measured <= goal
    return Target(name, measured, f"<= {goal:g}", ok, _miss(note, measured, goal, ok, "above"))


def _at_least(name, measured, goal, note):
    ok = measured is not None and measured >= goal
    return Target(name, measured, f">= {goal:g}", ok, _miss(note, measured, goal, ok, "below"))


def _miss(note, measured, goal, ok, side):
    if measured is None:
        return f"not measured: {note}"
    if ok:
        return note
    if goal == 0 or measured == 0:
        return f"missed by {measured:g} ({side} the goal); {note}"
    factor = measured / goal if side == "above" else goal / measured
    return f"missed by {factor:.3g}x ({side} the goal); {note}"


def _unit(aval, method):
    row = [r for r in aval if r["case"] == "unit" and r["method"] == method]
    return float(row[0]["cost_in_E"]) if row else None


def _sweep(roots):
    """(cxroots seconds / continuation seconds, note) of the sweep rows."""
    missing = roots_compare.cxroots_missing()
    pick = {r["method"]: r for r in roots if r["kind"] == "sweep"}
    if missing or "cxroots" not in pick:
        return None, missing or "cxroots rows absent"
    cx, cont = pick["cxroots"], pick["continuation-15"]
    note = (f"{cx['points']} points, errors {float(cx['error']):.2g} (cxroots) and "
            f"{float(cont['error']):.2g} (continuation)")
    return cx["seconds"] / cont["seconds"], note


def _ratio_text(value):
    return "not run" if value is None else f"{value:.3g}x"


def _solve(table, dps):
    """Seconds of the t_a* row at ``dps`` digits of the precision study (None if absent)."""
    rows = [r for r in table if r["quantity"] == "ta" and int(r["dps"]) == dps]
    return float(rows[0]["seconds"]) if rows else None


def _growth_300_1000(table):
    """The cost growth exponent of t_a* from 300 to 1000 digits (two points)."""
    low, high = _solve(table, 300), _solve(table, 1000)
    return math.log(high / low) / math.log(1000 / 300) if low and high else None


def previous_units():
    """{method: seconds} of the ``unit`` rows of the committed run (read before a run that
    writes into its directory replaces it; empty if there is none)."""
    if not PREVIOUS.exists():
        return {}
    with PREVIOUS.open(newline="") as f:
        return {r["method"]: float(r["seconds"]) for r in csv.DictReader(f)
                if r["case"] == "unit"}


def _slowdown(aval, before, method):
    """Seconds of the ``unit`` row ``method`` over those of the committed run, or None."""
    now = {r["method"]: float(r["seconds"]) for r in aval if r["case"] == "unit"}
    return now[method] / before[method] if method in now and method in before else None


def _precision_honesty(table):
    """(largest error/estimate over the precision study's rows, the rows above 1)."""
    ctx = context(30)  # the errors of 1000-digit runs underflow a float
    ratios = {f"{r['quantity']}@{r['dps']}":
              ctx.mpmathify(str(r["error"])) / ctx.mpmathify(str(r["estimate"]))
              for r in table}
    return float(max(ratios.values())), [k for k, v in ratios.items() if v > 1]


def evaluate(results, quick, before=None):
    """Targets from ``results`` = {study: rows} (rows as the studies return them);
    ``before`` = :func:`previous_units` of the committed run."""
    before = before or {}
    aval, roots = results["avalanche"], results["roots"]
    fit_range = precision.FIT_RANGE if not quick else (15, 60)
    arrest_fit = precision.ARREST_FIT if not quick else (15, 30)
    exps = precision.exponents(results["precision"], fit_range)
    arrest_exps = precision.exponents(results["precision"], arrest_fit)

    def fitted(quantity, table=exps):
        return table[quantity][0] if quantity in table else None

    def span(quantity, table=exps, target_range="100-1000"):
        if quantity not in table:
            return "no digits in the fit range"
        text = f"fitted over {table[quantity][1]}-{table[quantity][2]} digits"
        return text + (f" (--quick: not the target's {target_range} range)" if quick else "")
    ours = [r for r in aval if r["case"] == "baseline" and r["method"] == "ours"][0]
    sweep, sweep_note = _sweep(roots)
    start = startup.seconds_of(results["startup"], startup.SOLVE)
    bare = results["startup"][0]["seconds"]
    worst, loose = honesty.summary(results["honesty"])
    _, loose_arrest = honesty.summary(results["honesty"], "arrest")
    precision_worst, precision_dishonest = _precision_honesty(results["precision"])
    full_only = "--quick runs it not" if quick else "see avalanche.csv"
    out = [
        _at_least("avalanche speed-up over baseline (S_f*=3, exact, rtol 1e-12)",
                  avalanche_cost.ratio(aval, "baseline", "baseline", "ours"), 50,
                  f"ours ended on the {ours['path']} path at {ours['dps']} digits; see "
                  "avalanche.csv"),
        _at_most("avalanche at 50 digits / at 15 digits (S_f*=3, seconds)",
                 avalanche_cost.ratio(aval, "unit", "dps50", "dps15"), 10,
                 "one run each, see avalanche.csv"),
        _at_most("avalanche at 100 digits / at 15 digits (S_f*=3, seconds)",
                 avalanche_cost.ratio(aval, "unit", "dps100", "dps15"), 30, full_only),
        _at_most("S_c + 1e-6: avalanche at 60 digits / at 15 digits (seconds)",
                 avalanche_cost.ratio(aval, "critical", "dps60", "dps15"), 20, full_only),
        _at_most("slump solve --sf 3.0 --dps 1000 (seconds, one Avalanche to t_a*)",
                 _solve(results["precision"], 1000), SOLVE_1000_SECONDS,
                 "--quick runs it not" if quick else "precision.csv, t_a* at 1000 digits"),
        _at_most("slump solve --sf 3.0 --dps 300 (seconds, one Avalanche to t_a*)",
                 _solve(results["precision"], 300), SOLVE_300_SECONDS,
                 "--quick runs it not" if quick else "precision.csv, t_a* at 300 digits"),
        _at_most("cost growth exponent, t_a*, 300 -> 1000 digits",
                 _growth_300_1000(results["precision"]), 2,
                 "--quick runs it not" if quick else "precision.csv, two points"),
        _at_most("cost growth exponent, t_a* (one avalanche)", fitted("ta", arrest_exps), 2.5,
                 span("ta", arrest_exps, "30-300")),
        _at_most("honesty: largest true/claimed error ratio", worst, 1,
                 "every quantity and backend in honesty.csv"),
        _at_most("honesty of the precision study: largest error/estimate", precision_worst, 1,
                 "precision.csv, every quantity and digits; above 1: "
                 + (", ".join(precision_dishonest) or "none")),
        _at_most("tightness: claims above the requested accuracy with the truth 100x below",
                 len(loose), 0, "honesty.csv, column tight: " + (", ".join(loose) or "none")),
        _at_most("tightness of t_a*, S_a* from exact inputs (the integrator's own claims)",
                 len(loose_arrest), 0, "honesty.csv, method arrest: "
                 + (", ".join(loose_arrest) or "none")),
        _at_most("certified avalanche to arrest / uncertified, 30 digits (seconds)",
                 avalanche_cost.ratio(aval, "certified", "certified30", "dps30"), 3,
                 "to the onset of detrainment: "
                 + _ratio_text(avalanche_cost.ratio(aval, "certified", "certified30_onset",
                                                    "dps30"))),
        _at_most("certified avalanche to arrest / uncertified, 300 digits (seconds)",
                 avalanche_cost.ratio(aval, "certified", "certified300", "dps300"), 5,
                 full_only),
        _at_most("sample of 1000 times / one solve to arrest, 20 digits (seconds)",
                 avalanche_cost.ratio(aval, "sample", "sample20", "dps20"), 5, full_only),
        _at_most("S_c to 100000 digits (seconds)", None, 600,
                 "the precision study stops at 1000 digits"),
        _at_most("no slowdown at 15 digits: Avalanche(dps=15) / the committed run",
                 _slowdown(aval, before, "dps15"), 1.1, "avalanche.csv against the committed one"),
        _at_most("no slowdown at 50 digits: Avalanche(dps=50) / the committed run",
                 _slowdown(aval, before, "dps50"), 1.1, "avalanche.csv against the committed one"),
        _at_most("avalanche cost at 15 digits / one E evaluation", _unit(aval, "dps15"), 300,
                 "Avalanche(dps=15), seconds over one mpmath E at 15 digits"),
        _at_most("avalanche cost at 50 digits / one E evaluation", _unit(aval, "dps50"), 500,
                 "Avalanche(dps=50)"),
        _at_least("root sweep: continuation speed-up over cxroots", sweep, 10, sweep_note),
        _at_most("cost growth exponent, roots lambda_1..8", fitted("lambda"), 2, span("lambda")),
        _at_most("cost growth exponent, S_c", fitted("Sc"), 2, span("Sc")),
        _at_most("start-up: slump solve / bare import", None if start is None else start / bare,
                 3, "see imports.csv for the imports it pays for"),
        _at_most("start-up: slump --help (seconds)",
                 startup.seconds_of(results["startup"], startup.HELP), startup.HELP_GOAL,
                 "wall clock, best of the runs"),
        _at_most("start-up: import slump (seconds)",
                 startup.seconds_of(results["startup"], startup.IMPORT), startup.IMPORT_GOAL,
                 "wall clock, best of the runs"),
        _at_least("float64 path speed-up over mpmath path at equal accuracy",
                  avalanche_cost.ratio(aval, "paths", "mpmath", "float64"), 1,
                  "Avalanche(rtol=1e-11) vs Avalanche(dps=15); errors in avalanche.csv"),
    ]
    if "direct_solvers" in results:
        out += direct_solvers.targets(results["direct_solvers"])
    for quantity in ("C", "td"):
        if quantity in exps:
            out.append(Target(f"cost growth exponent, {quantity} (reported)", fitted(quantity),
                              "(none)", True, span(quantity)))
    return out


def write(out_dir, targets):
    write_csv(out_dir / "targets.csv", COLUMNS, [t.row() for t in targets])
