"""The plotting half of the figure modules: one way to finish a figure, and their command line.

A figure module has ``compute(run)``, which writes its CSV files through
:meth:`papers.figdata.FigureRun.write_csv` and returns their paths, and ``plot(out)``, which
reads only those files and ends in :func:`finish`.  ``main, status = commands(...)`` gives it the
command line ``--out DIR [--quick]`` and the main job's one-line summary.

:func:`finish` reads the caption's last facts from the figure's own CSV (``STEM.csv``, the
provenance line): the variant drawn, said under the caption, and whether the run was
quick, which puts a red mark in the caption and in the bottom right corner.
"""

import argparse
import textwrap
import time
from pathlib import Path

from slump.series.quantities import names

from . import figdata

#: what the caption says about each variant.
VARIANT_NOTE = {
    "exact": r"slump, exact variant ($t_d^*$ from the converged series; the printed Table 2 "
             "used the paper's two-term shortcut)",
    "paper": "slump, paper variant (the two-term shortcuts (3.29)-(3.30) of Table 2)",
}
#: the mark of a figure drawn from a quick run.
QUICK_MARK = "QUICK RUN (--quick: coarse sampling), not the published figure"
#: stage colours of the paper: entrainment, bypass, detrainment.
COLOURS = {"entrainment": "tab:blue", "bypass": "tab:green", "detrainment": "m",
           "rest": "m"}
#: mathtext labels of the vocabulary's quantities.
LABELS = {names.T: r"$t^*$", names.S: r"$S^*$", names.Q: r"$q^*$", names.H: r"$h^*$",
          names.GAMMA_B: r"$\gamma^*$", names.U_S: r"$\tilde u^*$ (surface velocity)",
          names.SF: r"$S_f^*$"}


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def letters(axes, start="a"):
    """Panel letters (a), (b), ... at the top left of each axis."""
    for k, a in enumerate(axes):
        a.set_title(f"({chr(ord(start) + k)})", loc="left", fontsize=10)


def caption(fig, text, variant, quick):
    """The figure's caption: what it reproduces, which variant it draws and, for a quick
    run, the quick mark (wrapped to the figure's width)."""
    width = int(fig.get_figwidth() * 15)
    parts = [text] + ([VARIANT_NOTE[variant]] if variant else []) + ([QUICK_MARK] if quick
                                                                       else [])
    fig.suptitle("\n".join(line for part in parts for line in textwrap.wrap(part, width)),
                 fontsize=9)
    if quick:
        fig.text(0.995, 0.005, QUICK_MARK, ha="right", va="bottom", fontsize=8,
                 color="tab:red")


def save(fig, out, stem):
    """Write ``stem``.png and ``stem``.pdf into ``out`` and close the figure."""
    fig.tight_layout()
    paths = [Path(out) / f"{stem}.{ext}" for ext in ("png", "pdf")]
    for p in paths:
        fig.savefig(p, dpi=150)
    pyplot().close(fig)
    return paths


def finish(fig, out, stem, text, panels=()):
    """Caption ``fig`` with ``text`` (and the variant and quick mark of ``out/stem.csv``),
    letter ``panels`` (a), (b), ..., save ``stem``.png and ``stem``.pdf; returns the paths."""
    record = figdata.provenance(Path(out) / f"{stem}.csv")
    letters(panels)
    caption(fig, text, record[names.VARIANT], record["mode"] == "quick")
    return save(fig, out, stem)


def figure_main(module, name, compute, plot, variant, argv=None):
    """The command line of a figure module: ``--out DIR [--quick]``; compute (writes the
    CSV files and returns their paths), then plot from them only (returns the image
    paths); prints every file written and the two runtimes."""
    p = argparse.ArgumentParser(description=f"paper {name}")
    p.add_argument("--out", default="out", help="output folder (default ./out)")
    p.add_argument("--quick", action="store_true", help="fewer samples (tests)")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    data = compute(figdata.FigureRun(module, out, args.quick, variant))
    computed = time.perf_counter()
    images = plot(out)
    for path in [*_paths(data), *_paths(images)]:
        print(path)
    print(f"{name}: compute {computed - start:.1f} s, plot "
          f"{time.perf_counter() - computed:.1f} s")
    return 0


def _paths(x):
    return [x] if isinstance(x, (str, Path)) else list(x)


def figure_status(stem, variant, data=()):
    """The one-line summary of the main job for a figure (``data``: CSV files written
    besides ``stem``.csv)."""
    files = [f"{stem}.csv", *data, f"{stem}.png", f"{stem}.pdf"]
    drawn = f"{variant} variant" if variant else "roots only"
    return f"{drawn}; wrote {', '.join(files)}"


def commands(module, name, compute, plot, *, stem=None, variant=figdata.VARIANT, data=()):
    """``main(argv)`` and ``status(out)`` of figure module ``module`` (``fig3``): its command
    line (:func:`figure_main`) and the main job's summary (:func:`figure_status` of
    ``stem``, default the module name)."""
    def main(argv=None):
        return figure_main(module, name, compute, plot, variant, argv)

    def status(out):
        """The one-line summary of the main job."""
        return figure_status(stem or module, variant, data)

    main.__doc__ = f"``python -m slump.papers.{module} --out DIR [--quick]``: {name}."
    return main, status
