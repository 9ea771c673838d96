"""Paper Table 3: t_e - t_f, (dθ/dt)_e, Θ_a and t_a - t_f of test cases 1, 2, 3a.

Reproduces the four measured columns of Table 3 with the model's predictions (5.7)-(5.9)
from the inputs of the same table (L, D, θ_c, Θ_e, mean θ_f; χ = 1, g = 9.81 m/s²), and
the (5.7) group (dθ/dt)_e (t_e - t_f)/(θ_f - θ_c) for the printed data against the
corrected right-hand side -t̂_e (S_f* - 1)/S_f* and the one printed in (5.7).

Source: ``slump.scene(CASE)`` (the shipped scenes) for the model; the printed values are
papers.printed.TABLE3.

Command: ``python -m slump.papers.table3 --out DIR`` (writes table3.csv and table3.md).
Runtime: about 2 s (three underdamped avalanches at 15 digits).
"""

import argparse
import csv
from fractions import Fraction
from pathlib import Path

import slump
from slump.series.quantities import names

from . import drums
from .printed import TABLE3

#: output name of a scene -> key of the printed row.
COLUMNS = {"entrainment_duration": "te_tf", "peak_rate": "rate_e",
           "arrest_correlation": "Theta_a", "avalanche_duration": "ta_tf"}
HEADER = ("case", "quantity", "unit", "ours", "paper", names.DIFFERENCE, "ratio")


def rows_for(case, result, printed):
    """(case, quantity, unit, ours, paper, ours - paper, ours/paper) for each scene output
    of ``printed`` ({output name: printed value})."""
    out = []
    for name, paper in printed.items():
        ours = result[name]
        value, paper = float(ours.value), float(paper)
        out.append((case, name, ours.unit, value, paper, value - paper, value / paper))
    return out


def rate_group(sf, printed_form=False):
    """(5.7)'s right-hand side for S_f* = ``sf`` (a Fraction): −t̂_e(S_f* − 1)/S_f* when
    the group is divided by θ_f − θ_c (corrected), −t̂_e(S_f* − 1) as printed; t̂_e =
    √π Γ(3/8)/(2Γ(7/8)) (3.15)."""
    ctx = drums.context(15)
    t_hat_e = ctx.sqrt(ctx.pi) * ctx.gamma(ctx.mpf(3) / 8) / (2 * ctx.gamma(ctx.mpf(7) / 8))
    s = drums.real(ctx, sf)
    return float(-t_hat_e * (s - 1) / (1 if printed_form else s))


def rate_group_rows(case):
    """(5.7) for the printed data vs the corrected and the as-printed right-hand sides."""
    row = TABLE3[case]
    sf = 1 / Fraction(row["Theta_e"])
    data = (Fraction(row["rate_e"]) * Fraction(row["te_tf"])
            / (Fraction(row["theta_f"]) - Fraction(row["theta_c"])))
    rows = []
    for label, printed_form in (("(5.7) corrected", False), ("(5.7) as printed", True)):
        rhs = rate_group(sf, printed_form)
        rows.append((case, label, "–", rhs, float(data), rhs - float(data), rhs / float(data)))
    return rows


def compute():
    rows = []
    for case, row in TABLE3.items():
        result = slump.scene(case)
        rows += rows_for(case, result, {k: row[v] for k, v in COLUMNS.items()})
        rows += rate_group_rows(case)
    return rows


def write_table(rows, out, stem, title):
    """Write ``stem``.csv and ``stem``.md into ``out``; returns the paths."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / f"{stem}.csv", "w", newline="", encoding="utf-8") as fh:
        w = csv.writer(fh)
        w.writerow(HEADER)
        w.writerows([r[:3] + tuple(f"{v:.6g}" for v in r[3:]) for r in rows])
    lines = [f"# {title}", "", "| " + " | ".join(HEADER) + " |",
             "|" + "---|" * len(HEADER)]
    lines += ["| " + " | ".join(list(r[:3]) + [f"{v:.4g}" for v in r[3:]]) + " |" for r in rows]
    (out / f"{stem}.md").write_text("\n".join(lines) + "\n", encoding="utf-8")
    return out / f"{stem}.csv", out / f"{stem}.md"


def table_main(doc, compute_fn, stem, title, argv=None):
    """The shared command line of the table modules: --out DIR."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("--out", default="out", help="output folder (default ./out)")
    args = p.parse_args(argv)
    for path in write_table(compute_fn(), args.out, stem, title):
        print(path)
    return 0


def main(argv=None):
    return table_main(__doc__, compute, "table3",
                      "Table 3: model (ours) vs printed measurements (paper)", argv)


def ratio_summary(out, stem, what):
    """"what ours/printed a, b, c" of the ratios of ``stem``.csv rows named ``what``."""
    with open(Path(out) / f"{stem}.csv", newline="", encoding="utf-8") as fh:
        rows = [r for r in csv.DictReader(fh) if r["quantity"] == what]
    return f"{what} ours/printed " + ", ".join(f"{float(r['ratio']):.4f}" for r in rows)


def status(out):
    """The one-line summary of the main job."""
    return ratio_summary(out, "table3", "avalanche_duration")


if __name__ == "__main__":
    raise SystemExit(main())
