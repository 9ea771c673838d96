"""Root loci λ_n(S_f*) of K(λ) = 0 (3.25), through critical damping (paper §3.2).

Reproduces the statement of §3.2 and table 1 as a figure: for 1 < S_f* < S_f,crit*
≈ 1.4976 the first two roots are real, 0 < λ_1 < λ_2; they collide at the double
root (λ_c, S_c) and leave as the conjugate pair α ± iβ.  Panel (a): loci of λ_1,
λ_2 in the complex plane; (b) Re λ_n and (c) Im λ_n against S_f*, n = 1, 2, 3;
the collision (``slump.critical``) is marked.  Roots only: no variant is involved.

Command:  ``python -m slump.papers.fig_root_loci --out DIR [--quick]``
Writes ``DIR/root_loci.csv`` (computation: ``slump.table``, continuation in S_f* through
critical damping) and ``DIR/root_loci.png``, ``.pdf`` (plotting reads only the CSV).
root_loci.csv columns: sf, n, lambda_re, lambda_im (Re and Im λ_n); the row with n = c is
the collision (S_f,crit*, λ_c); units and long names in its provenance line
(:mod:`papers.figdata`).
Runtime: about 10 s (``--quick``: about 3 s) on one core.
"""

import slump
from slump.series.quantities import names

from . import plotting as pl
from .figdata import read_csv

DPS = 15
LAMBDA_RE, LAMBDA_IM = names.parts_of(names.LAMBDA)
COLUMNS = (names.SF, names.N, LAMBDA_RE, LAMBDA_IM)
#: the long names of the parts of λ (the vocabulary names λ only).
LOCAL = {LAMBDA_RE: (names.DIMENSIONLESS, "real part of the root λ_n of K(λ) = 0 (3.25)"),
         LAMBDA_IM: (names.DIMENSIONLESS, "imaginary part of the root λ_n of K(λ) = 0 (3.25)")}


def compute(run):
    """Continuation on S_f* ∈ [1.05, 4.6]; rows (sf, n, lambda_re, lambda_im) and the
    collision."""
    points = 36 if run.quick else 143
    rows = slump.table("1.05", "4.6", points, 3, dps=DPS)
    cp = slump.critical(dps=DPS)
    collision = {names.SF: cp.sf_crit.printed(DPS)["value"], names.N: "c",
                 LAMBDA_RE: cp.lambda_crit.printed(DPS)["value"], LAMBDA_IM: "0"}
    return run.write_csv("root_loci", [collision, *rows], COLUMNS, LOCAL)


def plot(out):
    """Three panels from the CSV written by :func:`compute`."""
    rows = read_csv(out / "root_loci.csv")
    crit = next(r for r in rows if r[names.N] == "c")
    sc, lc = float(crit[names.SF]), float(crit[LAMBDA_RE])
    fig, (ax_c, ax_re, ax_im) = pl.pyplot().subplots(1, 3, figsize=(13, 4))
    for n, colour in (("1", "C0"), ("2", "C1"), ("3", "C2")):
        sel = [r for r in rows if r[names.N] == n]
        sf = [float(r[names.SF]) for r in sel]
        re, im = [float(r[LAMBDA_RE]) for r in sel], [float(r[LAMBDA_IM]) for r in sel]
        if n != "3":
            ax_c.plot(re, im, ".-", color=colour, ms=3, label=rf"$\lambda_{n}$")
        ax_re.semilogy(sf, re, ".-", color=colour, ms=3, label=rf"Re $\lambda_{n}$")
        ax_im.plot(sf, im, ".-", color=colour, ms=3, label=rf"Im $\lambda_{n}$")
    ax_c.plot([lc], [0], "k*", ms=10, label=rf"collision $\lambda_c$ = {lc:.4f}")
    ax_c.set(xlabel=r"Re $\lambda$", ylabel=r"Im $\lambda$", xlim=(0, 4))
    ax_c.set_title(r"(a) loci of $\lambda_1$, $\lambda_2$ in the complex plane", loc="left",
                   fontsize=10)
    ax_re.plot([sc], [lc], "k*", ms=10)
    for ax in (ax_re, ax_im):
        ax.axvline(sc, color="k", ls="--", lw=0.8, label=rf"$S_{{f,crit}}^*$ = {sc:.4f}")
        ax.set_xlabel(r"$S_f^*$")
    ax_re.set_title("(b) real parts", loc="left", fontsize=10)
    ax_im.set_title("(c) imaginary parts", loc="left", fontsize=10)
    for ax in (ax_c, ax_re, ax_im):
        ax.legend(fontsize=7)
    return pl.finish(fig, out, "root_loci", r"Root loci $\lambda_n(S_f^*)$ of (3.25) through "
                     "critical damping (slump.table, continuation; roots only, no variant)")


main, status = pl.commands("fig_root_loci", "root loci", compute, plot, stem="root_loci",
                           variant=None)

if __name__ == "__main__":
    raise SystemExit(main())
