"""Paper Fig. 11: velocity profiles at peak flow rate for D = 2.5, 4 and 6 mm (cases 3a-c).

(a) dimensional u(y) (mm/s vs mm below the surface) from the Bagnold profile (3.2) at
h_e* (3.7), scaled by U, H (2.29), (2.31) with the Table 4 parameters; (b) the same
profiles normalised, u/u_surface vs y/h_e, which collapse onto one Bagnold curve (the
scaling (2.29) test of §5.2).  No DEM points are shipped; only the model is drawn.
Computation writes fig11.csv; plotting reads it.

Command: ``python -m slump.papers.fig11 --out DIR [--quick]``.
Runtime: under a second (closed forms only).
"""

import dataclasses
from pathlib import Path

from slump.series import scenes

from .fig9 import groups
from .figdata import figure_main, pyplot, read_csv, save, write_csv

SCENES = Path(__file__).with_name("scenes")
CASES = (("case3a", "table4"), ("case3b", None), ("case3c", None))


def compute(out, quick):
    rows = []
    for case, variant in CASES:
        scene = dataclasses.replace(scenes.load(SCENES / f"{case}.toml", variant),
                                    samples=11 if quick else 101)
        prof = scenes.run(scene)["velocity_profile_at_peak"]
        y, u = prof.column("y"), prof.column("u")
        rows += [{"case": case, "D_mm": float(scene.drum.D), "y_mm": a, "u_mm_s": b,
                  "y_over_h": a / y[-1], "u_over_us": b / u[0]} for a, b in zip(y, u,
                                                                               strict=True)]
    write_csv(out / "fig11.csv", rows)


def plot(out):
    rows = read_csv(out / "fig11.csv")
    fig, ax = pyplot().subplots(1, 2, figsize=(9, 4))
    cols = ("y_mm", "u_mm_s", "y_over_h", "u_over_us", "D_mm")
    for c in groups(rows, "case", cols).values():
        ax[0].plot(c["u_mm_s"], -c["y_mm"], label=f"D = {c['D_mm'][0]:g} mm")
        ax[1].plot(c["u_over_us"], -c["y_over_h"])
    ax[0].set_xlabel("u (mm/s)")
    ax[0].set_ylabel("-y (mm)")
    ax[1].set_xlabel("u / u_surface")
    ax[1].set_ylabel("-y / h_e")
    ax[0].legend()
    save(fig, out, "fig11")


def main(argv=None):
    return figure_main("Fig. 11", compute, plot, argv)


if __name__ == "__main__":
    raise SystemExit(main())
