"""Paper Fig. 9: predicted relations against slope brittleness S_f*, with Table 3's data.

(a) the (5.7) group (dθ̄/dt)_e (t_e - t_f)/(θ̄_f - θ_c) = -t̂_e (S_f* - 1)/S_f* (the corrected
form, see docs/reproduction.md §2); (b) Θ_a = S_a*(S_f*)/S_f* (5.8); (c) t_e* (dashed,
circles) and t_a* (solid, plus signs) (5.9), with the printed durations divided by T
(2.30).  Data points: Table 3 (papers.printed), S_f* = 1/Θ_e, coloured by source as in the
paper: Fischer et al. (2008) blue, Balmforth & McElwaine (2018) magenta, Kasper et al.
(2021) green.  Exact variant.  Computation writes fig9.csv (model) and fig9_data.csv
(paper points); plotting reads them only.

Source: ``slump.avalanche(sf).te, .ta, .Sa``; T from ``series.physical.dimensional.scales``.

Command: ``python -m slump.papers.fig9 --out DIR [--quick]``.
Runtime: --quick about 5 s (the three case values of S_f*); full about 20 s (31 values of
S_f* in [2, 5]).

fig9.csv columns: sf, rate_group ((5.7) corrected), Theta_a, te, ta.
fig9_data.csv columns: case, source, colour, sf, rate_group, Theta_a, te, ta (te, ta: the
printed durations over T).  Units and long names: each file's provenance line
(:mod:`papers.figdata`).
"""

from fractions import Fraction

import numpy as np
from slump.series.quantities import names

from . import drums
from . import figdata as fd
from . import plotting as pl
from .printed import TABLE3, TABLE3_CHI
from .table3 import rate_group

#: the columns the vocabulary does not name.
LOCAL = {"rate_group": (names.DIMENSIONLESS,
                        "(dθ/dt)_e (t_e − t_f)/(θ_f − θ_c), (5.7) corrected"),
         "Theta_a": (names.DIMENSIONLESS, "arrest correlation Θ_a = S_a*/S_f* (5.8)"),
         "case": ("", "test case of Table 3"), "source": ("", "source of the data"),
         "colour": ("", "matplotlib colour of the source")}


def _model_row(sf):
    av = fd.avalanche(sf)
    return {names.SF: float(Fraction(sf)), "rate_group": rate_group(Fraction(sf)),
            "Theta_a": fd.value(av.Sa) / float(Fraction(sf)), names.TE: fd.value(av.te),
            names.TA: fd.value(av.ta)}


def time_scale(row):
    """T (s) of (2.30) for a Table 3 row (T does not depend on S_e)."""
    return float(drums.scales(row, TABLE3_CHI, 1).T.value)


def _data_row(case):
    row = TABLE3[case]
    T = time_scale(row)
    dtheta = float(row["theta_f"]) - float(row["theta_c"])
    return {"case": case, "source": row["source"], "colour": row["colour"],
            names.SF: 1 / float(row["Theta_e"]),
            "rate_group": float(row["rate_e"]) * float(row["te_tf"]) / dtheta,
            "Theta_a": float(row["Theta_a"]), names.TE: float(row["te_tf"]) / T,
            names.TA: float(row["ta_tf"]) / T}


def _case_slope(case):
    """S_f* = 1/Θ_e, exactly (a Fraction)."""
    return 1 / Fraction(TABLE3[case]["Theta_e"])


def compute(run):
    data = [_data_row(c) for c in TABLE3]
    grid = ([_case_slope(c) for c in TABLE3] if run.quick
            else [f"{2 + k / 10:.1f}" for k in range(31)])
    model = sorted((_model_row(sf) for sf in grid), key=lambda r: r[names.SF])
    return (run.write_csv("fig9", model, local=LOCAL),
            run.write_csv("fig9_data", data, local=LOCAL))


def plot(out):
    plt = pl.pyplot()
    model, data = fd.read_csv(out / "fig9.csv"), fd.read_csv(out / "fig9_data.csv")
    col = lambda rows, k: np.array([float(r[k]) for r in rows])  # noqa: E731
    fig, ax = plt.subplots(1, 3, figsize=(13, 4.3))
    panels = ((ax[0], "rate_group",
               r"$(d\bar\theta/dt)_e\,(t_e-t_f)\,/\,(\bar\theta_f-\theta_c)$"),
              (ax[1], "Theta_a", r"$\Theta_a$"))
    for a, key, label in panels:
        a.plot(col(model, names.SF), col(model, key), "k-", lw=1.2, label="model")
        for d in data:
            a.plot(float(d[names.SF]), float(d[key]), "o", color=d["colour"], label=d["source"])
        a.set_xlabel(pl.LABELS[names.SF])
        a.set_ylabel(label)
    ax[2].plot(col(model, names.SF), col(model, names.TE), "k--", lw=1.2, label=r"model $t_e^*$")
    ax[2].plot(col(model, names.SF), col(model, names.TA), "k-", lw=1.2, label=r"model $t_a^*$")
    for d in data:
        ax[2].plot(float(d[names.SF]), float(d[names.TE]), "o", color=d["colour"], mfc="none")
        ax[2].plot(float(d[names.SF]), float(d[names.TA]), "+", color=d["colour"], ms=9, mew=1.5)
    ax[2].set_xlabel(pl.LABELS[names.SF])
    ax[2].set_ylabel(r"$t^*$:  $(t_e-t_f)/T$ (circles),  $(t_a-t_f)/T$ (plus)")
    ax[0].legend(fontsize=7, loc="upper right")
    ax[2].legend(fontsize=7)
    return pl.finish(fig, out, "fig9", "Fig. 9: predicted relations against slope brittleness "
                     "with the data of Table 3 (points, coloured by source)", ax)


main, status = pl.commands("fig9", "Fig. 9", compute, plot, data=("fig9_data.csv",))

if __name__ == "__main__":
    raise SystemExit(main())
