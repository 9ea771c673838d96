"""Paper Fig. 6: characteristic times t_e*, t_d*, t_a* against slope brittleness S_f*.

Solid lines: end of entrainment t_e* (3.16) (blue, closed form, all of 1 < S_f* ≤ 5),
onset of detrainment t_d* (green) and arrest t_a* (magenta), finite only for
S_f* > S_c ≈ 1.4976 (critical damping, computed by ``eigen.critical``); dashed: the
vertical asymptotes S_f* = 1 (t_e* ~ (S_f* - 1)^{-1/4}) and S_f* = S_c (t_d*, t_a* → ∞).
S_f* - 1 and S_f* - S_c are sampled geometrically so that both divergences are resolved
(the full run adds 1.55, 1.6, 1.65, 1.7 and every 0.25 from 1.75 to 5).  The full run
goes to within 1e-4 of S_c (where the series sums the pair λ_1,2 in confluent form; at
1e-5 the library's dps = 15 detrainment integrator overflows, see the report); --quick
stays more than 1e-3 away.  S_f* = 3 is always sampled.

Command: ``python -m slump.papers.fig6 --out DIR [--quick]``; writes fig6.csv, fig6.png, fig6.pdf.
Runtime: about 15 s (``--quick``: about 4-5 s) on one core.

fig6.csv columns:
  S_f   S_f*
  t_e   t_e* (3.16)
  t_d   t_d* (empty when S_f* ≤ S_c: no detrainment)
  t_a   t_a* (inf when S_f* ≤ S_c: arrest only as t* → ∞)
  S_c   S_f,crit* (the same on every row)
"""

import mpmath
from slump.series.avalanche import critical_point
from slump.symbolic import generated as gen

from .figdata import column, figure_main, pyplot, read_csv, save, solution, write_csv

COLUMNS = ("S_f", "t_e", "t_d", "t_a", "S_c")
SF_MAX = 5


def grid(quick):
    """(S_f* strings for t_e* only, S_f* strings above S_c for all three times)."""
    sc = critical_point(15).sf_crit
    n_e, n_d = (12, 5) if quick else (40, 16)
    lo = -3 if quick else -4
    # S_f* - 1 from 1e-6 to 4 and S_f* - S_c from 10^lo to 5 - S_c, geometric
    below = [1 + mpmath.mpf(4) ** (k / mpmath.mpf(n_e)) * mpmath.mpf("1e-6") ** (1 - k / n_e)
             for k in range(n_e + 1)]
    span = mpmath.log10(SF_MAX - sc)
    above = [sc + mpmath.mpf(10) ** (lo + (span - lo) * mpmath.mpf(k) / n_d)
             for k in range(n_d + 1)]
    if quick:
        above = [s for s in above if s - sc > mpmath.mpf("1.5e-3")]
    else:  # and every 0.05 up to 1.75, every 0.25 from 1.75 to 5
        above += [mpmath.mpf(k) / 20 for k in range(31, 35)]
        above += [mpmath.mpf(k) / 4 for k in range(7, 4 * SF_MAX + 1)]
    closed = sorted({mpmath.nstr(s, 8) for s in below if s < sc} | {"1.4"}, key=float)
    full = sorted({mpmath.nstr(s, 12) for s in above} | {"3"}, key=float)
    return closed, full, sc


def compute(out, quick):
    closed, full, sc = grid(quick)
    rows = []
    for sf in closed:
        s = mpmath.mpf(sf)
        rows.append({"S_f": sf, "t_e": float(gen.te(mpmath.mp, s)), "t_d": None,
                     "t_a": float("inf"), "S_c": float(sc)})
    for sf in full:
        sol = solution(sf)
        rows.append({"S_f": sf, "t_e": float(sol.te), "t_d": float(sol.td),
                     "t_a": float(sol.ta), "S_c": float(sc)})
    rows.sort(key=lambda r: float(r["S_f"]))
    return write_csv(out / "fig6.csv", rows, COLUMNS)


def plot(out):
    rows = read_csv(out / "fig6.csv")
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    sf = column(rows, "S_f")
    ax.plot(sf, column(rows, "t_e"), color="tab:blue", label="t_e* (entrainment ends)")
    finite = [r for r in rows if r["t_d"] != ""]
    ax.plot(column(finite, "S_f"), column(finite, "t_d"), color="tab:green",
            label="t_d* (detrainment starts)")
    ax.plot(column(finite, "S_f"), column(finite, "t_a"), color="m", label="t_a* (arrest)")
    sc = float(rows[0]["S_c"])
    for x in (1, sc):
        ax.axvline(x, color="k", ls=(0, (5, 3)), lw=0.8)
    ax.text(sc, 9.3, f" S_c ≈ {sc:.4f}", fontsize=8, va="top")
    ax.set_xlim(0, SF_MAX)
    ax.set_ylim(0, 10)
    ax.set_xlabel("S_f*")
    ax.set_ylabel("t*")
    ax.legend(fontsize=8)
    return save(fig, out, "fig6")


def main(argv=None):
    return figure_main("Fig. 6", compute, plot, argv)


if __name__ == "__main__":
    raise SystemExit(main())
