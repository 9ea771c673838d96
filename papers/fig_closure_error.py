"""Closure error: the self-similar closure (3.31) against the full problem (2.33)–(2.37).

Reproduces nothing printed in the paper: it measures the closure (3.31) that the paper
assumes (docs/direct.md, "The closure error").  For each S_f* the full problem is solved by
the spectral solver (``series.direct.spectral_*``: three runs, error bars from the spread of
the last refinements) and compared with the semi-analytic solution (``slump.avalanche``,
exact variant, 30 digits, whose t_d* comes from the full bypass series).  Plotted are
closure - full for t_a*, S_a* and the largest closure - full differences of q* and h* over
t_d* < t < t_d* + 0.8 (t_a* - t_d*), with the error bars; t_d* (semi) - t_d* (full) is in the
CSV as a check (it must vanish within the bar, bypass being exact).  The closure errors
Δt_a*, ΔS_a* at S_f* = 1.6, 2.2, 3.0, 4.6, 10 are also written to ``closure_error_table.csv``
from runs at :data:`TABLE_DPS` digits, each printed by the enclosure rule and checked to carry
at least :data:`TABLE_DIGITS` significant digits.

Command:  python -m slump.papers.fig_closure_error --out DIR [--quick]
Runtime:  about 3 minutes on 2 cores (``--quick``: the five table values in doubles, no
table, about 30 s).  Computation writes ``DIR/closure_error.csv`` and (full)
``DIR/closure_error_table.csv`` (units and long names in their provenance lines,
:mod:`papers.figdata`); plotting only reads the first (``DIR/closure_error.png``, ``.pdf``).
"""

import sys

import numpy as np
from slump.eigen.enclose import enclose, meaningful_digits
from slump.eigen.errors import CheckFailed
from slump.series.direct.spectral_ladder import ladder_of, solve_ladder, spectral_milestones
from slump.series.direct.spectral_run import SpectralControls
from slump.series.model.avalanche import Avalanche
from slump.series.quantities import names

from . import plotting as pl
from .figdata import read_csv

SF_FULL = ("1.52", "1.55", "1.6", "1.8", "2.2", "3.0", "3.8", "4.6", "6.0", "8.0", "10")
SF_TABLE = ("1.6", "2.2", "3.0", "4.6", "10")
#: digits of the table's runs, and the significant digits each closure error must carry.
TABLE_DPS = 25
TABLE_DIGITS = 10
SEMI_DPS = 30
PROFILE_FRACTIONS = np.linspace(0.05, 0.8, 16)
COLUMNS = (names.SF, "td_direct", "td_direct_err", "dtd", "dtd_err",
           "ta_direct", "ta_direct_err", "ta_semi", "dta", "dta_err",
           "Sa_direct", "Sa_direct_err", "Sa_semi", "dSa", "dSa_err",
           "max_dq", "max_dq_err", "max_dh", "max_dh_err")
TABLE_COLUMNS = (names.SF, "dta", "dta_err", "dSa", "dSa_err", "digits")
#: the columns but sf (dimensionless; d*: closure − full; *_err: the error bar of the
#: column named before it).
_MEANING = {"td_direct": "t_d* of the full problem", "dtd": "t_d* closure − full",
            "ta_direct": "t_a* of the full problem", "ta_semi": "t_a* of the closure (3.31)",
            "dta": "t_a* closure − full", "Sa_direct": "S_a* of the full problem",
            "Sa_semi": "S_a* of the closure (3.31)", "dSa": "S_a* closure − full",
            "max_dq": "largest |Δq*| (closure − full) in detrainment",
            "max_dh": "largest |Δh*| (closure − full) in detrainment",
            "digits": "significant digits of the closure errors printed"}
LOCAL = {**{c: (names.DIMENSIONLESS, text) for c, text in _MEANING.items()},
         **{c: (names.DIMENSIONLESS, f"error bar of {c.removesuffix('_err')}")
            for c in COLUMNS if c.endswith("_err")}}


def _solved(sf, dps=None, times=()):
    """(runs, milestones, semi-analytic Avalanche) of one S_f*."""
    controls = SpectralControls(dps=dps)
    runs = solve_ladder(sf, ladder_of(dps=dps), times, controls)
    return runs, spectral_milestones(runs), Avalanche(sf, dps=SEMI_DPS)


def _max_difference(runs, av, name):
    """max_t |closure - full| of the observable ``name`` (of the full problem's samples and
    of the semi-analytic state) at the landed detrainment times, with the spread bar of the
    full solution there."""
    best = (0.0, 0.0)
    fine = runs[-1]
    for k, s in enumerate(fine.samples):
        values = [getattr(r.samples[k].values, name) for r in runs]
        bar = 3 * max(abs(values[-1] - v) for v in values[:-1])
        diff = abs(float(getattr(av.state_at(s.t), name).value) - float(values[-1]))
        if diff > best[0]:
            best = (diff, bar)
    return best


def closure_row(sf):
    """One CSV row of the figure (doubles): full milestones, semi-analytic ones, differences."""
    av = Avalanche(sf, dps=SEMI_DPS)
    td, ta = float(av.td.value), float(av.ta.value)
    times = [td + f * (ta - td) for f in PROFILE_FRACTIONS]
    runs, m, _ = _solved(sf, None, times)
    row = {names.SF: float(sf), "td_direct": m.td.value, "td_direct_err": m.td.error,
           "dtd": float(av.td.value) - m.td.value, "dtd_err": m.td.error + float(av.td.error)}
    for name in (names.TA, names.SA):
        est, semi = getattr(m, name), getattr(av, name)
        row.update({f"{name}_direct": est.value, f"{name}_direct_err": est.error,
                    f"{name}_semi": float(semi.value), f"d{name}": float(semi.value) - est.value,
                    f"d{name}_err": est.error + float(semi.error)})
    for name in (names.Q, names.H):
        row[f"max_d{name}"], row[f"max_d{name}_err"] = _max_difference(runs, av, name)
    return row


def table_row(sf, dps=TABLE_DPS):
    """Δt_a*, ΔS_a* (closure - full) at ``dps`` digits, printed by the enclosure rule."""
    _, m, av = _solved(sf, dps)
    row = {names.SF: sf}
    digits = []
    for name in (names.TA, names.SA):
        est, semi = getattr(m, name), getattr(av, name)
        diff = semi.value - est.value
        err = est.error + semi.error
        d = meaningful_digits(abs(diff), err)
        printed = enclose(diff, err, d)
        row[f"d{name}"], row[f"d{name}_err"] = printed["value"], printed["error"]
        digits.append(d)
    row["digits"] = min(digits)
    if row["digits"] < TABLE_DIGITS:
        raise CheckFailed(f"closure error at S_f* = {sf}: only {row['digits']} significant "
                          f"digits at {dps} digits (want {TABLE_DIGITS})")
    return row


def compute(run):
    """closure_error.csv, one row per S_f* (progress on stderr), and in a full run the
    closure_error_table.csv of the 25-digit runs."""
    sfs = SF_TABLE if run.quick else SF_FULL
    rows = []
    for k, sf in enumerate(sfs):
        print(f"\rclosure error: S_f={sf} ({k + 1}/{len(sfs)})", end="", file=sys.stderr,
              flush=True)
        rows.append({c: repr(float(v)) for c, v in closure_row(sf).items()})
    print(file=sys.stderr)
    paths = [run.write_csv("closure_error", rows, COLUMNS, LOCAL)]
    if not run.quick:
        table = [table_row(sf) for sf in SF_TABLE]
        paths.append(run.write_csv("closure_error_table", table, TABLE_COLUMNS, LOCAL))
    return paths


def plot(out):
    rows = read_csv(out / "closure_error.csv")
    col = {c: np.array([float(r[c]) for r in rows]) for c in COLUMNS}
    fig, axes = pl.pyplot().subplots(1, 3, figsize=(11, 3.6))
    panels = (("dta", r"(a) $t_a^*$ closure $-$ full", r"$\Delta t_a^*$ (closure $-$ full)"),
              ("dSa", r"(b) $S_a^*$ closure $-$ full", r"$\Delta S_a^*$ (closure $-$ full)"),
              ("max_dq", r"(c) max $|\Delta q^*|$, $|\Delta h^*|$ in detrainment",
               r"largest $|\Delta q^*|$, $|\Delta h^*|$"))
    for ax, (name, title, ylabel) in zip(axes, panels, strict=True):
        ax.errorbar(col[names.SF], col[name], yerr=col[name + "_err"], fmt="o-", ms=3, capsize=2,
                    label=r"$\max|\Delta q^*|$" if name == "max_dq" else None)
        if name == "max_dq":
            ax.errorbar(col[names.SF], col["max_dh"], yerr=col["max_dh_err"], fmt="s--", ms=3,
                        capsize=2, label=r"$\max|\Delta h^*|$")
            ax.legend(frameon=False)
        ax.axhline(0.0, color="k", lw=0.5)
        ax.set_xlabel(r"$S_f^*$")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
    return pl.finish(fig, out, "closure_error", "Closure error of (3.31): semi-analytic (slump, "
                     "exact variant) minus the full problem (spectral solver), with the error "
                     "bars (below 1e-13: not visible)")


main, status = pl.commands("fig_closure_error", "closure error", compute, plot,
                           stem="closure_error", data=("closure_error_table.csv",))

if __name__ == "__main__":
    raise SystemExit(main())
