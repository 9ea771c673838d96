"""Root loci λ_n(S_f*) of K(λ) = 0 (3.25), through critical damping (paper §3.2).

Reproduces the statement of §3.2 and table 1 as a figure: for 1 < S_f* < S_f,crit*
≈ 1.4976 the first two roots are real, 0 < λ_1 < λ_2; they collide at the double
root (λ_c, S_c) and leave as the conjugate pair α ± iβ.  Panel (a): loci of λ_1,
λ_2 in the complex plane; (b) Re λ_n and (c) Im λ_n against S_f*, n = 1, 2, 3;
the collision (``slump.critical``) is marked.  Roots only: no variant is involved.

Command:  ``python -m slump.papers.fig_root_loci --out DIR [--quick]``
Writes ``DIR/root_loci.csv`` (computation: ``slump.table``, continuation in S_f* through
critical damping) and ``DIR/root_loci.png`` (plotting reads only the CSV).
Runtime: about 10 s (``--quick``: about 3 s) on one core.
"""

import argparse
import csv
from pathlib import Path

import slump

DPS = 15


def compute(out_csv, quick=False):
    """Continuation on S_f* ∈ [1.05, 4.6]; rows (sf, n, re, im) and the collision."""
    points = 36 if quick else 143
    rows = slump.table("1.05", "4.6", points, 3, dps=DPS)
    cp = slump.critical(dps=DPS)
    with open(out_csv, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["sf", "n", "re", "im"])
        w.writerow([cp.sf_crit.printed(DPS)["value"], "c",
                    cp.lambda_crit.printed(DPS)["value"], "0"])
        for r in rows:
            w.writerow([r["sf"], r["n"], r["lambda_re"], r["lambda_im"]])
    return out_csv


def plot(in_csv, out_png):
    """Three panels from the CSV written by :func:`compute`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(in_csv, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    crit = next(r for r in rows if r["n"] == "c")
    sc, lc = float(crit["sf"]), float(crit["re"])
    fig, (ax_c, ax_re, ax_im) = plt.subplots(1, 3, figsize=(13, 4))
    for n, colour in (("1", "C0"), ("2", "C1"), ("3", "C2")):
        sel = [r for r in rows if r["n"] == n]
        sf = [float(r["sf"]) for r in sel]
        re, im = [float(r["re"]) for r in sel], [float(r["im"]) for r in sel]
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
    fig.suptitle(r"Root loci $\lambda_n(S_f^*)$ of (3.25) through critical damping "
                 "(slump.table, continuation; roots only, no variant)", fontsize=9)
    fig.tight_layout()
    fig.savefig(out_png, dpi=150)
    plt.close(fig)
    return out_png


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--quick", action="store_true", help="coarser grid")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for path in (compute(out / "root_loci.csv", args.quick),
                 plot(out / "root_loci.csv", out / "root_loci.png")):
        print(path)
    return 0


def status(out):
    """The one-line summary of the main job."""
    return "roots only; wrote root_loci.csv, root_loci.png"


if __name__ == "__main__":
    raise SystemExit(main())
