"""Paper Fig. 9: predicted relations vs slope brittleness S_f*, with Table 3's data.

(a) the (5.7) group (dθ/dt)_e (t_e - t_f)/(θ_f - θ_c) = -t̂_e (S_f* - 1)/S_f* (corrected
form, see symbolic.scaling); (b) Θ_a = S_a*(S_f*)/S_f* (5.8); (c) t_e* and t_a* (5.9)
with the printed durations divided by T (2.30).  Computation writes fig9.csv (model) and
fig9_data.csv (paper points); plotting reads them only.

Command: ``python -m slump.papers.fig9 --out DIR [--quick]``.
Runtime: --quick about 30 s (the three case values of S_f*); full about 2-3 min
(16 values of S_f* in [2, 5], one underdamped avalanche each).
"""

import dataclasses
from pathlib import Path

import mpmath
import numpy as np
from slump.series import scenes
from slump.series.avalanche import Avalanche
from slump.symbolic import generated as gen

from .figdata import figure_main, pyplot, read_csv, save, write_csv

SCENES = Path(__file__).with_name("scenes")
CASES = ("case1", "case2", "case3a")


def _model_row(sf):
    av = Avalanche(mpmath.nstr(sf, 25), dps=15)
    return {"S_f": float(sf), "rate_group": float(gen.rate_group_f(mpmath.mp, sf)),
            "Theta_a": float(av.Sa.value / sf), "t_e": float(av.te.value),
            "t_a": float(av.ta.value)}


def _data_row(case):
    scene = scenes.load(SCENES / f"{case}.toml")
    sf = 1 / scene.brittleness.value
    p = scene.paper
    T = scenes.run(dataclasses.replace(scene, outputs=("scales",)))["scales"]["T"]
    dtheta = scene.failure.mean - scene.drum.theta_c
    return {"case": case, "S_f": float(sf),
            "rate_group": float(p["peak_rate"].value * p["entrainment_duration"].value / dtheta),
            "Theta_a": float(p["arrest_correlation"].value),
            "t_e": float(p["entrainment_duration"].value / T.value),
            "t_a": float(p["avalanche_duration"].value / T.value)}


def compute(out, quick):
    data = [_data_row(c) for c in CASES]
    grid = ([mpmath.mpf(d["S_f"]) for d in data] if quick
            else [mpmath.mpf(2) + mpmath.mpf(k) / 5 for k in range(16)])
    write_csv(out / "fig9.csv", [_model_row(sf) for sf in sorted(grid)])
    write_csv(out / "fig9_data.csv", data)


def groups(rows, key, columns):
    """{value of ``key``: {column: float array}} of CSV rows, in first-seen order."""
    out = {}
    for label in dict.fromkeys(r[key] for r in rows):
        sel = [r for r in rows if r[key] == label]
        out[label] = {c: np.array([float(r[c]) for r in sel]) for c in columns}
    return out


def plot(out):
    plt = pyplot()
    model, data = read_csv(out / "fig9.csv"), read_csv(out / "fig9_data.csv")
    col = lambda rows, k: [float(r[k]) for r in rows]  # noqa: E731
    fig, ax = plt.subplots(1, 3, figsize=(12, 3.6))
    for a, key, label in ((ax[0], "rate_group", "(dθ/dt)_e (t_e−t_f)/(θ_f−θ_c)"),
                          (ax[1], "Theta_a", "Θ_a")):
        a.plot(col(model, "S_f"), col(model, key), "k-")
        a.plot(col(data, "S_f"), col(data, key), "o")
        a.set_xlabel("S_f*")
        a.set_ylabel(label)
    ax[2].plot(col(model, "S_f"), col(model, "t_e"), "k--", label="t_e*")
    ax[2].plot(col(model, "S_f"), col(model, "t_a"), "k-", label="t_a*")
    ax[2].plot(col(data, "S_f"), col(data, "t_e"), "o", col(data, "S_f"), col(data, "t_a"), "+")
    ax[2].set_xlabel("S_f*")
    ax[2].legend()
    save(fig, out, "fig9")


def main(argv=None):
    return figure_main("Fig. 9", compute, plot, argv)


if __name__ == "__main__":
    raise SystemExit(main())
