"""Markdown of the reproduction account, rendered from the numbers of :mod:`papers.account`.

Every number in docs/reproduction.md and in the README's reproduction section comes from
here, filled in from ``account.json``; every statement that depends on a number (which
method matches, whether a common threshold exists) is decided from the numbers too.
"""

import re
import textwrap

DOC = "docs/reproduction.md"
#: width of the reflowed Markdown prose.
WIDTH = 92
SECTION_COMMAND = "python -m slump.papers.account --only {}"


# --- number formatting --------------------------------------------------------------------
def num(x, places):
    """Fixed decimals, with a typographic minus."""
    return f"{x:.{places}f}".replace("-", "−")


def sci(x, digits=2):
    """Scientific notation with ``digits`` significant digits ("1.5e−6")."""
    mantissa, exponent = f"{x:.{digits - 1}e}".split("e")
    return f"{mantissa}e{int(exponent)}".replace("-", "−")


def span(values, formatter):
    """"a … b" of the smallest and largest of ``values``."""
    return f"{formatter(min(values))} … {formatter(max(values))}"


def listing(items):
    items = list(items)
    if not items:
        return "none"
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def command(name):
    return f"`{SECTION_COMMAND.format(name)}`"


NAMES = {"ubd": "ū_d*", "he": "h_e*", "te": "t_e*", "qe": "q_e*", "td": "t_d*", "Sd": "S_d*",
         "qd": "q_d*", "phi": "φ", "psi": "ψ", "ta": "t_a*", "Sa": "S_a*"}


def _quantity(q):
    for key, name in (("lambda", "λ_"), ("C", "C_")):
        q = q.replace(key, name)
    return q.replace("abs Im", "Im")


def pr(text):
    """A printed or string number with a typographic minus."""
    return text.replace("-", "−")


def reflow(text):
    """Rewrap the prose paragraphs and list items of Markdown ``text`` to WIDTH (tables,
    code blocks and headings are kept as they are)."""
    out, block, fence = [], [], False

    def flush():
        if block:
            first = block[0]
            marker = re.match(r"(\s*)(\* |\d+\. )?", first)
            lead = marker.group(0)
            indent = " " * len(lead)
            body = " ".join(line.strip() for line in block)[len(lead.strip()):].strip()
            out.extend(textwrap.wrap(body, WIDTH, initial_indent=lead, subsequent_indent=indent,
                                     break_on_hyphens=False, break_long_words=False))
            block.clear()

    for line in text.split("\n"):
        stripped = line.strip()
        if stripped.startswith("```"):
            flush()
            fence = not fence
            out.append(line)
        elif fence or not stripped or stripped.startswith(("|", "#")):
            flush()
            out.append(line)
        elif re.match(r"\s*(\* |\d+\. )", line) and block:
            flush()
            block.append(line)
        else:
            block.append(line)
    flush()
    return "\n".join(out)


# --- sections -----------------------------------------------------------------------------
def tables(r):
    t1 = r["table1"]
    rows1 = [(c["case"], _quantity(c["quantity"]), pr(c["ours"]), pr(c["rounded"]),
              pr(c["printed"]), "yes" if c["truncated"] else "no") for c in t1["differ"]]
    pe, pp = r["table2_exact"], r["table2_paper"]
    rows2 = [(c["case"], NAMES[c["quantity"]], pr(c["ours"]), pr(c["rounded"]), pr(c["printed"]))
             for c in pp["differ"]]
    return f"""## 1. Tables 1 and 2 at a glance

Command: `python -m slump.papers.table1 --out out`, `python -m slump.papers.table2 --out out`
(CSV and Markdown per cell: our value, its error estimate, rounded as printed, printed,
difference), or {command("tables")}.

**Table 1**: {t1["agree"]} of {t1["total"]} printed cells agree to the printed digits.  The
others (slump's values carry error estimates of at most {sci(t1["max_error"])} at 20 digits:
λ_n are roots of (3.25) checked at a second precision, C_n the biorthogonal projection):

{table(("S_f*", "entry", "ours", "ours rounded", "printed", "printed = ours truncated?"), rows1)}

(Im: the magnitude of the imaginary part, printed after ±.)

**Table 2**: the exact variant agrees with {pe["agree"]} of {pe["total"]} cells, the paper
variant (the shortcuts of §4 below) with {pp["agree"]} of {pp["total"]}.  What the paper
variant still misses:

{table(("S_f*", "entry", "ours (paper variant)", "rounded", "printed"), rows2)}

§5 and §6 test what could explain them.
"""


def slips(r):
    rg = r["rate_group"]
    cases = sorted({x["case"] for x in rg}, key=lambda c: [x["case"] for x in rg].index(c))
    rows = []
    for case in cases:
        corr = next(x for x in rg if x["case"] == case and "corrected" in x["form"])
        prin = next(x for x in rg if x["case"] == case and "printed" in x["form"])
        rows.append((case, num(corr["data"], 2), num(corr["model"], 2), num(prin["model"], 2)))
    return f"""## 2. Slips in the paper

Command for the numerical checks: {command("slips")}.

1. **The definition of Ŝ' just before (3.10)**, and with it (3.12).  Printed: Ŝ' = S'/S_f*;
   it must be Ŝ' = S'/(S_f* − 1) = (S* − 1)/(S_f* − 1).  At failure q̂ = 0, so (3.10) needs
   Ŝ'² = 1, and (3.13) integrates from Ŝ'(0) = 1; the printed definition gives
   (S_f* − 1)/S_f* = {num(r["hat_S_at_failure_printed"], 3)} at S_f* = 3.  The same slip
   is in (3.12): t̂ = 2(8/5)^{{3/8}}(S_f* − 1)^{{1/4}} t*, not S_f*^{{1/4}}.  With S_f*^{{1/4}},
   t_e* = t̂_e/(2(8/5)^{{3/8}} S_f*^{{1/4}}) = {num(r["te_printed_312"], 4)} at S_f* = 3; with
   (S_f* − 1)^{{1/4}} it is {num(r["te_corrected_312"], 4)}, which is (3.16), slump's t_e*
   ({num(r["te_api"], 4)}) and Table 2 ({r["te_table2"]}).  (3.13) itself is right once Ŝ'
   is; the previous account put the slip in (3.13).
2. **(3.14)**: G_φ(x) = x·₂F₁(1/2, φ/2; 3/2; x²); the factor x is missing.  As printed,
   G_1(1/2) = {num(r["G1_printed"], 4)}, not sin⁻¹(1/2) = {num(r["asin_half"], 4)}; with the
   factor, {num(r["G1_corrected"], 4)}.  (3.15) (x = 1) is unaffected.
3. **(3.34)**: "ρ" is the Boussinesq coefficient φ.  With a coefficient c in place of φ,
   (3.33) and (3.34) give ½cū* dh*/dt* = (c − 1)h*S* + ψū*/h*^{{1/2}} and
   ½c h* dū*/dt* = (1 − c/2)h*S* − ψū*/h*^{{1/2}}: (3.36)–(3.37) as printed are c = φ (with
   c = 1 the layer would thicken for ever, dh*/dt* = 2ψ/h*^{{1/2}} > 0).
4. **(5.7)** divides by θ̄_f − θ_c, but its right-hand side −t̂_e(S_f* − 1) is the group
   divided by θ̄_e − θ_c (the slope scale of (2.32d)); divided by θ̄_f − θ_c it is
   −t̂_e(S_f* − 1)/S_f*.  The data of Table 3 obey the corrected form
   (`python -m slump.papers.table3 --out out`):

{_indent(table(("case", "data (dθ̄/dt)_e(t_e − t_f)/(θ̄_f − θ_c)", "−t̂_e(S_f* − 1)/S_f*",
               "(5.7) as printed"), rows), 3)}

5. §3.2, where the C_n are chosen: "to satisfy the initial conditions (3.20a,b)" should read
   (3.21a,b); (3.20a,b) are the boundary conditions.
6. Before (3.16): "in terms of dimensionless variables (2.36)" should read (2.32); (2.36) is
   the basal boundary condition.
7. §4, on figure 5: "the complementary inequalities (2.10a–c) and (2.10a–c)" should read
   (2.10a–c) and (2.11a–c).
8. §5.2, after (5.9): "the dimensionless times plotted earlier in figure 4" should read
   figure 6 (figure 4 shows velocity profiles; figure 6 shows t_e*, t_d*, t_a*).
"""


def _indent(text, n):
    return "\n".join(" " * n + line for line in text.splitlines())


def _direction(m, exact, printed, rows):
    """"toward" / "away" / "mixed": how a method moves C_3 from exact, relative to printed."""
    signs = {(m["moves"][sf] * (float(printed[sf]) - exact[sf]) > 0) for sf in rows}
    return "toward" if signs == {True} else "away" if signs == {False} else "mixed"


def c3(r):
    rows_sf = list(r["printed"])
    exact = r["methods"][0]["C3"]
    big = [sf for sf in rows_sf if sf in ("3.8", "4.6")]
    body = []
    for m in r["methods"]:
        body.append([m["method"]] + [num(m["C3"][sf], 6) for sf in rows_sf]
                    + [f"{len(m['matches'])}/{len(rows_sf)}"])
    body.append(["**printed (Table 1)**"] + [pr(r["printed"][sf]) for sf in rows_sf] + [""])
    by = {m["method"]: m for m in r["methods"]}
    ls = [m for name, m in by.items() if name.startswith(("least squares on u*, Σ",
                                                          "weighted"))]
    ls_dirs = {_direction(m, exact, r["printed"], big) for m in ls}
    ls_match = max(len(m["matches"]) for m in ls)
    n_ls = [by[f"least squares on u*, Σ C_n = 1, N = {n}"] for n in (3, 4, 8)]
    converges = all(abs(b["moves"][sf]) < abs(a["moves"][sf]) for a, b in zip(n_ls, n_ls[1:])
                    for sf in rows_sf)
    alone = by["least squares on u* alone, N = 3"]
    col3 = {_direction(m, exact, r["printed"], big) for name, m in by.items()
            if name.startswith("collocation, N = 3")}
    col_verdict = "either way" if len(col3) > 1 else f"{next(iter(col3))} the printed values"
    grid = r["grid"]
    trunc = by["truncation C_3 = 1 − C_1 − C_2"]
    diffs = [abs(float(r["printed"][sf]) - exact[sf]) for sf in big]
    verdict = ("moves C_3 toward zero, away from the printed values" if ls_dirs == {"away"}
               else "moves C_3 in either direction" if len(ls_dirs) > 1
               else "moves C_3 toward the printed values")
    return f"""## 3. Table 1: the printed C_3

Command: {command("c3")}.

The printed C_3 differ from the exact (biorthogonal) coefficients by up to
{sci(max(diffs))}, growing with S_f* ({listing(f"{sf}: {sci(d)}" for sf, d in
zip(big, diffs, strict=True))}).  The previous account guessed a non-biorthogonal
(least-squares) projection.  Every alternative, on the same roots (slump.roots) and the
eigenfunctions (3.24) (`papers/modal.py`), fitted to the initial state (3.21):

{table(["method"] + [f"C_3 at {sf}" for sf in rows_sf] + ["rows as printed"], body)}

* Least squares on u* with ΣC_n = 1 imposed (the initial slope (3.21a)), for N = 3, 4, 8,
  and weighted least squares on (S*, u*): each {verdict} at S_f* = {listing(big)}
  {"and converges to the exact C_3 as N grows" if converges else "(not monotonically in N)"};
  at most {ls_match} of {len(rows_sf)} rows print as in the paper.
  {"**The least-squares guess is refuted.**" if ls_dirs == {"away"} else ""}
* Least squares on u* alone does not keep ΣC_n = 1 (C_3 = {num(alone["C3"]["4.6"], 4)} at
  4.6; {len(alone["matches"])} rows as printed).
* Collocation depends on the depths: with N = 3 it moves C_3 {col_verdict}.  Over all
  {grid["pairs"]} pairs of depths on a grid of step {grid["step"]:g} (N = 3), at most
  {grid["C3"]} of the rows {listing(grid["rows"])} gets the printed C_3, and
  {grid["C3_and_C1"]} the printed C_1 as well.
* Truncating the series (C_3 = 1 − C_1 − C_2) gives the printed C_3 in
  {len(trunc["matches"])} rows ({listing(trunc["matches"])}) but not at
  {listing([sf for sf in rows_sf if sf not in trunc["matches"]])}.

The printed C_3 at S_f* = {listing(big)} remain unexplained; slump's values stand.
"""


def shortcuts(r):
    rows = []
    for sf, x in r.items():
        for k in ("td", "Sd", "qd", "phi", "psi"):
            places = 2 if k in ("phi", "psi") else 4
            two, eight, exact = x["two_terms"][k], x["eight_modes"][k], x["exact"][k]
            rows.append((sf, NAMES[k], pr(x["printed"][k]), num(two, places),
                         "—" if k == "td" else num(eight, places), num(exact, places)))
    ok_two = all(all(x["two_terms_ok"].values()) for x in r.values())
    miss_exact = [sf for sf, x in r.items() if not x["exact_ok"]["td"]]
    miss_eight = [f"{NAMES[k]} at {sf}" for sf, x in r.items() for k in ("Sd", "qd", "phi", "psi")
                  if not x["eight_modes_ok"][k]]
    return f"""## 4. Table 2: which shortcuts the paper used

Command: {command("shortcuts")} (and `python -m slump.papers.table2 --out out`).

The exact variant takes t_d* as the first zero of the converged γ* series and misses the
printed t_d* at S_f* = {listing(miss_exact)}.  The two-term estimate (3.30),
t_d* ≈ t_e* + tan⁻¹(−A/B)/β, gives every printed t_d*.  Sampling S_d*, q_d*, φ and ψ at that
time with the N = 8 modes of (3.23) still misses {listing(miss_eight)}, while sampling them
with the same two terms (3.29) {"reproduces every printed value" if ok_two else
"does not reproduce every printed value"}.  The paper variant
(`slump.avalanche(sf, variant="paper")`) is therefore (3.30) plus the two-term series at
t_d*:

{table(("S_f*", "entry", "printed", "two terms (paper variant)", "N = 8 modes at the same t_d*",
        "exact variant"), rows)}
"""


def arrest(r):
    labels = list(next(iter(r.values())))
    rows = []
    for sf, x in r.items():
        rows.append([sf] + [f"{num(x[k]['Sa'], 5)}{'' if x[k]['Sa_ok'] else ' ✗'}"
                            for k in labels])
    all_pp = all(x["printed φ, ψ"]["Sa_ok"] for x in r.values())
    r46 = r["4.6"]
    dta = max(abs(x[k]["ta"] - x["library"]["ta"]) for x in r.values() for k in labels)
    agree = max(x["library"]["slump_difference"] for x in r.values())
    return f"""## 5. Table 2: S_a*, explained

Command: {command("arrest")}.

From the paper variant's onset (which reproduces the printed S_d*, q_d*, φ, ψ), slump gives
S_a*(4.6) = {num(r46["library"]["Sa"], 5)}, printing −2.776, against the printed −2.777.
Integrating detrainment ((3.32), (3.36)–(3.38), `papers/arrest.py`, an independent
implementation that reproduces slump's t_a*, S_a* to {sci(agree)}) with φ rounded to the printed
1.49 gives {num(r46["printed φ"]["Sa"], 5)}, which prints −2.777; rounding ψ alone does not
({num(r46["printed ψ"]["Sa"], 5)}).  With both printed φ and ψ,
{"all four printed S_a* are reproduced" if all_pp else "not all printed S_a* are reproduced"}:

{table(["S_f*"] + [f"S_a* with {k} inputs" if k == "library" else f"S_a*, {k}"
                   for k in labels], rows)}

(✗: does not round to the printed S_a*.)  None of these moves t_a* by more than
{sci(dta)}; t_a* is the subject of §6.
"""


def ta(r):
    """§6: the printed t_a* against slump's, then one bullet per hypothesis."""
    rows = r["rows"]
    off = [(sf, x["printed_ta"], num(x["ta"], 4), num(x["offset"], 4)) for sf, x in rows.items()]
    variants = max(abs(x["ta_exact"] - x["ta"]) for x in rows.values())
    agree = max(x["slump_difference"] for x in rows.values())
    bullets = "\n".join((_ta_stopping(r), _ta_inputs(rows), _ta_fixed_steps(r["fixed_step"], rows),
                         _ta_closure(r["direct"], rows)))
    return f"""## 6. Table 2: t_a*, unexplained

Command: {command("ta")}.

The printed t_a* is earlier than slump's in every row (paper variant; the exact variant
differs from it by at most {sci(variants)}):

{table(("S_f*", "printed t_a*", "slump t_a* (paper variant)", "slump − printed"), off)}

slump's t_a* is the fixed point of the regular arrest variables; the independent
integration of `papers/arrest.py` (different variables, float64 DOP853 at two tolerances)
agrees with it to {sci(agree)}.  Hypotheses for the printed values, each tested from the
paper variant's onset:

{bullets}

The printed t_a* remain unexplained; slump keeps its t_a*.
"""


def _ta_stopping(r):
    """The bullets on stopping early and on stopping thresholds."""
    rows = r["rows"]
    ds1 = [x["dS_at_printed_ta"] for x in rows.values()]
    ds2 = [x["dS_early"] for x in rows.values()]
    lev = [(sf, *(f"{num(x[f'{k}_levels'][0], places)} … {num(x[f'{k}_levels'][1], places)}"
                  for k, places in (("h", 4), ("ub", 4), ("q", 5)))) for sf, x in rows.items()]
    common = r["common"]
    empty = {k: v[0] > v[1] for k, v in common.items()}
    return f"""\
* **Stopping early.**  The previous account argued that stopping early would leave S_a*
  less negative and so could not explain the printed values.  That argument is wrong:
  near arrest S* − S_a* ∝ (t_a* − t*)^{{8/3}} (dS*/dt* = −8h*ū*, h* ∝ (t_a* − t*)^{{2/3}},
  ū* ∝ t_a* − t*), so S*(printed t_a*) − S_a* = {span(ds1, sci)} and
  S*(t_a* − {r["early"]}) − S_a* = {span(ds2, sci)}, far below the 5e−4 resolution of the
  printed S_a*.  S_a* cannot rule early stopping out.
* **A threshold on h*/h_e*, ū*/ū_d* or q*/q_e*.**  The ranges of thresholds whose first
  crossing rounds to the printed t_a*:

{_indent(table(("S_f*", "h*/h_e*", "ū*/ū_d*", "q*/q_e*"), lev), 2)}

  {_threshold_sentence(common, empty)}"""


def _ta_inputs(rows):
    """The bullets on rounded and on perturbed onset inputs."""
    keys = ("ubd", "he", "Sd", "phi", "psi")
    pert = [[sf] + [pr(f"{x['perturbations'][k]['relative'] * 100:+.1f} % ")
                    + f"({'S_a* ok' if x['perturbations'][k]['Sa_ok'] else 'S_a* ✗'})"
                    for k in keys] for sf, x in rows.items()]
    all_pert = [k for k in keys if all(x["perturbations"][k]["Sa_ok"] for x in rows.values())]
    spans = {k: span([abs(x["perturbations"][k]["relative"]) * 100 for x in rows.values()],
                     lambda v: f"{v:.1f}") for k in keys}
    shift = max(x["rounded_inputs_shift"] for x in rows.values())
    rounding = max(x["printed_rounding"] for x in rows.values())
    return f"""\
* **Rounded inputs.**  With the printed φ, ψ, or all printed onset values (t_d*, S_d*, q_d*,
  φ, ψ), t_a* moves by at most {sci(shift)} (§5): not the cause.
* **Perturbed inputs.**  The relative change of one onset input that moves t_a* to the
  printed value, and whether S_a* then still prints as in the paper:

{_indent(table(("S_f*", "ū_d*", "h_e*", "S_d*", "φ", "ψ"), pert), 2)}

  {"No single input" if not all_pert else "Only " + listing(all_pert)} keeps S_a* as printed
  in every row; the changes needed ({listing(f"{NAMES.get(k, k)} {v} %" for k, v in
  spans.items())}) are larger than the rounding of the printed onset values (at most
  {100 * rounding:.1f} %)."""


def _ta_fixed_steps(fixed_step, rows):
    """The bullet on fixed-step Euler and RK4."""
    fixed = [(f["method"], f["dt"], listing(f["matches"])) for f in fixed_step]
    fixed_all = [f for f in fixed_step if len(f["matches"]) == len(rows)]
    return f"""\
* **Fixed-step integration in t*** (Euler, RK4; "arrest" at the last step with h*, ū* > 0),
  rows whose t_a* and S_a* both print as in the paper:

{_indent(table(("method", "Δt", "rows reproduced"), fixed), 2)}

  {"No step reproduces all four rows." if not fixed_all else
   "Reproducing all four rows: " + listing(f"{f['method']} Δt = {f['dt']}" for f in fixed_all)}"""


def _ta_closure(direct, rows):
    """The bullet on the closure (3.31): the direct solver's t_a*, S_a*."""
    found = [(sf, x["ta"]["value"], x["ta"]["error"], rows[sf]["printed_ta"],
              x["Sa"]["value"], rows[sf]["printed_Sa"]) for sf, x in direct.items()]
    direct_rows = [(sf, f"{num(t, 4)} ± {sci(e)}", p, num(S, 4), pr(q))
                   for sf, t, e, p, S, q in found]
    direct_ok = [sf for sf, x in direct.items() if x["ta"]["ok"]]
    earlier = all(t < rows[sf]["ta"] for sf, t, *_ in found)
    less = all(rows[sf]["ta"] - t < rows[sf]["offset"] for sf, t, *_ in found)
    closure = ("arrests earlier, but by less" if earlier and less else
               "arrests earlier" if earlier else "does not arrest earlier in every row")
    return f"""\
* **The closure (3.31) itself.**  The full moving-boundary problem solved directly
  (`slump.verify`, no self-similar closure, Richardson error bars) {closure}:

{_indent(table(("S_f*", "direct t_a*", "printed t_a*", "direct S_a*", "printed S_a*"),
               direct_rows), 2)}

  {"It prints the printed t_a* in " + listing(direct_ok) if direct_ok else
   "It reproduces none of the printed t_a*"}."""


def _threshold_sentence(common, empty):
    names = {"h": "h*/h_e*", "ub": "ū*/ū_d*", "q": "q*/q_e*"}
    if all(empty.values()):
        return ("Each row fits a threshold within rounding, but no single threshold fits all "
                "four rows: " + ", ".join(f"{names[k]} would need ≥ {num(v[0], 5)} and "
                                          f"≤ {num(v[1], 5)}" for k, v in common.items())
                + ".")
    fits = [names[k] for k in common if not empty[k]]
    return (f"A single threshold fits all four rows for {listing(fits)}: "
            + ", ".join(f"{names[k]} in [{num(v[0], 5)}, {num(v[1], 5)}]"
                        for k, v in common.items() if not empty[k]) + ".")


def table4(r, tables_r=None):
    rows = []
    for case, x in r.items():
        rows.append((case, x["printed_qe"], x["printed_theta_f"],
                     num(x["g = 9.81"]["theta_f"], 3), num(x["g = 9.8"]["theta_f"], 3),
                     f"{x['g = 9.81']['qe_range'][0]:.1f} … "
                     f"{x['g = 9.81']['qe_range'][1]:.1f}"))
    ok98 = [c for c, x in r.items() if x["g = 9.8"]["ok"]]
    fail = [c for c, x in r.items() if not x["g = 9.81"]["ok"]]
    b = r["case3b"]["g = 9.81"]["qe_range"]
    t3b = r["case3b"]["g = 9.81"]["theta_f"]
    return f"""## 7. Table 4: θ_f from q_e

Command: {command("table4")} (and `python -m slump.papers.table5 --out out`, rows
"theta_f from q_e").

For Table 4 the paper chose θ_f so that (3.9) with the scales (2.29)–(2.31) gives the
simulated q_e (S_f* = 2.70, χ = 0.95).  Inverting that exactly (`papers/table5.py`:
S_e = q_e/(q_e* U H|_{{S_e=1}}), tan θ_f = tan θ_c + S_f* S_e):

{table(("case", "printed q_e (mm²/s)", "printed θ_f", "θ_f, g = 9.81 m/s²",
        "θ_f, g = 9.8 m/s²", "q_e giving the printed θ_f, g = 9.81"), rows)}

The previous account said the ±0.05° of the printed angles covers the residual; at
g = 9.81 m/s² that fails narrowly for {listing(fail)} ({num(t3b, 3)}° prints
{num(t3b, 1)}).  With g = 9.8 m/s² all three
inversions ({listing(num(x["g = 9.8"]["theta_f"], 3) + "°" for x in r.values())})
round to the printed θ_f ({len(ok98)} of 3).  This is sufficient, not proven: at
g = 9.81 m/s² a simulated q_e of {b[0]:.1f} to {b[1]:.1f} mm²/s would also give 39.3° for
case 3b, and a printed "2670" given to three figures allows up to 2675.
"""


def section52(r):
    rows = [(case, x["Omega"], pr(x["rate_data"]), num(x["data"], 1), x["printed"],
             num(x["rate_model"], 2), num(x["model"], 1)) for case, x in r.items()]
    factors = {case: x["rate_model"] / float(x["rate_data"]) for case, x in r.items()}
    return f"""## 8. §5.2: the rotation-rate ratios

Command: {command("section52")} (and `python -m slump.papers.table5 --out out`, rows
"Omega / -(dtheta/dt)_e").

"Ω is only approximately 1% of the peak slope relaxation rate −(dθ̄/dt)_e … 12% and 36%
(see table 3)": the ratios follow from Table 3's printed Ω and (dθ̄/dt)_e.  With the model's
peak rate (−8q_e* cos²θ_c S_e/T, which is {listing(f"{v:.2f}" for v in factors.values())}
times the measured one for {listing(factors)}, see Table 3) they would be:

{table(("case", "Ω (deg/s)", "(dθ̄/dt)_e, Table 3", "ratio (%)", "printed (%)",
        "model (dθ/dt)_e", "ratio with the model rate (%)"), rows)}
"""


def tables34(r):
    t3, t4 = r["table3"], r["table4"]
    names = {"entrainment_duration": "t_e − t_f (s)", "peak_rate": "(dθ/dt)_e (deg/s)",
             "arrest_correlation": "Θ_a", "avalanche_duration": "t_a − t_f (s)"}
    cases = list(dict.fromkeys(x["case"] for x in t3))
    rows = []
    for q, label in names.items():
        cells = []
        for case in cases:
            x = next(y for y in t3 if y["case"] == case and y["quantity"] == q)
            cells.append(pr(f"{x['ours']:.3g} / {x['paper']:g}"))
        rows.append([label] + cells)
    durations = [next(y for y in t3 if y["case"] == c and y["quantity"] == "avalanche_duration")
                 for c in cases]
    ratios = ", ".join(f"{x['ratio']:.2f} (1/{1 / x['ratio']:.1f})" for x in durations)
    qe = ", ".join(f"{x['ours']:.1f}" for x in t4)
    printed = ", ".join(f"{x['paper']:g}" for x in t4)
    return f"""## 9. Tables 3 and 4: the model against the data

Command: `python -m slump.papers.table3 --out out`, `python -m slump.papers.table4 --out out`.

Table 3 (model / printed measurement; S_f* = 1/Θ_e, the mean θ_f, χ = 1, g = 9.81 m/s²):

{table(["quantity"] + cases, rows)}

Model over measured t_a − t_f: {ratios} for {listing(cases)}, as the paper says in §5.2
("agreement is good" for case 1, "three times faster" and "twice faster" for cases 2 and
3a).  Table 4: q_e = {qe} mm²/s from the printed θ_f (printed {printed}); §7 inverts it.
"""


SECTIONS = {"tables": tables, "slips": slips, "c3": c3, "shortcuts": shortcuts,
            "arrest": arrest, "ta": ta, "table4": table4, "section52": section52}


def section(name, results):
    """The Markdown of one section."""
    return reflow(SECTIONS[name](results))


def documents(results):
    """{"reproduction": the long account} for ``results`` of every section."""
    parts = [HEAD] + [SECTIONS[name](results[name]) for name in
                      ("tables", "slips", "c3", "shortcuts", "arrest", "ta", "table4",
                       "section52")]
    parts.append(tables34(results["tables"]))
    return {"reproduction": reflow("\n".join(parts))}


HEAD = """# The paper side by side: the reproduction account

slump against *A continuum model of discrete granular avalanches* (Liang & Capart 2024),
table by table.  Every number below is computed by the main job, `python -m slump.papers
--out out`, which writes `out/table1.csv` … `out/table5.csv` (and `.md`), this account
(`out/reproduction.md`, its numbers in `out/account.json`) and the figures; this file is a
copy of `out/reproduction.md`.  `python -m slump.papers.account --only NAME` prints one
section (NAME: tables, slips, c3, shortcuts, arrest, ta, table4, section52).

Two variants of the avalanche are computed (`slump.avalanche(sf, variant=...)`):
**exact**, t_d* the first zero of the converged basal shear-rate series, the true value of
the model; and **paper**, the two-term shortcuts (3.29)–(3.30) the printed Table 2 used
(§4).  Figures say which one they draw.
"""


def readme_section(results, status_lines):
    """The README's short "Reproduction" section: the main job, what it prints (the status
    lines without run times) and the account's findings in brief."""
    t = results["tables"]
    pe, pp, t1 = t["table2_exact"], t["table2_paper"], t["table1"]
    t4 = results["table4"]
    ar = results["arrest"]["4.6"]
    rows = results["ta"]["rows"]
    offsets = [x["offset"] for x in rows.values()]
    block = "\n".join(status_lines)
    sc = results["shortcuts"]
    qd_dev = max(abs(x["exact"]["qd"] - float(x["printed"]["qd"])) / float(x["printed"]["qd"])
                 for sf, x in sc.items() if float(sf) >= 3)
    return reflow(f"""## Reproduction

```bash
python -m slump.papers --out out      # every table and figure, and the account (about 5 minutes)
```

It prints one line per module (status, summary; run times omitted here):

```
{block}
```

and writes `out/table1.csv` … `out/table5.csv` (each cell: our value, its error, rounded
as printed, the printed value, the difference), `out/reproduction.md` (the account;
committed as [`{DOC}`]({DOC}), numbers in `out/account.json`) and the figures.  In short:

* **Table 1**: {t1["agree"]}/{t1["total"]} cells agree; the rest differ in the last
  digit(s).  The printed C_3 at S_f* = 3.8, 4.6 are not explained by least squares
  (constrained, weighted), collocation or truncation; slump's biorthogonal C_n stand.
* **Table 2**: exact variant {pe["agree"]}/{pe["total"]}, paper variant
  {pp["agree"]}/{pp["total"]}: the paper used (3.30) for t_d* and the two-term series
  (3.29) at t_d*.  The printed S_a*(4.6) = −2.777 is reproduced by integrating with φ
  rounded to the printed 1.49 ({num(ar["printed φ"]["Sa"], 5)}; slump
  {num(ar["library"]["Sa"], 5)}).  The printed
  t_a* are {span(offsets, lambda x: num(x, 4))} earlier than slump's in every row and
  remain unexplained (early stopping, thresholds, rounded or perturbed inputs, fixed-step
  integrators and the direct solver were tested).
* **Table 4 / §5.2**: θ_f inverted from q_e rounds to the printed values with
  g = 9.8 m/s² ({listing(num(x["g = 9.8"]["theta_f"], 3) + "°" for x in t4.values())}),
  not quite with 9.81 (case 3b: {num(t4["case3b"]["g = 9.81"]["theta_f"], 3)}°).
  `out/table5.*` holds the inverse step and the ratios Ω/(−dθ̄/dt)_e (1, 12, 36 % from
  Table 3's data).
* **Slips** (the derivation slips are corrected in slump): Ŝ' = S'/(S_f* − 1) before
  (3.10) and in (3.12); the factor x in (3.14); "ρ" = φ in (3.34); (5.7) divided by
  θ̄_f − θ_c has right-hand side
  −t̂_e(S_f* − 1)/S_f*; references (3.20a,b) → (3.21), (2.36) → (2.32),
  "(2.10a–c) and (2.10a–c)" → (2.10) and (2.11), §5.2 "figure 4" → figure 6.

The exact variant is the model's true solution; it differs from the printed Table 2 by up
to {100 * qd_dev:.1f} % in q_d* at S_f* ≥ 3 (the paper's two-term shortcut).
""")
