"""Convergence of the spectral solver of the full problem: in the number of Chebyshev nodes and
in the time tolerance, at S_f* = 3 (the evidence behind its error bars, docs/direct.md).

Every run is at ``--dps`` digits (default 30, MPFR residuals; ``--dps 0`` for doubles).  The
reference is the run at :data:`REF_NODES` nodes and tolerance :data:`REF_TOL`; plotted and
written are |X - X_ref| / |X_ref| for X = t_a*, S_a*, t_d* against n at tol = REF_TOL (spectral
convergence; t_d* is a bypass quantity, whose eigenfunctions are entire in ζ) and against tol at
n = REF_NODES (the embedded estimate is of order s = 7, the method of order 13: the error
falls like tol^1.5).  Also written: steps and seconds of every run.

Command:  python -m slump.papers.fig_spectral_convergence --out DIR [--dps D] [--quick]
Runtime:  about 10 minutes at 30 digits on 2 cores (``--quick``: doubles, about 20 s).
"""

import argparse
import csv
import sys
from pathlib import Path

import matplotlib
from slump.series.direct.spectral_run import SpectralControls, SpectralResolution, solve_spectral

SF = "3.0"
NODES = (8, 12, 16, 20, 24, 32, 40, 48)
TOLS = (1e-6, 1e-8, 1e-10, 1e-12, 1e-14, 1e-16)
REF_NODES, REF_TOL = 56, 1e-18
#: doubles (--quick or --dps 0): a reference and tolerances the doubles can resolve.
QUICK = {"nodes": (8, 12, 16, 20, 24, 32), "tols": (1e-5, 1e-7, 1e-9, 1e-11),
         "ref": (48, 1e-13)}
COLUMNS = ("study", "nodes", "tol", "ta_rel", "Sa_rel", "td_rel", "steps", "seconds")


def _run(nodes, tol, dps):
    return solve_spectral(SF, SpectralResolution(nodes, tol), controls=SpectralControls(dps=dps))


def _rel(value, ref):
    return abs(float((value - ref) / ref))


def rows(dps=30, quick=False):
    """The rows of the study (see the module docstring)."""
    if quick or not dps:
        dps, nodes, tols, (ref_n, ref_tol) = None, QUICK["nodes"], QUICK["tols"], QUICK["ref"]
    else:
        nodes, tols, ref_n, ref_tol = NODES, TOLS, REF_NODES, REF_TOL
    ref = _run(ref_n, ref_tol, dps)
    out = []
    for study, settings in (("nodes", [(n, ref_tol) for n in nodes]),
                            ("tol", [(ref_n, t) for t in tols])):
        for n, tol in settings:
            r = _run(n, tol, dps)
            out.append({"study": study, "nodes": n, "tol": tol,
                        "ta_rel": _rel(r.arrest.t, ref.arrest.t),
                        "Sa_rel": _rel(r.arrest.S, ref.arrest.S), "td_rel": _rel(r.td, ref.td),
                        "steps": r.steps, "seconds": r.seconds})
            print(f"\r{study} n={n} tol={tol:g}", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    return out


def write(out, table):
    path = Path(out) / "spectral_convergence.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=COLUMNS)
        writer.writeheader()
        for row in table:
            writer.writerow({k: (f"{v:.3e}" if isinstance(v, float) else v)
                             for k, v in row.items()})
    return path


def plot(csv_path):
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(csv_path, newline="") as fh:
        table = list(csv.DictReader(fh))
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4), constrained_layout=True)
    for ax, study, x in ((axes[0], "nodes", "nodes"), (axes[1], "tol", "tol")):
        part = [r for r in table if r["study"] == study]
        xs = [float(r[x]) for r in part]
        for key, label, marker in (("ta_rel", r"$t_a^*$", "o"), ("Sa_rel", r"$S_a^*$", "s"),
                                   ("td_rel", r"$t_d^*$", "^")):
            ys = [max(float(r[key]), 1e-40) for r in part]
            ax.semilogy(xs, ys, marker=marker, label=label) if study == "nodes" else \
                ax.loglog(xs, ys, marker=marker, label=label)
        ax.set_xlabel("Chebyshev intervals n" if study == "nodes" else "time tolerance")
        ax.set_ylabel("relative difference to the reference run")
        ax.legend(frameon=False, fontsize=8)
    axes[0].set_title("(a) spectral convergence in n", fontsize=10)
    axes[1].set_title("(b) convergence in the tolerance", fontsize=10)
    png = Path(csv_path).with_suffix(".png")
    fig.savefig(png, dpi=150)
    plt.close(fig)
    return png


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--dps", type=int, default=30, help="digits (0: doubles)")
    parser.add_argument("--quick", action="store_true", help="doubles, fewer runs")
    args = parser.parse_args(argv)
    path = write(args.out, rows(args.dps, args.quick))
    print(path)
    print(plot(path))
    return 0


def status(out):
    return "wrote spectral_convergence.csv, spectral_convergence.png"


if __name__ == "__main__":
    sys.exit(main())
