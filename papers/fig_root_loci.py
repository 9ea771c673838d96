"""Root loci λ_n(S_f*) of K(λ) = 0 (3.25), through critical damping (paper §3.2).

Reproduces the statement of §3.2 and table 1 as a figure: for 1 < S_f* < S_f,crit*
≈ 1.4976 the first two roots are real, 0 < λ_1 < λ_2; they collide at the double
root (λ_c, S_c) and leave as the conjugate pair α ± iβ.  Panel (a): loci of λ_1,
λ_2 in the complex plane; (b) Re λ_n and (c) Im λ_n against S_f*, n = 1, 2, 3;
the collision (from :func:`eigen.critical.find_critical`) is marked.

Command:  ``python -m slump.papers.fig_root_loci --out DIR [--quick]``
Writes ``DIR/root_loci.csv`` (computation, by :func:`eigen.continuation.track`)
and ``DIR/root_loci.png`` (plotting reads only the CSV).
Runtime: about 10 s (``--quick``: about 3 s) on one core.
"""

import argparse
import csv
from pathlib import Path

import mpmath
from slump.eigen.continuation import track
from slump.eigen.critical import find_critical

DPS = 15


def compute(out_csv, quick=False):
    """Continuation on S_f* ∈ [1.05, 4.6]; rows (sf, n, re, im) and the collision."""
    points = 36 if quick else 143
    with mpmath.workdps(30):
        grid = [mpmath.mpf("1.05") + (mpmath.mpf("3.55") * k) / (points - 1)
                for k in range(points)]
    path = track(grid, 3, DPS)
    cp = find_critical(DPS)
    with open(out_csv, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["sf", "n", "re", "im"])
        w.writerow([mpmath.nstr(cp.sf_crit, DPS), "c", mpmath.nstr(cp.lambda_crit, DPS), "0"])
        for point in path.points:
            for root in point.roots:
                w.writerow([mpmath.nstr(point.sf, DPS), root.n,
                            mpmath.nstr(mpmath.re(root.value), DPS),
                            mpmath.nstr(mpmath.im(root.value), DPS)])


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
            ax_c.plot(re, im, ".-", color=colour, ms=3, label=f"λ_{n}")
        ax_re.semilogy(sf, re, ".-", color=colour, ms=3, label=f"Re λ_{n}")
        ax_im.plot(sf, im, ".-", color=colour, ms=3, label=f"Im λ_{n}")
    ax_c.plot([lc], [0], "k*", ms=10, label=f"collision λ_c = {lc:.4f}")
    ax_c.set(xlabel="Re λ", ylabel="Im λ", xlim=(0, 4),
             title="(a) loci of λ_1, λ_2 in the complex plane")
    ax_re.plot([sc], [lc], "k*", ms=10)
    for ax in (ax_re, ax_im):
        ax.axvline(sc, color="k", ls="--", lw=0.8, label=f"S_f,crit* = {sc:.4f}")
        ax.set_xlabel("S_f*")
    ax_re.set(title="(b) real parts")
    ax_im.set(title="(c) imaginary parts")
    for ax in (ax_c, ax_re, ax_im):
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_png, dpi=150)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--quick", action="store_true", help="coarser grid")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    compute(out / "root_loci.csv", args.quick)
    plot(out / "root_loci.csv", out / "root_loci.png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
