"""Error of the detrainment closure (3.31) in t_a*, S_a* and q*(t), h*(t) across S_f* ∈ (S_c, 10].

Reproduces nothing printed in the paper: it measures the closure (3.31) that the paper
assumes (docs/direct.md, "The closure error").  For each S_f* the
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
Computation writes ``DIR/closure_error.csv`` (units and long names in its provenance line,
:mod:`papers.figdata`); plotting only reads it (``DIR/closure_error.png``, ``.pdf``).
"""

import sys

import numpy as np
import slump
from slump.series.direct.compare import against_semianalytic
from slump.series.direct.reference import sample_levels
from slump.series.direct.solver import Resolution
from slump.series.direct.summary import ladder, milestones, solve_levels

from . import plotting as pl
from .figdata import read_csv

SF_FULL = (1.52, 1.55, 1.6, 1.8, 2.2, 3.0, 3.8, 4.6, 6.0, 8.0, 10.0)
SF_QUICK = (1.6, 2.2, 4.6, 10.0)
LADDER = ladder(Resolution(40, 0.02), 4)
PROFILE_FRACTIONS = np.linspace(0.05, 0.8, 16)
COLUMNS = ("sf", "td_direct", "td_direct_err", "dtd", "dtd_err",
           "ta_direct", "ta_direct_err", "ta_semi", "dta", "dta_err",
           "Sa_direct", "Sa_direct_err", "Sa_semi", "dSa", "dSa_err",
           "max_dq", "max_dq_err", "max_dh", "max_dh_err")
#: the columns but sf (dimensionless; d*: closure − direct; *_err: the error bar of the
#: column named before it).
_MEANING = {"td_direct": "t_d* of the direct solver", "dtd": "t_d* closure − direct",
            "ta_direct": "t_a* of the direct solver", "ta_semi": "t_a* of the closure (3.31)",
            "dta": "t_a* closure − direct", "Sa_direct": "S_a* of the direct solver",
            "Sa_semi": "S_a* of the closure (3.31)", "dSa": "S_a* closure − direct",
            "max_dq": "largest |Δq*| (closure − direct) in detrainment",
            "max_dh": "largest |Δh*| (closure − direct) in detrainment"}
LOCAL = {**{c: ("1", text) for c, text in _MEANING.items()},
         **{c: ("1", f"error bar of {c.removesuffix('_err')}")
            for c in COLUMNS if c.endswith("_err")}}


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


def compute(run):
    """closure_error.csv: one row per S_f* (progress on stderr)."""
    sfs = SF_QUICK if run.quick else SF_FULL
    rows = []
    for k, sf in enumerate(sfs):
        print(f"\rclosure error: S_f={sf:g} ({k + 1}/{len(sfs)})", end="", file=sys.stderr,
              flush=True)
        rows.append({c: repr(float(v)) for c, v in closure_row(sf).items()})
    print(file=sys.stderr)
    return run.write_csv("closure_error", rows, COLUMNS, LOCAL)


def plot(out):
    rows = read_csv(out / "closure_error.csv")
    col = {c: np.array([float(r[c]) for r in rows]) for c in COLUMNS}
    fig, axes = pl.pyplot().subplots(1, 3, figsize=(11, 3.6))
    panels = (("dta", r"(a) $t_a^*$ closure $-$ direct", r"$\Delta t_a^*$ (closure $-$ direct)"),
              ("dSa", r"(b) $S_a^*$ closure $-$ direct", r"$\Delta S_a^*$ (closure $-$ direct)"),
              ("max_dq", r"(c) max $|\Delta q^*|$, $|\Delta h^*|$ in detrainment",
               r"largest $|\Delta q^*|$, $|\Delta h^*|$"))
    for ax, (name, title, ylabel) in zip(axes, panels, strict=True):
        ax.errorbar(col["sf"], col[name], yerr=col[name + "_err"], fmt="o-", ms=3, capsize=2,
                    label=r"$\max|\Delta q^*|$" if name == "max_dq" else None)
        if name == "max_dq":
            ax.errorbar(col["sf"], col["max_dh"], yerr=col["max_dh_err"], fmt="s--", ms=3,
                        capsize=2, label=r"$\max|\Delta h^*|$")
            ax.legend(frameon=False)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel(r"$S_f^*$")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
    return pl.finish(fig, out, "closure_error", "Closure error of (3.31): semi-analytic (slump, "
                     "exact variant) minus the direct solver, with the direct error bars")


main, status = pl.commands("fig_closure_error", "closure error", compute, plot,
                           stem="closure_error")

if __name__ == "__main__":
    raise SystemExit(main())
