"""Paper Fig. 10: predicted evolution curves of test cases 1, 2, 3a and of two events.

(a-c) the normalised inclination Φ = (θ - θ_a)/(θ_f - θ_a), the normalised rate
(dθ/dt)/|dθ/dt|_e and their orbit, against (t - t_f)/(t_e - t_f) as in §5.2 (no master
curve data are shipped, so only the model lines are drawn); (d-f) dimensional θ(t),
dθ/dt and orbit for the two events of Fischer et al. (2008) with θ_f = 25.64 and
24.70 deg (case 1 parameters otherwise).  Colours as in the paper: Fischer et al. blue
(events blue and cyan), Balmforth & McElwaine magenta, Kasper et al. green.  Exact variant.

Sources: S*(t*), q*(t*) from ``slump.avalanche(sf).sample(times)`` (S_f* = 1/Θ_e); θ from
tan θ = tan θ_c + S_e S* ((2.22), (2.32d)) with S_e from θ_f ((2.37) inverted) and
t - t_f = T t* with T of (2.30) (``series.physical.dimensional``); the rate is the analytic
derivative of that θ(t) through (2.33), dθ/dt = cos²θ S_e (−8 q*)/T, so it is 0 at
failure and extremal at t_e.  Computation writes fig10.csv; plotting reads it.

Command: ``python -m slump.papers.fig10 --out DIR [--quick]``.
Runtime: --quick about 5 s (9 samples per stage); full about 15 s (41 per stage).

fig10.csv columns: curve, colour, time (t - t_f, s), theta (deg), rate (deg/s), t_norm
((t - t_f)/(t_e - t_f)), Phi, rate_norm ((dθ/dt)/|dθ/dt|_e); units and long names in its
provenance line (:mod:`papers.figdata`).
"""

import math
from fractions import Fraction

import numpy as np
from slump.series.quantities import names

from . import drums
from . import figdata as fd
from . import plotting as pl
from .printed import FISCHER_EVENTS, TABLE3, TABLE3_CHI

#: colours of the two events of Fischer et al. (2008) in panels (d-f).
EVENT_COLOURS = ("tab:blue", "c")
#: the columns (none of them in the vocabulary: dimensional or normalised by the event).
LOCAL = {"curve": ("", "the test case or event drawn"),
         "colour": ("", "matplotlib colour of the curve"),
         "time": ("s", "time since failure t − t_f"),
         names.THETA: ("deg", "mean inclination θ of the free surface"),
         "rate": ("deg/s", "rate of change of the inclination dθ/dt"),
         "t_norm": (names.DIMENSIONLESS, "(t − t_f)/(t_e − t_f)"),
         "Phi": (names.DIMENSIONLESS, "normalised inclination Φ = (θ − θ_a)/(θ_f − θ_a)"),
         "rate_norm": (names.DIMENSIONLESS, "normalised rate (dθ/dt)/|dθ/dt|_e")}


def history(case, theta_f, n):
    """Rows (t, θ, dθ/dt and the normalised forms) of one avalanche of a Table 3 case
    failing at ``theta_f`` (deg, a string)."""
    row = TABLE3[case]
    sf = 1 / Fraction(row["Theta_e"])
    av = fd.avalanche(sf)
    Se = drums.slope_scale(row, theta_f, sf)
    T, Se = float(drums.scales(row, TABLE3_CHI, Se).T.value), float(Se)
    s = av.sample(fd.times(av, n) + [fd.value(av.ta)])
    theta = np.arctan(math.tan(math.radians(float(row["theta_c"]))) + Se * s.S)
    rate = np.degrees(np.cos(theta) ** 2 * Se * (-8 * s.q) / T)
    theta = np.degrees(theta)
    t = s.t * T
    te = fd.value(av.te) * T
    theta_a, theta_0 = theta[-1], theta[0]
    rate_e = abs(rate.min())
    return [{"time": a, names.THETA: b, "rate": c, "t_norm": a / te,
             "Phi": (b - theta_a) / (theta_0 - theta_a), "rate_norm": c / rate_e}
            for a, b, c in zip(t, theta, rate, strict=True)]


def compute(run):
    n = 9 if run.quick else 41
    rows = []
    for case, row in TABLE3.items():
        rows += [{"curve": f"{case}: {row['source']}", "colour": row["colour"], **r}
                 for r in history(case, row["theta_f"], n)]
    for theta_f, colour in zip(FISCHER_EVENTS, EVENT_COLOURS, strict=True):
        rows += [{"curve": rf"case1 event, $\theta_f$ = {theta_f}°", "colour": colour, **r}
                 for r in history("case1", theta_f, n)]
    return run.write_csv("fig10", rows, local=LOCAL)


def plot(out):
    rows = fd.read_csv(out / "fig10.csv")
    fig, ax = pl.pyplot().subplots(2, 3, figsize=(13, 8))
    cols = ("time", names.THETA, "rate", "t_norm", "Phi", "rate_norm")
    colour = {r["curve"]: r["colour"] for r in rows}
    for label, c in fd.groups(rows, "curve", cols).items():
        event = "event" in label
        x = c["time"] if event else c["t_norm"]
        y1, y2 = (c[names.THETA], c["rate"]) if event else (c["Phi"], c["rate_norm"])
        r = 1 if event else 0
        ax[r, 0].plot(x, y1, color=colour[label], label=label)
        ax[r, 1].plot(x, y2, color=colour[label])
        ax[r, 2].plot(y1, y2, color=colour[label])
    t_norm, rate_norm = r"$(t-t_f)/(t_e-t_f)$", r"$(d\theta/dt)\,/\,|d\theta/dt|_e$"
    t_s, theta, rate = r"$t-t_f$ (s)", r"$\theta$ (deg)", r"$d\theta/dt$ (deg/s)"
    labels = (((t_norm, r"$\Phi = (\theta-\theta_a)/(\theta_f-\theta_a)$"), (t_norm, rate_norm),
               (r"$\Phi$", rate_norm)),
              ((t_s, theta), (t_s, rate), (theta, rate)))
    for axes, row in zip(ax, labels, strict=True):
        for a, (xlabel, ylabel) in zip(axes, row, strict=True):
            a.set_xlabel(xlabel)
            a.set_ylabel(ylabel)
    ax[0, 0].legend(fontsize=7)
    ax[1, 0].legend(fontsize=7)
    return pl.finish(fig, out, "fig10", "Fig. 10: predicted evolution curves, (a-c) normalised by "
                     "the entrainment duration, (d-f) the two events of Fischer et al. (2008), "
                     "dimensional", ax.flat)


main, status = pl.commands("fig10", "Fig. 10", compute, plot)

if __name__ == "__main__":
    raise SystemExit(main())
