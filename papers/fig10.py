"""Paper Fig. 10: predicted evolution curves of test cases 1, 2, 3a and of two events.

(a-c) the normalised inclination Φ = (θ - θ_a)/(θ_f - θ_a), the normalised rate
(dθ/dt)/|dθ/dt|_e, and their orbit, against (t - t_f)/(t_e - t_f) as in §5.2 (no master
curve data are shipped, so only the model lines are drawn); (d-f) dimensional θ(t),
dθ/dt and orbit for the two events of Fischer et al. (2008) with θ_f = 25.64 and
24.70 deg (case 1 parameters otherwise).  Computation writes fig10.csv; plotting reads it.

Command: ``python -m slump.papers.fig10 --out DIR [--quick]``.
Runtime: --quick about 20 s (9 samples per stage); full about 1-2 min (41 per stage).
"""

import dataclasses
from pathlib import Path

import mpmath
import numpy as np
from slump.series import scenes

from .fig9 import groups
from .figdata import figure_main, pyplot, read_csv, save, write_csv

SCENES = Path(__file__).with_name("scenes")
CASES = ("case1", "case2", "case3a")
EVENTS = ("25.64", "24.70")


def _rows(label, scene, samples):
    s = dataclasses.replace(scene, outputs=("theta_history", "entrainment_duration"),
                            samples=samples)
    r = scenes.run(s)
    h = r["theta_history"]
    t, th = h.column("t"), h.column("theta")
    rate = np.gradient(th, t)
    te = float(r["entrainment_duration"].value)
    phi = (th - th[-1]) / (th[0] - th[-1])
    return [{"curve": label, "t": a, "theta": b, "rate": c, "t_norm": a / te, "Phi": d,
             "rate_norm": c / abs(rate).max()} for a, b, c, d in zip(t, th, rate, phi,
                                                                     strict=True)]


def compute(out, quick):
    n = 9 if quick else 41
    rows = []
    for case in CASES:
        rows += _rows(case, scenes.load(SCENES / f"{case}.toml"), n)
    base = scenes.load(SCENES / "case1.toml")
    for tf in EVENTS:
        ev = dataclasses.replace(base, failure=scenes.Failure(mean=mpmath.mpf(tf)))
        rows += _rows(f"case1 θ_f={tf}", ev, n)
    write_csv(out / "fig10.csv", rows)


def plot(out):
    rows = read_csv(out / "fig10.csv")
    fig, ax = pyplot().subplots(2, 3, figsize=(12, 6.5))
    cols = ("t", "theta", "rate", "t_norm", "Phi", "rate_norm")
    for label, c in groups(rows, "curve", cols).items():
        row = 1 if "θ_f" in label else 0
        x = c["t"] if row else c["t_norm"]
        y1, y2 = (c["theta"], c["rate"]) if row else (c["Phi"], c["rate_norm"])
        ax[row, 0].plot(x, y1, label=label)
        ax[row, 1].plot(x, y2)
        ax[row, 2].plot(y1, y2)
    ax[0, 0].legend(fontsize=7)
    ax[1, 0].legend([lbl for lbl in dict.fromkeys(r["curve"] for r in rows) if "θ_f" in lbl],
                    fontsize=7)
    save(fig, out, "fig10")


def main(argv=None):
    return figure_main("Fig. 10", compute, plot, argv)


if __name__ == "__main__":
    raise SystemExit(main())
