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

fig11.csv columns: case, D_mm, colour, eta (y/h_e), y_mm, u_mm_s, y_over_H, u_over_U.
"""

import numpy as np

from . import drums
from . import figdata as fd
from .printed import TABLE4, TABLE4_CHI, TABLE4_SF


def scales(row):
    """H (mm) and U (mm/s) of a Table 4 row."""
    sc = drums.scales(row, TABLE4_CHI, drums.slope_scale(row, row["theta_f"], TABLE4_SF))
    return float(sc.H.value), float(sc.U.value)


def compute(out, quick):
    av = fd.avalanche(TABLE4_SF)
    etas = np.linspace(0, 1, 11 if quick else 101)
    he = fd.value(av.he)
    u_star = av.profile(etas, fd.value(av.te)).u
    rows = []
    for case, row in TABLE4.items():
        H, U = scales(row)
        rows += [{"case": case, "D_mm": float(row["D"]), "colour": row["colour"], "eta": e,
                  "y_mm": e * he * H, "u_mm_s": u * U, "y_over_H": e * he, "u_over_U": u}
                 for e, u in zip(etas, u_star, strict=True)]
    return fd.write_csv(out / "fig11.csv", rows)


def plot(out):
    rows = fd.read_csv(out / "fig11.csv")
    fig, ax = fd.pyplot().subplots(1, 2, figsize=(10, 4.6))
    cols = ("y_mm", "u_mm_s", "y_over_H", "u_over_U", "D_mm")
    colour = {r["case"]: r["colour"] for r in rows}
    styles = ("-", (0, (6, 3)), (0, (2, 2)))
    for (case, c), ls in zip(fd.groups(rows, "case", cols).items(), styles, strict=True):
        label = f"D = {c['D_mm'][0]:g} mm"
        ax[0].plot(c["u_mm_s"], c["y_mm"], color=colour[case], label=label)
        ax[1].plot(c["u_over_U"], c["y_over_H"], color=colour[case], ls=ls, lw=1.6,
                   label=label)
    ax[0].set_xlabel(r"$u$ (mm/s)")
    ax[0].set_ylabel(r"depth below the surface $y$ (mm)")
    ax[1].set_xlabel(r"$u/U$")
    ax[1].set_ylabel(r"$y/H$,  $H = (\chi D L \cos\theta_c)^{1/2}$ (2.29)")
    for a in ax:
        a.invert_yaxis()
        a.set_xlim(left=0)
        a.legend(fontsize=8)
    fd.letters(ax)
    fd.title(fig, r"Fig. 11: velocity profiles at peak flow rate, cases 3a-c ($S_f^*$ = 2.70, "
             r"$\chi$ = 0.95): (a) dimensional, (b) in the scales (2.29), (2.31)")
    return fd.save(fig, out, "fig11")


def main(argv=None):
    return fd.figure_main("Fig. 11", compute, plot, argv)


def status(out):
    """The one-line summary of the main job."""
    return fd.figure_status("fig11")


if __name__ == "__main__":
    raise SystemExit(main())
