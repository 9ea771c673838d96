"""Error of the detrainment closure (3.31) in t_a*, S_a* and q*(t), h*(t) across S_f* ∈ (S_c, 10].

Reproduces nothing printed in the paper: it is the new result of issue 6.  For each S_f* the
direct solver (``series.direct``, 4 resolutions n = 40..320, Richardson error bars) is compared
with the semi-analytic solution (``slump.avalanche``, exact variant, 15 digits, whose t_d*
comes from the full bypass series).  The public API has no access to the direct solver's
trajectories (``slump.verify`` gives its milestones only), so this module still calls
``series.direct`` for them.  Plotted are closure - direct for t_a*, S_a* and the
largest closure - direct differences of q* and h* over t_d* < t < t_d* + 0.8 (t_a* - t_d*),
with the direct error bars; t_d* - t_d*(direct) is in the CSV as a check (it must vanish within
the error bar, bypass being exact).

Command:  python -m slump.papers.fig_closure_error --out DIR [--quick]
Runtime:  about 1.5 minutes on 2 cores (``--quick``: 4 values of S_f*, about 35 s).
Computation writes ``DIR/closure_error.csv``; plotting only reads it (``DIR/closure_error.png``).
"""

import argparse
import csv
import sys
from pathlib import Path

import matplotlib
import numpy as np
import slump
from slump.series.direct.compare import against_semianalytic
from slump.series.direct.reference import sample_levels
from slump.series.direct.solver import Resolution
from slump.series.direct.summary import ladder, milestones, solve_levels

SF_FULL = (1.52, 1.55, 1.6, 1.8, 2.2, 3.0, 3.8, 4.6, 6.0, 8.0, 10.0)
SF_QUICK = (1.6, 2.2, 4.6, 10.0)
LADDER = ladder(Resolution(40, 0.02), 4)
PROFILE_FRACTIONS = np.linspace(0.05, 0.8, 16)
COLUMNS = ("sf", "td_direct", "td_direct_err", "dtd", "dtd_err",
           "ta_direct", "ta_direct_err", "ta_semi", "dta", "dta_err",
           "Sa_direct", "Sa_direct_err", "Sa_semi", "dSa", "dSa_err",
           "max_dq", "max_dq_err", "max_dh", "max_dh_err")


def _max_difference(trajs, av, td, ta, field, semi_field):
    """max_t |closure - direct| of one observable in detrainment, with the direct error there."""
    times = td + PROFILE_FRACTIONS * (ta - td)
    ref = sample_levels(trajs, times)
    semi = np.array([float(getattr(av.state_at(float(t)), semi_field).value)
                     for t in times])
    diff = np.abs(semi - getattr(ref.values, field))
    k = int(np.argmax(diff))
    return diff[k], getattr(ref.errors, field)[k]


def closure_row(sf):
    """One CSV row: direct milestones, semi-analytic ones and their differences."""
    trajs = solve_levels(sf, LADDER)
    m = milestones(trajs)
    av = slump.avalanche(sf, dps=15)
    a = {x.name: x for x in against_semianalytic(m, av)}
    td, ta = m.td.value, m.ta.value
    dq = _max_difference(trajs, av, td, ta, "q", "q")
    dh = _max_difference(trajs, av, td, ta, "h", "h")
    return {
        "sf": sf, "td_direct": td, "td_direct_err": m.td.error,
        "dtd": -a["td"].difference, "dtd_err": a["td"].combined_error,
        "ta_direct": ta, "ta_direct_err": m.ta.error, "ta_semi": a["ta"].semi_analytic,
        "dta": -a["ta"].difference, "dta_err": a["ta"].combined_error,
        "Sa_direct": m.Sa.value, "Sa_direct_err": m.Sa.error, "Sa_semi": a["Sa"].semi_analytic,
        "dSa": -a["Sa"].difference, "dSa_err": a["Sa"].combined_error,
        "max_dq": dq[0], "max_dq_err": dq[1], "max_dh": dh[0], "max_dh_err": dh[1],
    }


def compute(out, sfs):
    path = Path(out) / "closure_error.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=COLUMNS)
        writer.writeheader()
        for k, sf in enumerate(sfs):
            print(f"\rclosure error: S_f={sf:g} ({k + 1}/{len(sfs)})", end="", file=sys.stderr,
                  flush=True)
            writer.writerow({c: repr(float(v)) for c, v in closure_row(sf).items()})
    print(file=sys.stderr)
    return path


def plot(csv_path):
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(csv_path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    col = {c: np.array([float(r[c]) for r in rows]) for c in COLUMNS}
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.4), constrained_layout=True)
    panels = (("dta", r"(a) $t_a^*$ closure $-$ direct"),
              ("dSa", r"(b) $S_a^*$ closure $-$ direct"),
              ("max_dq", r"(c) max $|\Delta q^*|$, $|\Delta h^*|$ in detrainment"))
    for ax, (name, title) in zip(axes, panels, strict=True):
        ax.errorbar(col["sf"], col[name], yerr=col[name + "_err"], fmt="o-", ms=3, capsize=2,
                    label=r"$\max|\Delta q^*|$" if name == "max_dq" else None)
        if name == "max_dq":
            ax.errorbar(col["sf"], col["max_dh"], yerr=col["max_dh_err"], fmt="s--", ms=3,
                        capsize=2, label=r"$\max|\Delta h^*|$")
            ax.legend(frameon=False)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel(r"$S_f^*$")
        ax.set_title(title, fontsize=10)
    fig.suptitle("Closure error of (3.31): semi-analytic (slump, exact variant) minus the direct "
                 "solver, with the direct error bars", fontsize=9)
    png = Path(csv_path).with_suffix(".png")
    fig.savefig(png, dpi=150)
    plt.close(fig)
    return png


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--quick", action="store_true", help=f"only S_f* in {SF_QUICK}")
    args = parser.parse_args(argv)
    csv_path = compute(args.out, SF_QUICK if args.quick else SF_FULL)
    print(csv_path)
    print(plot(csv_path))
    return 0


def status(out):
    """The one-line summary of the main job."""
    return "exact variant; wrote closure_error.csv, closure_error.png"


if __name__ == "__main__":
    sys.exit(main())
