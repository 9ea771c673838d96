"""Paper Fig. 4: normalised velocity profiles u*/u_e* against depth y*/h_e*.

(a) entrainment: the Bagnold profile (3.2) at t* = k t_e*/N, the same for every S_f*
(drawn for S_f* = 3); (b) bypass of the overdamped avalanche S_f* = 1.4, from t_e* to
t_e* + TAU_B[-1]; (c) bypass (green, t_e* ≤ t* ≤ t_d*) and detrainment (magenta,
t_d* ≤ t* ≤ t_a*, self-similar profile (3.31) of thickness h*(t*)) of the underdamped
avalanche S_f* = 3; (d) close-up of the detrainment profiles of (c).  Depth y* is
measured down from the free surface; h_e* (3.7) and u_e* = (2/3) h_e*^{3/2} (§4) are the
maximum thickness and surface velocity.

Command: ``python -m slump.papers.fig4 --out DIR [--quick]``; writes fig4.csv, fig4.png, fig4.pdf.
Runtime: about 3-4 s (``--quick``: about 2 s) on one core.

fig4.csv columns:
  panel       a | b | c  (panel d replots the detrainment curves of c)
  S_f         failure slope S_f*
  stage       entrainment | bypass | detrainment
  curve       index of the profile within its panel and stage
  t           t*
  y_over_he   y*/h_e* (0 at the surface; the base of the layer is at h*/h_e*)
  u_over_ue   u*/u_e*
"""

import mpmath
from slump.symbolic import generated as gen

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

COLUMNS = ("panel", "S_f", "stage", "curve", "t", "y_over_he", "u_over_ue")
#: times τ = t* - t_e* of the bypass profiles of panel (b) (S_f* = 1.4).
TAU_B = ("0", "0.25", "0.5", "0.75", "1", "1.5", "2", "3", "4")


def _rows(panel, sol, stage, curve, t, ys, us):
    return [{"panel": panel, "S_f": sol.sf, "stage": stage, "curve": curve, "t": float(t),
             "y_over_he": float(y), "u_over_ue": float(u / sol.ue)}
            for y, u in zip(ys, us, strict=True)]


def entrainment_rows(sol, etas, n):
    rows = []
    for k in range(1, n + 1):
        t = sol.te * k / n
        h = sol.av.state_at(t).h.value
        rows += _rows("a", sol, "entrainment", k, t, [eta * h / sol.he for eta in etas],
                      [gen.bagnold_u(mpmath.mp, eta, h) for eta in etas])
    return rows


def bypass_rows(panel, sol, etas, taus):
    rows = []
    for k, tau in enumerate(taus):
        rows += _rows(panel, sol, "bypass", k, sol.te + tau, etas, sol.profile(etas, tau))
    return rows


def detrainment_rows(sol, etas, n):
    """u*(η, t*) = u_d*(η) ū*(t*)/ū_d* over y* = η h*(t*), t_d* ≤ t* < t_a*."""
    ud = sol.profile(etas, sol.taud)
    rows = []
    for k, t in enumerate(sol.detrainment_times(n)[:-1]):
        _, h, ub, _ = sol.detrainment(t)
        rows += _rows("c", sol, "detrainment", k, t, [eta * h / sol.he for eta in etas],
                      [u * ub / sol.ubd for u in ud])
    return rows


def compute(out, quick):
    etas = linspace(0, 1, 40)
    n = 4 if quick else 8
    under, over = solution("3.0"), solution("1.4")
    taus_b = [mpmath.mpf(tau) for tau in (TAU_B[::2] if quick else TAU_B)]
    rows = (entrainment_rows(under, etas, n) + bypass_rows("b", over, etas, taus_b)
            + bypass_rows("c", under, etas, linspace(0, under.taud, n))
            + detrainment_rows(under, etas, n + 2))
    return write_csv(out / "fig4.csv", rows, COLUMNS)


def _panel(ax, rows, stage):
    for c in dict.fromkeys(r["curve"] for r in rows):
        sel = [r for r in rows if r["curve"] == c]
        u, y = column(sel, "u_over_ue"), column(sel, "y_over_he")
        ax.plot(u + [0], y + [1], color=COLOURS[stage], lw=1.1)  # u* = 0 below the layer


def plot(out):
    rows = read_csv(out / "fig4.csv")
    plt = pyplot()
    fig, ax = plt.subplots(1, 4, figsize=(13, 4))
    _panel(ax[0], select(rows, panel="a"), "entrainment")
    _panel(ax[1], select(rows, panel="b"), "bypass")
    detr = select(rows, panel="c", stage="detrainment")
    _panel(ax[2], select(rows, panel="c", stage="bypass"), "bypass")
    for a in (ax[2], ax[3]):
        _panel(a, detr, "detrainment")
    ax[3].set_xlim(0, 1.1 * max(column(detr, "u_over_ue")))
    ax[3].set_ylim(1.02, 0)
    titles = ("(a) entrainment", "(b) bypass, S_f* = 1.4",
              "(c) bypass + detrainment, S_f* = 3", "(d) detrainment, S_f* = 3 (close-up)")
    for a, title in zip(ax, titles, strict=True):
        a.set_title(title, loc="left", fontsize=9)
        a.set_xlabel("u*/u_e*")
        if a is not ax[3]:
            a.set_xlim(0, 1.05)
            a.set_ylim(1.02, 0)
    ax[0].set_ylabel("y*/h_e*")
    for a, (x0, y0, x1, y1), text in ((ax[0], (0.5, 0.93, 0.8, 0.93), "accelerate"),
                                      (ax[0], (0.12, 0.6, 0.12, 0.3), "entrain"),
                                      (ax[1], (0.85, 0.93, 0.55, 0.93), "decelerate"),
                                      (ax[3], (0.7, 0.93, 0.45, 0.93), "decelerate"),
                                      (ax[3], (0.12, 0.12, 0.12, 0.45), "detrain")):
        a.annotate(text, xy=(x1, y1), xytext=(x0, y0), xycoords="axes fraction",
                   textcoords="axes fraction", fontsize=8, va="center",
                   arrowprops=dict(arrowstyle="->", lw=0.8))
    return save(fig, out, "fig4")


def main(argv=None):
    return figure_main("Fig. 4", compute, plot, argv)


if __name__ == "__main__":
    raise SystemExit(main())
