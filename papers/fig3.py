"""Paper Fig. 3: orbits (S*, q*) and hydrographs q*(t*) for S_f* = 1.4, 2.2, 3.0, 3.8, 4.6.

(a,b) entrainment closed forms (3.6)-(3.16), solid for 0 ≤ t* ≤ t_e* and continued
(dashed) to Ŝ' = -1, t* = 2 t_e*, with the domain boundaries S* = 1 and the peak locus
(t_e*, q_e*) short-dashed; (c,d) the bypass series (3.22), (3.26), solid for
t_e* ≤ t* ≤ t_d* (to t* = T_END when overdamped) and continued past t_d* (dashed) to
T_END, with the locus γ* = 0 of the detrainment onsets (S_d*, q_d*), (t_d*, q_d*)
short-dashed; (e,f) the complete solutions, entrainment (blue), bypass (green) and
detrainment (magenta) to arrest.

Command: ``python -m slump.papers.fig3 --out DIR [--quick]``; writes fig3.csv, fig3.png, fig3.pdf.
Runtime: about 13-15 s (``--quick``: about 5 s) on one core.

fig3.csv columns:
  S_f    failure slope S_f* of the curve (or of the locus point)
  stage  entrainment | bypass | detrainment | locus_e (peak (t_e*, S_e* = 1, q_e*)) |
         locus_d (detrainment onset (t_d*, S_d*, q_d*), where γ* = 0)
  valid  1 inside the stage's domain of validity, 0 on a continuation (dashed)
  t      t*;  S  S*;  q  q*
"""

import mpmath
from slump.series.avalanche import critical_point
from slump.symbolic import generated as gen

from .figdata import (
    COLOURS,
    SF_PAPER,
    column,
    figure_main,
    linspace,
    num,
    pyplot,
    read_csv,
    save,
    select,
    solution,
    write_csv,
)

COLUMNS = ("S_f", "stage", "valid", "t", "S", "q")
#: end of the bypass curves (and of the overdamped complete solution).
T_END = 4
#: failure slopes of the γ* = 0 locus (full run; --quick uses the underdamped paper values).
SF_LOCUS = ("1.52", "1.55", "1.6", "1.7", "1.8", "2.0", "2.2", "2.6", "3.0", "3.4", "3.8",
            "4.2", "4.6", "5.0")


def _row(sf, stage, valid, t, S, q):
    return {"S_f": sf, "stage": stage, "valid": int(valid), "t": float(t), "S": float(S),
            "q": float(q)}


def entrainment_rows(sf, n):
    """The closed-form orbit parametrised by Ŝ' = x = cos(πk/n), 1 → -1 (x = 0 exact)."""
    sfm, rows = mpmath.mpf(sf), []
    for k in range(n + 1):
        x = mpmath.mpf(0) if 2 * k == n else mpmath.cos(mpmath.pi * k / n)
        rows.append(_row(sf, "entrainment", x >= 0, gen.t_of_x(mpmath.mp, x, sfm),
                         1 + (sfm - 1) * x, gen.q_of_x(mpmath.mp, x, sfm)))
    return rows


def bypass_rows(sol, n):
    if sol.td is None:
        taus = [(tau, True) for tau in linspace(0, T_END - sol.te, 2 * n)]
    else:
        taus = ([(tau, True) for tau in linspace(0, sol.taud, n)]
                + [(tau, False) for tau in linspace(sol.taud, T_END - sol.te, 2 * n)])
    rows = []
    for tau, valid in taus:
        S, q, _, _ = sol.bypass(tau)
        rows.append(_row(sol.sf, "bypass", valid, sol.te + tau, S, q))
    return rows


def detrainment_rows(sol, n):
    rows = []
    for t in sol.detrainment_times(n):
        S, h, ub, _ = sol.detrainment(t)
        rows.append(_row(sol.sf, "detrainment", True, t, S, h * ub))
    return rows


def compute(out, quick):
    n = 8 if quick else 30
    rows = []
    for sf in SF_PAPER:
        sol = solution(sf)
        rows += entrainment_rows(sf, 2 * n) + bypass_rows(sol, n)
        if sol.td is not None:
            rows += detrainment_rows(sol, n)
    sc = critical_point(15).sf_crit
    for k in range(1, 41):  # the peak locus, closed form
        sf = 1 + mpmath.mpf(k) / 10
        rows.append(_row(mpmath.nstr(sf, 4), "locus_e", True, gen.te(mpmath.mp, sf), 1,
                         gen.qe(mpmath.mp, sf)))
    for sf in (SF_PAPER[1:] if quick else SF_LOCUS):
        assert mpmath.mpf(sf) > sc
        sol = solution(sf)
        rows.append(_row(sf, "locus_d", True, sol.td, sol.Sd, sol.qd))
    return write_csv(out / "fig3.csv", rows, COLUMNS)


def _curves(ax, rows, x, stage, continuation=True, lw=1.2):
    for sf in SF_PAPER:
        sel = select(rows, S_f=sf, stage=stage)
        for valid, style in (("1", "-"), ("0", (0, (8, 4)))):
            part = [r for r in sel if r["valid"] == valid]
            if part and (valid == "1" or continuation):
                ax.plot(column(part, x), column(part, "q"), color=COLOURS[stage],
                        ls=style, lw=lw)
    for sf in SF_PAPER:  # label the curves at their peak
        peak = max(select(rows, S_f=sf, stage="entrainment"), key=lambda r: num(r, "q"))
        if stage == "entrainment" and x == "S":
            ax.annotate(f"{sf}", (num(peak, "S"), num(peak, "q")), fontsize=7,
                        xytext=(2, 2), textcoords="offset points")


def plot(out):
    rows = read_csv(out / "fig3.csv")
    plt = pyplot()
    fig, ax = plt.subplots(3, 2, figsize=(10, 11))
    short = (0, (2, 2))
    locus_e, locus_d = select(rows, stage="locus_e"), select(rows, stage="locus_d")
    # (a,b) entrainment and its continuation
    _curves(ax[0, 0], rows, "S", "entrainment")
    ax[0, 0].axvline(1, color="k", ls=short, lw=0.8)
    _curves(ax[0, 1], rows, "t", "entrainment")
    ax[0, 1].plot(column(locus_e, "t"), column(locus_e, "q"), "k", ls=short, lw=0.8)
    # (c,d) bypass and its continuation past t_d*
    _curves(ax[1, 0], rows, "S", "bypass")
    _curves(ax[1, 1], rows, "t", "bypass")
    for a, x in ((ax[1, 0], "S"), (ax[1, 1], "t")):
        a.plot(column(locus_d, x), column(locus_d, "q"), color=COLOURS["bypass"], ls=short,
               lw=0.9)
    # (e,f) the complete solutions
    for stage in ("entrainment", "bypass", "detrainment"):
        _curves(ax[2, 0], rows, "S", stage, continuation=False)
        _curves(ax[2, 1], rows, "t", stage, continuation=False)
    for a in ax[:, 0]:
        a.axhline(0, color="k", lw=0.5)
        a.axvline(0, color="k", lw=0.5)
        a.set_xlabel("S*")
        a.set_ylabel("q*")
        a.set_xlim(-3, 5)
    for a in ax[:, 1]:
        a.axhline(0, color="k", lw=0.5)
        a.set_xlabel("t*")
        a.set_ylabel("q*")
        a.set_xlim(0, T_END)
    for a, label in zip(ax.flat, "abcdef", strict=True):
        a.set_title(f"({label})", loc="left")
    return save(fig, out, "fig3")


def main(argv=None):
    return figure_main("Fig. 3", compute, plot, argv)


if __name__ == "__main__":
    raise SystemExit(main())
