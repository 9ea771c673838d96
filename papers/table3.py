"""Paper Table 3: t_e - t_f, (dθ/dt)_e, Θ_a and t_a - t_f of test cases 1, 2, 3a.

Reproduces the four measured columns of Table 3 with the model's predictions (5.7)-(5.9)
from the inputs of the same table (L, D, θ_c, Θ_e, mean θ_f; χ = 1, g = 9.81 m/s²), and
the (5.7) group (dθ/dt)_e (t_e - t_f)/(θ_f - θ_c) for the printed data against the
corrected right-hand side -t̂_e (S_f* - 1)/S_f* and the one printed in (5.7).

Command: ``python -m slump.papers.table3 --out DIR`` (writes table3.csv and table3.md).
Runtime: about 30 s (three underdamped avalanches at 15 digits; less when cached).
"""

import argparse
import csv
from pathlib import Path

import mpmath
from slump.series import scenes
from slump.symbolic import generated as gen

SCENES = Path(__file__).with_name("scenes")
CASES = ("case1", "case2", "case3a")
COLUMNS = ("entrainment_duration", "peak_rate", "arrest_correlation", "avalanche_duration")
HEADER = ("case", "quantity", "unit", "ours", "paper", "difference", "ratio")


def rows_for(result, scene, names):
    """(case, quantity, unit, ours, paper, ours - paper, ours/paper) for ``names``."""
    out = []
    for name in names:
        ours, printed = result[name], scene.paper[name]
        out.append((scene.name, name, ours.unit, float(ours.value), float(printed.value),
                    float(ours.value - printed.value), float(ours.value / printed.value)))
    return out


def rate_group_rows(result, scene):
    """(5.7) for the printed data vs the corrected and the as-printed right-hand sides."""
    sf = 1 / scene.brittleness.value
    dtheta = scene.failure.mean - scene.drum.theta_c
    data = (scene.paper["peak_rate"].value * scene.paper["entrainment_duration"].value / dtheta)
    rows = []
    for label, fn in (("(5.7) corrected", gen.rate_group_f), ("(5.7) as printed",
                                                               gen.rate_group_printed)):
        rhs = fn(mpmath.mp, sf)
        rows.append((scene.name, label, "–", float(rhs), float(data), float(rhs - data),
                     float(rhs / data)))
    return rows


def compute():
    rows = []
    for case in CASES:
        scene = scenes.load(SCENES / f"{case}.toml")
        result = scenes.run(scene)
        rows += rows_for(result, scene, COLUMNS) + rate_group_rows(result, scene)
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


if __name__ == "__main__":
    raise SystemExit(main())
