"""Paper Fig. 11: velocity profiles at peak flow rate for D = 2.5, 4 and 6 mm (cases 3a-c).

(a) dimensional u(y) (mm/s against depth below the surface, mm) at t_e: the model's peak
profile u*(η, t_e*) (the Bagnold profile (3.2) at h_e*, S_f* = 2.70) scaled by U and H
((2.29), (2.31); χ = 0.95, the printed θ_c and θ_f of Table 4, g = 9.81 m/s²);
(b) the same profiles in the variables of (2.32), u/U against y/H.  (b) is the test of the
scaling (2.29) in §5.2: if H = (χ D L cos θ_c)^{1/2} is the right depth scale, profiles of
the three grain sizes collapse in these variables (the model's do exactly, since S_f* is
common; the simulated ones closely, per the paper).  No DEM points are shipped; only the
model is drawn.  Colours as in the paper: D = 2.5 mm magenta, 4 mm blue, 6 mm green.
Exact variant (the peak state does not depend on the variant).

Source: ``slump.avalanche("2.70").profile(eta, t_e*)`` and ``.he``; H, U from
``series.physical.dimensional.scales``.  Computation writes fig11.csv; plotting reads it.

Command: ``python -m slump.papers.fig11 --out DIR [--quick]``.
Runtime: about 2 s.

fig11.csv columns: case, D_mm, colour, eta (y/h_e), y_mm, u_mm_s, y (y* = y/H), u
(u* = u/U); units and long names in its provenance line (:mod:`papers.figdata`).
"""

import numpy as np
from slump.series.quantities import names

from . import drums
from . import figdata as fd
from . import plotting as pl
from .printed import TABLE4, TABLE4_CHI, TABLE4_SF

#: the columns the vocabulary does not name.
LOCAL = {"case": ("", "test case of Table 4"), "D_mm": ("mm", "grain diameter D"),
         "colour": ("", "matplotlib colour of the case"),
         "y_mm": ("mm", "depth below the free surface y"), "u_mm_s": ("mm/s", "velocity u")}


def scales(row):
    """H (mm) and U (mm/s) of a Table 4 row."""
    sc = drums.scales(row, TABLE4_CHI, drums.slope_scale(row, row["theta_f"], TABLE4_SF))
    return float(sc.H.value), float(sc.U.value)


def compute(run):
    av = fd.avalanche(TABLE4_SF)
    etas = np.linspace(0, 1, 11 if run.quick else 101)
    he = fd.value(av.he)
    u_star = av.profile(etas, fd.value(av.te)).u
    rows = []
    for case, row in TABLE4.items():
        H, U = scales(row)
        rows += [{"case": case, "D_mm": float(row["D"]), "colour": row["colour"], names.ETA: e,
                  "y_mm": e * he * H, "u_mm_s": u * U, names.Y: e * he, names.U: u}
                 for e, u in zip(etas, u_star, strict=True)]
    return run.write_csv("fig11", rows, local=LOCAL)


def plot(out):
    rows = fd.read_csv(out / "fig11.csv")
    fig, ax = pl.pyplot().subplots(1, 2, figsize=(10, 4.6))
    cols = ("y_mm", "u_mm_s", names.Y, names.U, "D_mm")
    colour = {r["case"]: r["colour"] for r in rows}
    styles = ("-", (0, (6, 3)), (0, (2, 2)))
    for (case, c), ls in zip(fd.groups(rows, "case", cols).items(), styles, strict=True):
        label = f"D = {c['D_mm'][0]:g} mm"
        ax[0].plot(c["u_mm_s"], c["y_mm"], color=colour[case], label=label)
        ax[1].plot(c[names.U], c[names.Y], color=colour[case], ls=ls, lw=1.6,
                   label=label)
    ax[0].set_xlabel(r"$u$ (mm/s)")
    ax[0].set_ylabel(r"depth below the surface $y$ (mm)")
    ax[1].set_xlabel(r"$u/U$")
    ax[1].set_ylabel(r"$y/H$,  $H = (\chi D L \cos\theta_c)^{1/2}$ (2.29)")
    for a in ax:
        a.invert_yaxis()
        a.set_xlim(left=0)
        a.legend(fontsize=8)
    return pl.finish(fig, out, "fig11", r"Fig. 11: velocity profiles at peak flow rate, cases 3a-c "
                     r"($S_f^*$ = 2.70, $\chi$ = 0.95): (a) dimensional, (b) in the scales "
                     "(2.29), (2.31)", ax)


main, status = pl.commands("fig11", "Fig. 11", compute, plot)

if __name__ == "__main__":
    raise SystemExit(main())
