"""The targets of issue 5, evaluated from the studies' rows (``targets.csv``)."""

from . import avalanche_cost, precision
from .common import Target, write_csv

COLUMNS = ("target", "measured", "goal", "met", "note")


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
    factor = measured / goal if side == "above" else goal / measured
    return f"missed by {factor:.3g}x ({side} the goal); {note}"


def _unit(aval, method):
    row = [r for r in aval if r["case"] == "unit" and r["method"] == method]
    return float(row[0]["cost_in_E"]) if row else None


def _sweep(roots):
    """(cxroots seconds / continuation seconds, note) of the sweep rows."""
    pick = {r["method"]: r for r in roots if r["kind"] == "sweep"}
    cx, cont = pick["cxroots"], pick["continuation-15"]
    note = (f"{cx['points']} points, errors {float(cx['error']):.2g} (cxroots) and "
            f"{float(cont['error']):.2g} (continuation)")
    return cx["seconds"] / cont["seconds"], note


def evaluate(results, quick):
    """Targets from ``results`` = {study: rows} (rows as the studies return them)."""
    aval, roots = results["avalanche"], results["roots"]
    fit_range = precision.FIT_RANGE if not quick else (15, 60)
    exps = precision.exponents(results["precision"], fit_range)

    def fitted(quantity):
        return exps[quantity][0] if quantity in exps else None

    def span(quantity):
        if quantity not in exps:
            return "no digits in the fit range"
        text = f"fitted over {exps[quantity][1]}-{exps[quantity][2]} digits"
        return text + (" (--quick: not the target's 100-1000 range)" if quick else "")
    ours = [r for r in aval if r["case"] == "baseline" and r["method"] == "ours"][0]
    sweep, sweep_note = _sweep(roots)
    start = results["startup"][1]["ratio"]
    out = [
        _at_least("avalanche speed-up over baseline (S_f*=3, exact, rtol 1e-12)",
                  avalanche_cost.ratio(aval, "baseline", "baseline", "ours"), 100,
                  f"ours ended on the {ours['path']} path at {ours['dps']} digits; see "
                  "avalanche.csv"),
        _at_most("avalanche cost at 15 digits / one E evaluation", _unit(aval, "dps15"), 300,
                 "Avalanche(dps=15), seconds over one mpmath E at 15 digits"),
        _at_most("avalanche cost at 50 digits / one E evaluation", _unit(aval, "dps50"), 500,
                 "Avalanche(dps=50); skipped in --quick" if quick else "Avalanche(dps=50)"),
        _at_least("root sweep: continuation speed-up over cxroots", sweep, 10, sweep_note),
        _at_most("cost growth exponent, roots lambda_1..8", fitted("lambda"), 2, span("lambda")),
        _at_most("cost growth exponent, S_c", fitted("Sc"), 2, span("Sc")),
        _at_most("start-up: slump solve / bare import", start, 3,
                 "see imports.csv for the imports it pays for"),
        _at_least("float64 path speed-up over mpmath path at equal accuracy",
                  avalanche_cost.ratio(aval, "paths", "mpmath", "float64"), 1,
                  "Avalanche(rtol=1e-11) vs Avalanche(dps=15); errors in avalanche.csv"),
    ]
    for quantity in ("C", "td"):
        if quantity in exps:
            out.append(Target(f"cost growth exponent, {quantity} (reported)", fitted(quantity),
                              "(none)", True, span(quantity)))
    return out


def write(out_dir, targets):
    write_csv(out_dir / "targets.csv", COLUMNS, [t.row() for t in targets])
