"""Paper Fig. 6: characteristic times t_e*, t_d*, t_a* against slope brittleness S_f*.

Solid lines: end of entrainment t_e* (3.16) (blue, closed form, all of 1 < S_f* ≤ 5),
onset of detrainment t_d* (green) and arrest t_a* (magenta), finite only for
S_f* > S_c ≈ 1.4976 (critical damping, ``slump.critical``); dashed: the vertical
asymptotes S_f* = 1 (t_e* ~ (S_f* - 1)^{-1/4}) and S_f* = S_c (t_d*, t_a* → ∞).  Exact
variant.

Grid: S_f* - 1 and S_f* - S_c are sampled geometrically so that both divergences are
resolved, plus every 0.05 up to 1.75 and every 0.25 from 1.75 to 5; the full run then
bisects every interval (in S_f*) where the chord of t_d* or t_a* misses the midpoint value
by more than TOL (the curves are plotted as polylines, so this bounds their visible
error), up to REFINE rounds.  It goes to within 1e-4 of S_c (the series sums the pair
λ_1,2 in confluent form there); --quick stays more than 1e-3 away and does not refine.
S_f* = 3 is always sampled.  Source: ``slump.avalanche(sf).te, .td, .ta``.

Command: ``python -m slump.papers.fig6 --out DIR [--quick]``; writes fig6.csv, fig6.png, fig6.pdf.
Runtime: about 40 s (``--quick``: about 5 s) on one core.

fig6.csv columns (units and long names in its provenance line, see :mod:`papers.figdata`):
  sf       S_f*
  te       t_e* (3.16)
  td       t_d* (empty when S_f* ≤ S_c: no detrainment)
  ta       t_a* (inf when S_f* ≤ S_c: arrest only as t* → ∞)
  sf_crit  S_f,crit* = S_c (the same on every row)
"""

import numpy as np
from slump.series.quantities import names

from . import figdata as fd
from . import plotting as pl

COLUMNS = (names.SF, names.TE, names.TD, names.TA, names.SF_CRIT)
SF_MAX = 5
#: largest chord error (in t*) of the plotted t_d*, t_a* polylines; the axis spans 10.
TOL = 0.01
REFINE = 6
#: top of the plotted t* axis; intervals entirely above it are not refined.
T_MAX = 10


def key(x):
    """The S_f* string of a grid point (12 significant digits)."""
    return f"{x:.12g}"


def grid(quick, sc):
    """(S_f* strings below S_c for t_e* only, S_f* strings above S_c for all three times)."""
    n_e, n_d = (12, 5) if quick else (40, 16)
    lo = -3 if quick else -4
    k = np.arange(n_e + 1) / n_e
    below = 1 + 4.0 ** k * 1e-6 ** (1 - k)
    above = sc + 10.0 ** (lo + (np.log10(SF_MAX - sc) - lo) * np.arange(n_d + 1) / n_d)
    if quick:
        above = above[above - sc > 1.5e-3]
    else:
        above = np.concatenate([above, np.arange(31, 35) / 20, np.arange(7, 4 * SF_MAX + 1) / 4])
    closed = sorted({key(s) for s in below if s < sc} | {"1.4"}, key=float)
    full = sorted({key(s) for s in above} | {"3"}, key=float)
    return closed, full


def times_at(sf):
    av = fd.avalanche(sf)
    return fd.value(av.te), fd.value(av.td), fd.value(av.ta)


def refine(points):
    """Bisect (in S_f*) each interval whose chord misses t_d*, t_a* at its midpoint by more
    than TOL, REFINE rounds at most; ``points`` is {S_f* string: (t_e, t_d, t_a)}.  Every
    midpoint evaluated is kept; only the halves of a failed interval are checked again."""
    keys = sorted(points, key=float)
    todo = list(zip(keys, keys[1:]))
    for _ in range(REFINE):
        failed = []
        for a, b in todo:
            if min(points[a][2], points[b][2]) > T_MAX:
                continue
            mid = key((float(a) + float(b)) / 2)
            if mid in (a, b):
                continue
            points[mid] = times_at(mid)
            chord = [(points[a][i] + points[b][i]) / 2 for i in (1, 2)]
            if max(abs(c - v) for c, v in zip(chord, points[mid][1:], strict=True)) > TOL:
                failed += [(a, mid), (mid, b)]
        if not failed:
            break
        todo = failed
    return points


def compute(run):
    sc = fd.critical_slope()
    closed, full = grid(run.quick, sc)
    rows = [{names.SF: sf, names.TE: fd.value(fd.avalanche(sf).te), names.TD: None,
             names.TA: float("inf"), names.SF_CRIT: sc} for sf in closed]
    points = {sf: times_at(sf) for sf in full}
    if not run.quick:
        points = refine(points)
    rows += [{names.SF: sf, names.TE: te, names.TD: td, names.TA: ta, names.SF_CRIT: sc}
             for sf, (te, td, ta) in points.items()]
    rows.sort(key=lambda r: float(r[names.SF]))
    return run.write_csv("fig6", rows, COLUMNS)


def plot(out):
    rows = fd.read_csv(out / "fig6.csv")
    plt = pl.pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 5))
    sf = fd.column(rows, names.SF)
    ax.plot(sf, fd.column(rows, names.TE), color="tab:blue", label=r"$t_e^*$ (entrainment ends)")
    finite = [r for r in rows if r[names.TD] != ""]
    ax.plot(fd.column(finite, names.SF), fd.column(finite, names.TD), color="tab:green",
            label=r"$t_d^*$ (detrainment starts)")
    ax.plot(fd.column(finite, names.SF), fd.column(finite, names.TA), color="m",
            label=r"$t_a^*$ (arrest)")
    sc = float(rows[0][names.SF_CRIT])
    for x in (1, sc):
        ax.axvline(x, color="k", ls=(0, (5, 3)), lw=0.8)
    ax.text(sc, 9.3, rf" $S_{{f,crit}}^* \approx {sc:.4f}$", fontsize=8, va="top")
    ax.set_xlim(0, SF_MAX)
    ax.set_ylim(0, T_MAX)
    ax.set_xlabel(pl.LABELS[names.SF])
    ax.set_ylabel(pl.LABELS[names.T])
    ax.legend(fontsize=8)
    return pl.finish(fig, out, "fig6", "Fig. 6: characteristic times against slope brittleness")


main, status = pl.commands("fig6", "Fig. 6", compute, plot)

if __name__ == "__main__":
    raise SystemExit(main())
