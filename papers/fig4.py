"""Paper Fig. 4: normalised velocity profiles u*/u_e* against depth y*/h_e*.

(a) entrainment: the Bagnold profile (3.2) at t* = k t_e*/N, the same for every S_f*
(drawn for S_f* = 3); (b) bypass of the overdamped avalanche S_f* = 1.4, from t_e* to
t_e* + TAU_B[-1]; (c) bypass (green, t_e* ≤ t* ≤ t_d*) and detrainment (magenta,
t_d* ≤ t* ≤ t_a*, self-similar profile (3.31) of thickness h*(t*)) of the underdamped
avalanche S_f* = 3; (d) close-up of the detrainment profiles of (c).  Depth y* is
measured down from the free surface; h_e* (3.7) and u_e* (the surface velocity at t_e*,
(2/3) h_e*^{3/2}, §4) are the maximum thickness and surface velocity.  Exact variant.

Source: ``slump.avalanche(...).profile(eta, t)`` (u*(η, t*), η = y*/h*) and
``.state_at(t).h`` (h*(t*)) only.

Command: ``python -m slump.papers.fig4 --out DIR [--quick]``; writes fig4.csv, fig4.png, fig4.pdf.
Runtime: about 5 s (``--quick``: about 3 s) on one core.

fig4.csv columns (units and long names in its provenance line, see :mod:`papers.figdata`):
  panel       a | b | c  (panel d replots the detrainment curves of c)
  sf          failure slope S_f*
  stage       entrainment | bypass | detrainment
  curve       index of the profile within its panel and stage
  t           t*
  y_over_he   y*/h_e* (0 at the surface; the base of the layer is at h*/h_e*)
  u_over_ue   u*/u_e*
"""

import numpy as np
from slump.series.quantities import names

from . import figdata as fd
from . import plotting as pl

COLUMNS = ("panel", names.SF, names.STAGE, "curve", names.T, "y_over_he", "u_over_ue")
#: the columns the vocabulary does not name.
LOCAL = {"panel": ("", "panel of the figure (a, b, c; d replots the detrainment of c)"),
         "curve": ("", "index of the profile within its panel and stage"),
         "y_over_he": (names.DIMENSIONLESS,
                       "depth below the surface over the peak thickness, y*/h_e*"),
         "u_over_ue": (names.DIMENSIONLESS,
                       "velocity over the peak surface velocity, u*/u_e*")}
#: times τ = t* - t_e* of the bypass profiles of panel (b) (S_f* = 1.4).
TAU_B = (0, 0.25, 0.5, 0.75, 1, 1.5, 2, 3, 4)


def _profile_rows(panel, sf, stage, curve, t, etas):
    """u*(η, t*)/u_e* against y*/h_e* = η h*(t*)/h_e*."""
    av = fd.avalanche(sf)
    he, ue = fd.value(av.he), fd.value(av.state_at(av.te.value).u_s)
    h = fd.value(av.state_at(t).h) if stage != "bypass" else he
    u = av.profile(etas, t).u
    return [{"panel": panel, names.SF: sf, names.STAGE: stage, "curve": curve, names.T: float(t),
             "y_over_he": float(eta * h / he), "u_over_ue": float(v / ue)}
            for eta, v in zip(etas, u, strict=True)]


def compute(run):
    etas = np.linspace(0, 1, 41)
    n = 4 if run.quick else 8
    under, over = fd.avalanche("3.0"), fd.avalanche("1.4")
    te, td = fd.value(under.te), fd.value(under.td)
    rows = []
    for k in range(1, n + 1):
        rows += _profile_rows("a", "3.0", "entrainment", k, te * k / n, etas)
    te_o = fd.value(over.te)
    for k, tau in enumerate(TAU_B[::2] if run.quick else TAU_B):
        rows += _profile_rows("b", "1.4", "bypass", k, te_o + tau, etas)
    for k, t in enumerate(np.linspace(te, td, n + 1)):
        rows += _profile_rows("c", "3.0", "bypass", k, t, etas)
    detrainment = [t for t in fd.times(under, n + 2) if t > td]
    for k, t in enumerate([td, *detrainment]):
        rows += _profile_rows("c", "3.0", "detrainment", k, t, etas)
    return run.write_csv("fig4", rows, COLUMNS, LOCAL)


def _panel(ax, rows, stage):
    for c in dict.fromkeys(r["curve"] for r in rows):
        sel = [r for r in rows if r["curve"] == c]
        u, y = fd.column(sel, "u_over_ue"), fd.column(sel, "y_over_he")
        ax.plot(u + [0], y + [1], color=pl.COLOURS[stage], lw=1.1)  # u* = 0 below the layer


def plot(out):
    rows = fd.read_csv(out / "fig4.csv")
    plt = pl.pyplot()
    fig, ax = plt.subplots(1, 4, figsize=(13, 4.4))
    _panel(ax[0], fd.select(rows, panel="a"), "entrainment")
    _panel(ax[1], fd.select(rows, panel="b"), "bypass")
    detr = fd.select(rows, panel="c", stage="detrainment")
    _panel(ax[2], fd.select(rows, panel="c", stage="bypass"), "bypass")
    for a in (ax[2], ax[3]):
        _panel(a, detr, "detrainment")
    ax[3].set_xlim(0, 1.1 * max(fd.column(detr, "u_over_ue")))
    ax[3].set_ylim(1.02, 0)
    titles = ("(a) entrainment", r"(b) bypass, $S_f^*$ = 1.4",
              r"(c) bypass + detrainment, $S_f^*$ = 3", r"(d) detrainment, $S_f^*$ = 3 (close-up)")
    for a, text in zip(ax, titles, strict=True):
        a.set_title(text, loc="left", fontsize=9)
        a.set_xlabel(r"$u^*/u_e^*$")
        if a is not ax[3]:
            a.set_xlim(0, 1.05)
            a.set_ylim(1.02, 0)
    ax[0].set_ylabel(r"$y^*/h_e^*$")
    for a, (x0, y0, x1, y1), text in ((ax[0], (0.5, 0.93, 0.8, 0.93), "accelerate"),
                                      (ax[0], (0.12, 0.6, 0.12, 0.3), "entrain"),
                                      (ax[1], (0.85, 0.93, 0.55, 0.93), "decelerate"),
                                      (ax[3], (0.7, 0.93, 0.45, 0.93), "decelerate"),
                                      (ax[3], (0.12, 0.12, 0.12, 0.45), "detrain")):
        a.annotate(text, xy=(x1, y1), xytext=(x0, y0), xycoords="axes fraction",
                   textcoords="axes fraction", fontsize=8, va="center",
                   arrowprops=dict(arrowstyle="->", lw=0.8))
    return pl.finish(fig, out, "fig4", "Fig. 4: normalised velocity profiles at the centreline")


main, status = pl.commands("fig4", "Fig. 4", compute, plot)

if __name__ == "__main__":
    raise SystemExit(main())
