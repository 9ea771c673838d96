"""The reproduction account: every claim about where slump and the paper differ, computed.

Each section computes the numbers behind one group of claims of docs/reproduction.md;
:mod:`papers.account_text` renders them.  The main job (``python -m slump.papers``) runs
this module, so the account in docs/ and the README's reproduction section are exactly
what it prints.

Sections (``--only NAME`` prints one):

``tables``     agreement of Tables 1 and 2 cell by cell (both variants);
``slips``      the derivation and reference slips, with a numerical check where one exists;
``c3``         Table 1's C_3 against least squares (constrained, weighted), collocation and
               truncation, with the exact (biorthogonal) coefficients;
``shortcuts``  which shortcuts reproduce Table 2: (3.30) for t_d*, and sampling S_d*, q_d*,
               φ, ψ with two modes (3.29) versus N = 8 modes (3.23);
``arrest``     S_a* from the rounded printed φ, ψ (explains S_a*(4.6) = −2.777);
``ta``         hypotheses for the printed t_a*: early stopping, thresholds on h*/h_e*,
               ū*/ū_d*, q*/q_e*, perturbed inputs, fixed-step integrators, and the
               direct solver without the closure (3.31);
``table4``     Table 4's θ_f inverted from q_e at g = 9.81 and 9.8 m/s²;
``section52``  the rotation-rate ratios of §5.2.

Command: ``python -m slump.papers.account --out DIR [--only NAME ...]``; writes
``account.json`` (the numbers) and ``reproduction.md`` (the long account); with ``--only``
prints those sections' Markdown instead.  The README's section is written by the main job
(:mod:`papers.__main__`), which knows the status lines it quotes.
Runtime: about 40 s.
"""

import argparse
import itertools
import json
from decimal import ROUND_DOWN, Decimal
from functools import lru_cache
from pathlib import Path

import slump
from slump.eigen.accuracy import Accuracy

from . import arrest as arr
from . import modal, table1, table2, table3, table4, table5
from .compare import decimals, round_as
from .printed import SF, TABLE1, TABLE2, TABLE3, TABLE4

#: the underdamped rows of Table 2.
ROWS = SF[1:]
DPS = 15
#: Table 1 rows whose C_3 the paper prints to 4 decimals and is nonzero.
C3_ROWS = ("2.2", "3.0", "3.8", "4.6")
#: collocation depths tried (N = 3 uses pairs, N = 4 and 8 fixed sets).
COLLOCATION_SETS = {
    "N = 3, η = 0, 1/2": (3, ("0", "0.5")),
    "N = 3, η = 1/4, 3/4": (3, ("0.25", "0.75")),
    "N = 3, Gauss η = 0.2113, 0.7887": (3, ("0.2113248654", "0.7886751346")),
    "N = 4, η = 0, 1/3, 2/3": (4, ("0", "1/3", "2/3")),
    "N = 8, η = k/7": (8, tuple(f"{k}/7" for k in range(7))),
}
EXACT = "exact (biorthogonal projection)"
#: step of the grid of collocation depth pairs searched (N = 3).
GRID = 20
#: fixed steps tried for the fixed-step hypothesis.
STEPS = ("0.02", "0.01", "0.005", "0.002", "0.001")
#: time before arrest of the early-stopping test (the largest printed t_a* offset).
EARLY = 0.0045


def _f(x):
    return float(getattr(x, "value", x))


@lru_cache(maxsize=32)
def _avalanche(sf, variant):
    return slump.avalanche(sf, dps=DPS, variant=variant)


def _rounds(value, printed):
    """Whether ``value`` rounds to the printed string (sign of a printed -0.000 kept)."""
    text = round_as(value, decimals(printed))
    return text.lstrip("-") == printed.lstrip("-") if float(printed) == 0 else text == printed


# --- tables ------------------------------------------------------------------------------
def _truncated(ours, printed):
    """Whether ``ours`` (a decimal string) truncated to the printed decimals is ``printed``."""
    d = Decimal(ours).quantize(Decimal(1).scaleb(-decimals(printed)), rounding=ROUND_DOWN)
    return str(d) == printed


def _cells(entries):
    return [{"case": e.case, "quantity": e.quantity, "variant": e.variant, "ours": e.ours,
             "rounded": e.ours_rounded, "printed": e.printed,
             "truncated": _truncated(e.ours, e.printed)} for e in entries if not e.agrees]


def tables():
    """Agreement counts and the differing cells of Tables 1 and 2, and the Table 3/4
    model values (durations, rates, q_e) next to the printed ones."""
    t1, t2 = table1.entries(), table2.entries()
    out = {"table1": {"agree": sum(e.agrees for e in t1), "total": len(t1),
                      "differ": _cells(t1), "max_error": max(float(e.error) for e in t1)}}
    for variant in table2.VARIANTS:
        sub = [e for e in t2 if e.variant == variant]
        out[f"table2_{variant}"] = {"agree": sum(e.agrees for e in sub), "total": len(sub),
                                    "differ": _cells(sub)}
    out["table3"] = [{"case": r[0], "quantity": r[1], "unit": r[2], "ours": r[3],
                      "paper": r[4], "ratio": r[6]} for r in _table3_rows()]
    out["table4"] = [{"case": r[0], "ours": r[3], "paper": r[4]} for r in table4.compute()]
    return out


# --- slips -------------------------------------------------------------------------------
def slips():
    """Numerical checks of the derivation slips (S_f* = 3)."""
    ctx = Accuracy.of(dps=DPS).context()
    sf = ctx.mpf(3)
    t_hat_e = ctx.sqrt(ctx.pi) * ctx.gamma(ctx.mpf(3) / 8) / (2 * ctx.gamma(ctx.mpf(7) / 8))
    te = lambda x: t_hat_e / (2 * (ctx.mpf(8) / 5) ** (ctx.mpf(3) / 8) * x ** 0.25)  # noqa: E731
    half = ctx.mpf(1) / 2
    return {
        # Ŝ'(t* = 0) must be 1 (the initial condition of (3.13)); with Ŝ' = S'/S_f* it is
        "hat_S_at_failure_printed": float((sf - 1) / sf),
        "hat_S_at_failure_corrected": 1.0,
        # t_e* from (3.12)-(3.15) with t̂ ∝ S_f*^{1/4} (printed) and (S_f* - 1)^{1/4}
        "te_printed_312": float(te(sf)),
        "te_corrected_312": float(te(sf - 1)),
        "te_api": _f(_avalanche("3.0", "exact").te),
        "te_table2": TABLE2["3.0"]["te"],
        # G_1(1/2) = asin(1/2): (3.14) as printed (no factor x) and corrected
        "G1_printed": float(ctx.hyp2f1(half, half, ctx.mpf(3) / 2, ctx.mpf(1) / 4)),
        "G1_corrected": float(half * ctx.hyp2f1(half, half, ctx.mpf(3) / 2, ctx.mpf(1) / 4)),
        "asin_half": float(ctx.asin(half)),
        "rate_group": [{"case": r["case"], "form": r["quantity"], "model": r["ours"],
                        "data": r["paper"]} for r in tables_rate_group()],
    }


@lru_cache(maxsize=1)
def _table3_rows():
    return tuple(table3.compute())


def tables_rate_group():
    """The (5.7) rows of Table 3 (corrected and as printed, against the printed data)."""
    return [{"case": r[0], "quantity": r[1], "ours": r[3], "paper": r[4]}
            for r in _table3_rows() if r[1].startswith("(5.7)")]


# --- C_3 -----------------------------------------------------------------------------------
def _coefficients(m):
    return {"C1_re": _f(m.C[0].real), "C1_im": abs(_f(m.C[0].imag)), "C3": _f(m.C[2].real)}


def c3():
    """C_1, C_3 of Table 1 by each alternative to the biorthogonal projection."""
    methods = {}

    def add(name, sf, m):
        methods.setdefault(name, {})[sf] = _coefficients(m)

    for sf in C3_ROWS:
        exact = modal.modes(sf, 3)
        add(EXACT, sf, exact)
        for n in (3, 4, 8):
            add(f"least squares on u*, Σ C_n = 1, N = {n}", sf,
                modal.least_squares(modal.modes(sf, n)))
        ctx = exact.context()
        for label, weight in (("1/(8h_e*)", 1 / (8 * exact.he)), ("1", ctx.mpf(1)),
                              ("100", ctx.mpf(100))):
            add(f"weighted least squares on (S*, u*), weight {label}, N = 3", sf,
                modal.least_squares(exact, weight))
        add("least squares on u* alone, N = 3", sf, modal.least_squares(exact, ctx.mpf(0)))
        for label, (n, etas) in COLLOCATION_SETS.items():
            add(f"collocation, {label}", sf,
                modal.collocation(modal.modes(sf, n), [_fraction(ctx, e) for e in etas]))
        C = exact.C
        add("truncation C_3 = 1 − C_1 − C_2", sf,
            exact.with_coefficients((C[0], C[1], 1 - C[0] - C[1])))
        printed = TABLE1[sf]["C1"]
        re = ctx.mpf(printed[0])
        add("truncation with the printed C_1", sf,
            exact.with_coefficients((C[0], C[1], 1 - 2 * re)))
    rows = []
    for name, per_sf in methods.items():
        matches = [sf for sf in C3_ROWS if _rounds(per_sf[sf]["C3"], TABLE1[sf]["C3"])]
        rows.append({"method": name, "C3": {sf: per_sf[sf]["C3"] for sf in C3_ROWS},
                     "moves": {sf: per_sf[sf]["C3"] - methods[EXACT][sf]["C3"]
                               for sf in C3_ROWS},
                     "C1_re": {sf: per_sf[sf]["C1_re"] for sf in C3_ROWS},
                     "matches": matches})
    return {"printed": {sf: TABLE1[sf]["C3"] for sf in C3_ROWS}, "methods": rows,
            "grid": collocation_grid()}


def _fraction(ctx, text):
    num, _, den = text.partition("/")
    return ctx.mpf(num) / ctx.mpf(den or 1)


def collocation_grid():
    """Every pair of depths 0 ≤ η_1 < η_2 < 1 on a grid of step 1/GRID, N = 3: how many
    rows (S_f* = 3.0, 3.8, 4.6) get the printed C_3, and the printed C_1 as well."""
    rows = ("3.0", "3.8", "4.6")
    best = {"C3": 0, "C3_and_C1": 0}
    for a, b in itertools.combinations(range(GRID), 2):
        n3 = n31 = 0
        for sf in rows:
            m = modal.modes(sf, 3)
            ctx = m.context()
            fit = _coefficients(modal.collocation(m, (ctx.mpf(a) / GRID, ctx.mpf(b) / GRID)))
            ok3 = _rounds(fit["C3"], TABLE1[sf]["C3"])
            ok1 = (_rounds(fit["C1_re"], TABLE1[sf]["C1"][0])
                   and _rounds(fit["C1_im"], TABLE1[sf]["C1"][1]))
            n3, n31 = n3 + ok3, n31 + (ok3 and ok1)
        best = {"C3": max(best["C3"], n3), "C3_and_C1": max(best["C3_and_C1"], n31)}
    return {"pairs": GRID * (GRID - 1) // 2, "step": 1 / GRID, "rows": list(rows), **best}


# --- Table 2 shortcuts ------------------------------------------------------------------
def shortcuts():
    """Per underdamped row: t_d* of (3.30) and of the converged series; S_d*, q_d*, φ, ψ
    sampled at the (3.30) time with N = 8 modes (3.23) and with the two terms (3.29)."""
    out = {}
    for sf in ROWS:
        paper, exact = _avalanche(sf, "paper"), _avalanche(sf, "exact")
        tau = paper.td.value - paper.te.value
        m8 = modal.modes(sf, 8)
        phi8, psi8 = modal.shape_factors(m8, tau)
        out[sf] = {
            "printed": {k: TABLE2[sf][k] for k in ("td", "Sd", "qd", "phi", "psi")},
            "exact": {k: _f(getattr(exact, k)) for k in ("td", "Sd", "qd", "phi", "psi")},
            "two_terms": {k: _f(getattr(paper, k)) for k in ("td", "Sd", "qd", "phi", "psi")},
            "eight_modes": {"td": _f(paper.td), "Sd": _f(modal.slope(m8, tau)),
                            "qd": _f(modal.discharge(m8, tau)), "phi": _f(phi8),
                            "psi": _f(psi8)},
        }
        for kind in ("exact", "two_terms", "eight_modes"):
            out[sf][f"{kind}_ok"] = {k: _rounds(v, TABLE2[sf][k])
                                     for k, v in out[sf][kind].items()}
    return out


# --- arrest from rounded inputs ----------------------------------------------------------
def _start(sf):
    return arr.Start.of(_avalanche(sf, "paper"))


def arrest_inputs():
    """t_a*, S_a* from the paper variant's onset with the printed (rounded) φ and/or ψ,
    and with all printed onset values (t_d*, S_d*, q_d*, φ, ψ)."""
    out = {}
    for sf in ROWS:
        p, start = TABLE2[sf], _start(sf)
        cases = {
            "library": start,
            "printed φ": start.with_(phi=float(p["phi"])),
            "printed ψ": start.with_(psi=float(p["psi"])),
            "printed φ, ψ": start.with_(phi=float(p["phi"]), psi=float(p["psi"])),
            "printed t_d*, S_d*, q_d*, φ, ψ": start.with_(
                td=float(p["td"]), Sd=float(p["Sd"]), ubd=float(p["qd"]) / start.he,
                phi=float(p["phi"]), psi=float(p["psi"])),
        }
        out[sf] = {}
        for label, s in cases.items():
            a = arr.arrest(s)
            out[sf][label] = {"ta": a.ta.value, "Sa": a.Sa.value,
                              "ta_ok": _rounds(a.ta.value, p["ta"]),
                              "Sa_ok": _rounds(a.Sa.value, p["Sa"])}
        av = _avalanche(sf, "paper")
        out[sf]["library"]["slump_difference"] = max(
            abs(out[sf]["library"]["ta"] - _f(av.ta)), abs(out[sf]["library"]["Sa"] - _f(av.Sa)))
    return out


# --- t_a* hypotheses ----------------------------------------------------------------------
def _interval(a, kind, scale, printed):
    """The levels of ``kind``/scale whose first crossing rounds to the printed t_a*."""
    half = 10.0 ** -decimals(printed) / 2
    lo_t, hi_t = float(printed) - half, float(printed) + half
    levels = []
    for t in (hi_t, lo_t):
        if t >= a.ta.value:  # a crossing after the arrest: level 0
            levels.append(0.0)
            continue
        S, h, ub = a.at_time(t)
        levels.append({"h": h, "ub": ub, "q": h * ub}[kind] / scale)
    return levels


def ta_hypotheses():
    """The printed t_a* against early stopping, stopping thresholds, perturbed inputs and
    fixed-step integration, all from the paper variant's onset (which reproduces the
    printed S_d*, q_d*, φ, ψ)."""
    rows, thresholds = {}, {"h": [], "ub": [], "q": []}
    for sf in ROWS:
        p, start = TABLE2[sf], _start(sf)
        av = _avalanche(sf, "paper")
        a = arr.arrest(start)
        ta, Sa = a.ta.value, a.Sa.value
        rounded_inputs = [arr.arrest(s).ta.value - ta for s in (
            start.with_(phi=float(p["phi"]), psi=float(p["psi"])),
            start.with_(td=float(p["td"]), Sd=float(p["Sd"]), ubd=float(p["qd"]) / start.he,
                        phi=float(p["phi"]), psi=float(p["psi"])))]
        row = {"ta": ta, "Sa": Sa, "printed_ta": p["ta"], "printed_Sa": p["Sa"],
               "offset": ta - float(p["ta"]), "ta_exact": _f(_avalanche(sf, "exact").ta),
               "rounded_inputs_shift": max(abs(d) for d in rounded_inputs),
               "dS_at_printed_ta": a.at_time(float(p["ta"]))[0] - Sa,
               "dS_early": a.at_time(ta - EARLY)[0] - Sa}
        scales = {"h": start.he, "ub": start.ubd, "q": _f(av.qe)}
        for kind in thresholds:
            lo, hi = _interval(a, kind, scales[kind], p["ta"])
            row[f"{kind}_levels"] = [lo, hi]
            thresholds[kind].append((lo, hi))
        row["perturbations"] = _perturbations(start, p)
        row["slump_difference"] = max(abs(ta - _f(av.ta)), abs(Sa - _f(av.Sa)))
        row["printed_rounding"] = max(
            10.0 ** -decimals(p[k]) / 2 / abs(float(p[k])) for k in ("Sd", "qd", "phi", "psi"))
        rows[sf] = row
    common = {k: [max(v[0] for v in iv), min(v[1] for v in iv)] for k, iv in thresholds.items()}
    return {"rows": rows, "common": common, "early": EARLY, "fixed_step": fixed_steps(),
            "direct": direct_solver()}


def direct_solver():
    """t_a*, S_a* of the full moving-boundary problem without the closure (3.31)
    (``slump.verify``: the direct solver with Richardson error bars)."""
    out = {}
    for sf in ROWS:
        found = {a.name: a for a in slump.verify(sf, dps=DPS, method="bdf2")}
        out[sf] = {k: {"value": found[k].direct, "error": found[k].direct_error,
                       "ok": _rounds(found[k].direct, TABLE2[sf][k])} for k in ("ta", "Sa")}
    return out


def _perturbations(start, printed):
    """The relative change of one onset input that moves t_a* to the printed value, and
    whether S_a* then still rounds to the printed S_a*."""
    from scipy.optimize import brentq

    target = float(printed["ta"])
    out = {}
    for name in ("ubd", "he", "Sd", "phi", "psi"):
        base = getattr(start, name)

        def shifted(d, name=name, base=base):
            return start.with_(**{name: base * (1 + d)})

        d = brentq(lambda d, shifted=shifted: arr.arrest(shifted(d)).ta.value - target,
                   -0.15, 0.2, xtol=1e-10)
        a = arr.arrest(shifted(d))
        out[name] = {"relative": d, "Sa": a.Sa.value, "Sa_ok": _rounds(a.Sa.value,
                                                                       printed["Sa"])}
    return out


def fixed_steps():
    """Fixed-step Euler and RK4 in t* from the paper variant's onset, stopped at the last
    step with h*, ū* > 0: per (method, Δt) the rows whose t_a* and S_a* both round as
    printed."""
    starts = {sf: _start(sf) for sf in ROWS}
    out = []
    for method in arr.STEPPERS:
        for dt in STEPS:
            res = {sf: arr.fixed_step(s, method, float(dt)) for sf, s in starts.items()}
            out.append({"method": method, "dt": dt,
                        "ta": {sf: r[0] for sf, r in res.items()},
                        "Sa": {sf: float(r[1]) for sf, r in res.items()},
                        "matches": [sf for sf, (t, S) in res.items()
                                    if _rounds(t, TABLE2[sf]["ta"])
                                    and _rounds(S, TABLE2[sf]["Sa"])]})
    return out


# --- Table 4 and §5.2 ---------------------------------------------------------------------
def table4_inversion():
    """θ_f from the printed q_e at both gravities, and the q_e range whose θ_f rounds to
    the printed θ_f."""
    out = {}
    for case, row in TABLE4.items():
        out[case] = {"printed_theta_f": row["theta_f"], "printed_qe": row["qe"]}
        for label, g in table5.GRAVITY.items():
            lo, hi = table5.failure_angle_bracket(case, g, row["theta_f"])
            theta = _f(table5.failure_angle(case, g))
            out[case][label] = {"theta_f": theta, "qe_range": [float(lo), float(hi)],
                                "ok": _rounds(theta, row["theta_f"])}
    return out


def section52():
    """Ω/(−(dθ/dt)_e) in percent from Table 3's data and from the model's rate."""
    out = {}
    for case, printed in table5.ROTATION_RATIO_PERCENT.items():
        model = table5.model_peak_rate(case)
        out[case] = {"printed": printed, "Omega": TABLE3[case]["Omega"],
                     "rate_data": TABLE3[case]["rate_e"], "rate_model": _f(model),
                     "data": _f(table5.rotation_ratio(case, TABLE3[case]["rate_e"])),
                     "model": _f(table5.rotation_ratio(case, model))}
    return out


SECTIONS = {"tables": tables, "slips": slips, "c3": c3, "shortcuts": shortcuts,
            "arrest": arrest_inputs, "ta": ta_hypotheses, "table4": table4_inversion,
            "section52": section52}


def compute(names=None):
    """The results of the named sections (default all), JSON-ready."""
    return {name: _jsonable(SECTIONS[name]()) for name in (names or SECTIONS)}


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (bool, int, str)) or x is None:
        return x
    return float(x)


def main(argv=None):
    from . import account_text

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder (default ./out)")
    parser.add_argument("--only", nargs="+", choices=sorted(SECTIONS),
                        help="print these sections' Markdown instead of writing the files")
    args = parser.parse_args(argv)
    results = compute(args.only)
    if args.only:
        for name in args.only:
            print(account_text.section(name, results[name]))
        return 0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "account.json").write_text(json.dumps(results, indent=1) + "\n", encoding="utf-8")
    for stem, text in account_text.documents(results).items():
        (out / f"{stem}.md").write_text(text, encoding="utf-8")
        print(out / f"{stem}.md")
    return 0


def status(out):
    """The one-line summary of the main job."""
    return "wrote account.json, reproduction.md"


if __name__ == "__main__":
    raise SystemExit(main())
