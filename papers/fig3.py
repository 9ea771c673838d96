"""Paper Fig. 3: orbits (S*, q*) and hydrographs q*(t*) for S_f* = 1.4, 2.2, 3.0, 3.8, 4.6.

(a,b) entrainment closed forms (3.6)-(3.16), solid for 0 ≤ t* ≤ t_e* and continued
(dashed) to Ŝ' = -1, t* = 2 t_e*, with the domain boundary S* = 1 and the peak locus
(t_e*, q_e*) short-dashed; (c,d) the bypass series (3.22), (3.26), solid for
t_e* ≤ t* ≤ t_d* (to t* = T_END when overdamped) and continued past t_d* (dashed) to
T_END, with the locus γ* = 0 of the detrainment onsets (S_d*, q_d*), (t_d*, q_d*)
short-dashed; (e,f) the complete solutions, entrainment (blue), bypass (green) and
detrainment (magenta) to arrest.  Exact variant.

Sources: the solid curves of every stage are ``slump.avalanche(...).sample(times)``; the
dashed continuations, which no stage of the solution covers, are the paper's formulas
(:func:`papers.figdata.entrainment_orbit`; :func:`papers.modal.continued` on
``slump.roots``).

Command: ``python -m slump.papers.fig3 --out DIR [--quick]``; writes fig3.csv, fig3.png, fig3.pdf.
Runtime: about 40 s (``--quick``: about 10 s) on one core.

fig3.csv columns (units and long names in its provenance line, see :mod:`papers.figdata`):
  sf     failure slope S_f* of the curve (or of the locus point)
  stage  entrainment | bypass | detrainment | locus_e (peak (t_e*, S_e* = 1, q_e*)) |
         locus_d (detrainment onset (t_d*, S_d*, q_d*), where γ* = 0)
  valid  1 inside the stage's domain of validity, 0 on a continuation (dashed)
  t      t*;  S  S*;  q  q*
"""

import numpy as np
from slump.series.quantities import names

from . import figdata as fd
from . import modal
from . import plotting as pl

COLUMNS = (names.SF, names.STAGE, "valid", names.T, names.S, names.Q)
#: the columns the vocabulary does not name.
LOCAL = {"valid": (names.DIMENSIONLESS,
                   "1 inside the stage's domain of validity, 0 on a continuation")}
#: end of the bypass curves (and of the overdamped complete solution).
T_END = 4
#: failure slopes of the γ* = 0 locus (full run; --quick uses the underdamped paper values).
SF_LOCUS = ("1.52", "1.55", "1.6", "1.7", "1.8", "2.0", "2.2", "2.6", "3.0", "3.4", "3.8",
            "4.2", "4.6", "5.0")


def _row(sf, stage, valid, t, S, q):
    return {names.SF: sf, names.STAGE: stage, "valid": int(valid), names.T: float(t),
            names.S: float(S), names.Q: float(q)}


def entrainment_rows(sf, n):
    """The closed-form orbit from Ŝ' = 1 to -1; valid (solid) while Ŝ' ≥ 0."""
    return [_row(sf, "entrainment", k <= n // 2, t, S, q)
            for k, (t, S, q) in enumerate(fd.entrainment_orbit(sf, 2 * (n // 2)))]


def bypass_rows(sf, n):
    """The bypass stage from the API (t_e* to t_d*, or to T_END), then the series
    continued past t_d* (dashed)."""
    av = fd.avalanche(sf)
    te, td = fd.value(av.te), fd.value(av.td)
    valid = np.linspace(te, T_END if td is None else td, (2 if td is None else 1) * n + 1)
    s = av.sample(valid)
    rows = [_row(sf, "bypass", True, t, S, q) for t, S, q in zip(s.t, s.S, s.q, strict=True)]
    if td is not None:
        later = np.linspace(td, T_END, 2 * n + 1)
        cont = modal.continued(sf, [t - te for t in later])
        rows += [_row(sf, "bypass", False, t, S, q)
                 for t, (S, q) in zip(later, cont, strict=True)]
    return rows


def detrainment_rows(sf, n):
    """Detrainment from t_d* to arrest (the last row is the rest state at t_a*)."""
    av = fd.avalanche(sf)
    ts = [t for t in fd.times(av, n) if t >= fd.value(av.td)] + [fd.value(av.ta)]
    s = av.sample(ts)
    return [_row(sf, "detrainment", True, t, S, q) for t, S, q in zip(s.t, s.S, s.q,
                                                                      strict=True)]


def compute(run):
    n = 8 if run.quick else 30
    rows = []
    for sf in fd.SF_PAPER:
        rows += entrainment_rows(sf, 2 * n) + bypass_rows(sf, n)
        if fd.avalanche(sf).td is not None:
            rows += detrainment_rows(sf, n)
    for k in range(1, 41):  # the peak locus, closed form
        sf = f"{1 + k / 10:.1f}"
        av = fd.avalanche(sf)
        rows.append(_row(sf, "locus_e", True, fd.value(av.te), 1, fd.value(av.qe)))
    sc = fd.critical_slope()
    for sf in (fd.SF_PAPER[1:] if run.quick else SF_LOCUS):
        assert float(sf) > sc
        av = fd.avalanche(sf)
        rows.append(_row(sf, "locus_d", True, fd.value(av.td), fd.value(av.Sd), fd.value(av.qd)))
    return run.write_csv("fig3", rows, COLUMNS, LOCAL)


def _curves(ax, rows, x, stage, continuation=True, lw=1.2):
    for sf in fd.SF_PAPER:
        sel = fd.select(rows, sf=sf, stage=stage)
        for valid, style in (("1", "-"), ("0", (0, (8, 4)))):
            part = [r for r in sel if r["valid"] == valid]
            if part and (valid == "1" or continuation):
                ax.plot(fd.column(part, x), fd.column(part, names.Q), color=pl.COLOURS[stage],
                        ls=style, lw=lw)
    if stage == "entrainment" and x == names.S:  # label the curves at their peak
        for sf in fd.SF_PAPER:
            peak = max(fd.select(rows, sf=sf, stage="entrainment"),
                       key=lambda r: fd.num(r, names.Q))
            ax.annotate(rf"$S_f^*={sf}$", (fd.num(peak, names.S), fd.num(peak, names.Q)),
                        fontsize=7, xytext=(2, 2), textcoords="offset points")


def plot(out):
    rows = fd.read_csv(out / "fig3.csv")
    plt = pl.pyplot()
    fig, ax = plt.subplots(3, 2, figsize=(10, 11.5))
    short = (0, (2, 2))
    locus_e, locus_d = fd.select(rows, stage="locus_e"), fd.select(rows, stage="locus_d")
    _curves(ax[0, 0], rows, names.S, "entrainment")
    ax[0, 0].axvline(1, color="k", ls=short, lw=0.8)
    _curves(ax[0, 1], rows, names.T, "entrainment")
    ax[0, 1].plot(fd.column(locus_e, names.T), fd.column(locus_e, names.Q), "k", ls=short, lw=0.8)
    _curves(ax[1, 0], rows, names.S, "bypass")
    _curves(ax[1, 1], rows, names.T, "bypass")
    for a, x in ((ax[1, 0], names.S), (ax[1, 1], names.T)):
        a.plot(fd.column(locus_d, x), fd.column(locus_d, names.Q), color=pl.COLOURS["bypass"],
               ls=short, lw=0.9)
    for stage in ("entrainment", "bypass", "detrainment"):
        _curves(ax[2, 0], rows, names.S, stage, continuation=False)
        _curves(ax[2, 1], rows, names.T, stage, continuation=False)
    for a in ax[:, 0]:
        a.axhline(0, color="k", lw=0.5)
        a.axvline(0, color="k", lw=0.5)
        a.set_xlabel(pl.LABELS[names.S])
        a.set_ylabel(pl.LABELS[names.Q])
        a.set_xlim(-3, 5)
    for a in ax[:, 1]:
        a.axhline(0, color="k", lw=0.5)
        a.set_xlabel(pl.LABELS[names.T])
        a.set_ylabel(pl.LABELS[names.Q])
        a.set_xlim(0, T_END)
    return pl.finish(fig, out, "fig3", r"Fig. 3: orbits and hydrographs by stage, $S_f^*$ = 1.4, "
                     "2.2, 3.0, 3.8, 4.6 (dashed: continuations beyond each stage)", ax.flat)


main, status = pl.commands("fig3", "Fig. 3", compute, plot)

if __name__ == "__main__":
    raise SystemExit(main())
