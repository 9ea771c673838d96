"""Paper Fig. 5: h*, γ*, surface velocity and S* against t* for S_f* = 1.4 and 3.

(a) flowing layer thickness h*; (b) basal shear rate γ*; (c) surface velocity ũ*;
(d) surface inclination S*.  S_f* = 1.4 (overdamped, long dashes) has entrainment and an
endless bypass (drawn to T_END); S_f* = 3 (underdamped, solid) entrainment, bypass and
detrainment to arrest at t_a*, then rest at S_a*.  Short blue dashes: the response for
a channel of frozen inclination S* = S_f* (Capart 2023), h* = (3(S_f*-1)t*/2)^{2/3},
γ* = h*^{1/2}, ũ* = (S_f*-1) t*, from (3.2) and (3.4) with S* held at S_f*.

Command: ``python -m slump.papers.fig5 --out DIR [--quick]``; writes fig5.csv, fig5.png, fig5.pdf.
Runtime: about 3 s (``--quick``: about 1 s) on one core.

fig5.csv columns:
  S_f        failure slope S_f*
  stage      entrainment | bypass | detrainment | rest | frozen (the frozen-slope response)
  t          t*
  h          h*;  gamma  basal shear rate γ*;  u_surface  ũ* = u*(y* = 0);  S  S*
"""

import mpmath

from .figdata import (
    COLOURS,
    column,
    figure_main,
    linspace,
    pyplot,
    read_csv,
    save,
    select,
    solution,
    write_csv,
)

COLUMNS = ("S_f", "stage", "t", "h", "gamma", "u_surface", "S")
SF = ("1.4", "3.0")
T_END = 4


def _row(sf, stage, t, h, gamma, u, S):
    return {"S_f": sf, "stage": stage, "t": float(t), "h": float(h), "gamma": float(gamma),
            "u_surface": float(u), "S": float(S)}


def rows_for(sf, n):
    sol = solution(sf)
    rows = []
    for t in linspace(0, sol.te, n):  # the library's closed-form entrainment states
        st = sol.av.state_at(t)
        rows.append(_row(sf, "entrainment", t, st.h.value, st.gamma.value,
                         st.u_surface.value, st.S.value))
    end = T_END - sol.te if sol.td is None else sol.taud
    for tau in linspace(0, end, 2 * n if sol.td is None else n):
        S, _, gamma, u = sol.bypass(tau)
        rows.append(_row(sf, "bypass", sol.te + tau, sol.he, gamma, u, S))
    if sol.td is not None:
        for t in sol.detrainment_times(n):
            S, h, _, u = sol.detrainment(t)
            rows.append(_row(sf, "detrainment", t, h, 0, u, S))
        for t in (sol.ta, T_END):
            rows.append(_row(sf, "rest", t, 0, 0, 0, sol.Sa))
    sfm = mpmath.mpf(sf)
    for t in linspace(0, 1.5 * sol.te, n):
        h = (3 * (sfm - 1) * t / 2) ** (mpmath.mpf(2) / 3)
        rows.append(_row(sf, "frozen", t, h, mpmath.sqrt(h), (sfm - 1) * t, sfm))
    return rows


def compute(out, quick):
    n = 8 if quick else 40
    rows = [r for sf in SF for r in rows_for(sf, n)]
    return write_csv(out / "fig5.csv", rows, COLUMNS)


def plot(out):
    rows = read_csv(out / "fig5.csv")
    plt = pyplot()
    fig, ax = plt.subplots(2, 2, figsize=(10, 7))
    keys = (("h", "h*"), ("gamma", "γ*"), ("u_surface", "ũ* (surface velocity)"), ("S", "S*"))
    for a, (key, label), letter in zip(ax.flat, keys, "abcd", strict=True):
        for sf, style in zip(SF, ((0, (8, 4)), "-"), strict=True):
            for stage in ("entrainment", "bypass", "detrainment", "rest", "frozen"):
                sel = select(rows, S_f=sf, stage=stage)
                if not sel or (stage == "frozen" and key == "S"):
                    continue
                colour = {"rest": "m", "frozen": COLOURS["entrainment"]}.get(stage)
                ls = {"rest": (0, (3, 2)), "frozen": (0, (2, 2))}.get(stage, style)
                a.plot(column(sel, "t"), column(sel, key), color=colour or COLOURS[stage],
                       ls=ls, lw=0.9 if stage == "frozen" else 1.3,
                       label=f"S_f* = {float(sf):g}" if stage == "bypass" else None)
        a.set_xlim(0, T_END)
        a.set_xlabel("t*")
        a.set_ylabel(label)
        a.set_title(f"({letter})", loc="left")
    ax[1, 1].axhline(0, color="k", ls=(0, (3, 2)), lw=0.8)
    ax[0, 0].set_ylim(0, 1.6)
    ax[0, 1].set_ylim(0, 1.3)
    ax[1, 0].set_ylim(0, 1.2)
    ax[0, 0].legend(fontsize=8)
    return save(fig, out, "fig5")


def main(argv=None):
    return figure_main("Fig. 5", compute, plot, argv)


if __name__ == "__main__":
    raise SystemExit(main())
