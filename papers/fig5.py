"""Paper Fig. 5: h*, γ*, surface velocity and S* against t* for S_f* = 1.4 and 3.

(a) flowing layer thickness h*; (b) basal shear rate γ*; (c) surface velocity ũ*;
(d) surface inclination S*.  S_f* = 1.4 (overdamped, long dashes) has entrainment and an
endless bypass (drawn to T_END); S_f* = 3 (underdamped, solid) entrainment, bypass and
detrainment to arrest at t_a*, then rest at S_a*.  Short blue dashes: the response for
a channel of frozen inclination S* = S_f* (Capart 2023), h* = (3(S_f*-1)t*/2)^{2/3},
γ* = h*^{1/2}, ũ* = (S_f*-1) t*, from (3.2) and (3.4) with S* held at S_f*.  Exact variant.

Source: ``slump.avalanche(...).sample(times)`` for every stage; the frozen-slope lines are
the closed forms above.

Command: ``python -m slump.papers.fig5 --out DIR [--quick]``; writes fig5.csv, fig5.png, fig5.pdf.
Runtime: about 8 s (``--quick``: about 3 s) on one core.

fig5.csv columns (units and long names in its provenance line, see :mod:`papers.figdata`):
  sf         failure slope S_f*
  stage      entrainment | bypass | detrainment | rest | frozen (the frozen-slope response)
  t          t*
  h          h*;  gamma_b  basal shear rate γ*;  u_s  surface velocity ũ* = u*(y* = 0);  S  S*
"""

import numpy as np
from slump.series.quantities import names

from . import figdata as fd
from . import plotting as pl

COLUMNS = (names.SF, names.STAGE, names.T, names.H, names.GAMMA_B, names.U_S, names.S)
SF = ("1.4", "3.0")
T_END = 4


def rows_for(sf, n):
    av = fd.avalanche(sf)
    ts = fd.times(av, n, t_end=T_END)
    if av.td is not None:
        ts += [fd.value(av.ta), T_END]
    s = av.sample(ts)
    rows = [{names.SF: sf, names.STAGE: st, names.T: t, names.H: h, names.GAMMA_B: g,
             names.U_S: u, names.S: S}
            for st, t, h, g, u, S in zip(s.stage, s.t, s.h, s.gamma_b, s.u_s, s.S,
                                         strict=True)]
    # each stage's curve ends where the next one starts: t_e*, t_d* and the arrest t_a*
    te, td, ta = fd.value(av.te), fd.value(av.td), fd.value(av.ta)
    for t, stage in ((te, "bypass"), (td, "detrainment"), (ta, "detrainment")):
        if t is not None and t < T_END:
            at = next(r for r in rows if r[names.T] == t)
            rows.append({**at, names.STAGE: stage})
    sfm = float(sf)
    for t in np.linspace(0, 1.5 * te, n + 1):
        h = (3 * (sfm - 1) * t / 2) ** (2 / 3)
        rows.append({names.SF: sf, names.STAGE: "frozen", names.T: t, names.H: h,
                     names.GAMMA_B: np.sqrt(h), names.U_S: (sfm - 1) * t, names.S: sfm})
    return sorted(rows, key=lambda r: (r[names.STAGE], r[names.T]))


def compute(run):
    n = 8 if run.quick else 40
    rows = [r for sf in SF for r in rows_for(sf, n)]
    return run.write_csv("fig5", rows, COLUMNS)


def plot(out):
    rows = fd.read_csv(out / "fig5.csv")
    plt = pl.pyplot()
    fig, ax = plt.subplots(2, 2, figsize=(10, 7.4))
    keys = (names.H, names.GAMMA_B, names.U_S, names.S)
    for a, key in zip(ax.flat, keys, strict=True):
        for sf, style in zip(SF, ((0, (8, 4)), "-"), strict=True):
            for stage in ("entrainment", "bypass", "detrainment", "rest", "frozen"):
                sel = fd.select(rows, sf=sf, stage=stage)
                if not sel or (stage == "frozen" and key == names.S):
                    continue
                colour = pl.COLOURS["entrainment" if stage == "frozen" else stage]
                ls = {"rest": (0, (3, 2)), "frozen": (0, (2, 2))}.get(stage, style)
                a.plot(fd.column(sel, names.T), fd.column(sel, key), color=colour, ls=ls,
                       lw=0.9 if stage == "frozen" else 1.3,
                       label=rf"$S_f^*$ = {float(sf):g}" if stage == "bypass" else None)
        a.set_xlim(0, T_END)
        a.set_xlabel(pl.LABELS[names.T])
        a.set_ylabel(pl.LABELS[key])
    ax[1, 1].axhline(0, color="k", ls=(0, (3, 2)), lw=0.8)
    ax[0, 0].set_ylim(0, 1.6)
    ax[0, 1].set_ylim(0, 1.3)
    ax[1, 0].set_ylim(0, 1.2)
    ax[0, 0].legend(fontsize=8)
    return pl.finish(fig, out, "fig5", r"Fig. 5: time-evolving variables, overdamped "
                     r"($S_f^*$ = 1.4, long dashes) and underdamped ($S_f^*$ = 3, solid)", ax.flat)


main, status = pl.commands("fig5", "Fig. 5", compute, plot)

if __name__ == "__main__":
    raise SystemExit(main())
