"""Shared pieces of the figure modules: sampling through the public API, CSV I/O, plotting.

States come from ``slump.avalanche(sf, dps=DPS, variant=...)`` only: its quantities
(``te, td, ta, ...``), ``sample(times)`` (S*, q*, h*, γ*, surface velocity and stage at an
array of times) and ``profile(eta, t)`` (u*(η, t*)).  Two curves the API does not give are
written out from the paper's formulas: the entrainment closed forms continued past t_e*
(:func:`entrainment_orbit`, Fig. 3a,b) and the bypass series continued past t_d*
(:func:`papers.modal.continued`, Fig. 3c,d); tests check both against the API where the
stage is valid.  Every figure says in its title which variant it draws.
"""

import argparse
import csv
import textwrap
import time
from functools import lru_cache
from pathlib import Path

import numpy as np
import slump
from slump.eigen.accuracy import Accuracy

#: the paper's five failure slopes (Tables 1-2, Fig. 3).
SF_PAPER = ("1.4", "2.2", "3.0", "3.8", "4.6")
DPS = 15
#: the variant every figure draws.
VARIANT = "exact"
VARIANT_NOTE = {
    "exact": r"slump, exact variant ($t_d^*$ from the converged series; the printed Table 2 "
             "used the paper's two-term shortcut)",
    "paper": "slump, paper variant (the two-term shortcuts (3.29)-(3.30) of Table 2)",
}
#: stage colours of the paper: entrainment, bypass, detrainment.
COLOURS = {"entrainment": "tab:blue", "bypass": "tab:green", "detrainment": "m",
           "rest": "m"}
#: mathtext names of the sampled quantities.
LABELS = {"t": r"$t^*$", "S": r"$S^*$", "q": r"$q^*$", "h": r"$h^*$", "gamma_b": r"$\gamma^*$",
          "u_s": r"$\tilde u^*$ (surface velocity)", "sf": r"$S_f^*$"}


@lru_cache(maxsize=128)
def avalanche(sf, variant=VARIANT):
    """``slump.avalanche(sf, dps=DPS, variant=variant)``, shared between figures."""
    return slump.avalanche(sf, dps=DPS, variant=variant)


def value(est):
    """A float of an Estimate (None for an absent one)."""
    return None if est is None else float(est.value)


def times(av, n, t_end=None):
    """Sample times t* by stage: n + 1 uniform ones in entrainment [0, t_e*] and bypass
    [t_e*, t_d*] (to ``t_end`` without detrainment), and n + 1 in detrainment [t_d*, t_a*)
    clustered towards the abrupt arrest."""
    te = value(av.te)
    td = value(av.td)
    out = list(np.linspace(0, te, n + 1))
    if td is None:
        return out + list(np.linspace(te, t_end, 2 * n + 1)[1:])
    ta = value(av.ta)
    out += list(np.linspace(te, td, n + 1)[1:])
    k = np.arange(1, n + 1) / n
    return out + list(td + (ta - td) * (1 - (1 - k) ** 2)[:-1])


def entrainment_orbit(sf, n):
    """(t*, S*, q*) of the entrainment closed forms for Ŝ' = cos(πk/n), k = 0..n, i.e.
    from failure (Ŝ' = 1) through the peak (Ŝ' = 0, t_e*) to Ŝ' = −1 (t* = 2t_e*), the
    continuation beyond the stage: (3.8) q* = (2/5)(5/8)^{5/8}(S_f* − 1)^{5/4}(1 − Ŝ'²)^{5/8}
    and (3.13) t* = (t̂_e − G_{5/4}(Ŝ'))/(2(8/5)^{3/8}(S_f* − 1)^{1/4}) with
    G_φ(x) = x ₂F₁(1/2, φ/2; 3/2; x²) and Ŝ' = (S* − 1)/(S_f* − 1) (the corrected forms)."""
    ctx = Accuracy.of(dps=DPS).context()
    s1 = ctx.mpf(sf) - 1
    t_hat_e = ctx.sqrt(ctx.pi) * ctx.gamma(ctx.mpf(3) / 8) / (2 * ctx.gamma(ctx.mpf(7) / 8))
    rate = 2 * (ctx.mpf(8) / 5) ** (ctx.mpf(3) / 8) * s1 ** (ctx.mpf(1) / 4)
    qe = ctx.mpf(2) / 5 * (ctx.mpf(5) / 8) ** (ctx.mpf(5) / 8) * s1 ** (ctx.mpf(5) / 4)
    rows = []
    for k in range(n + 1):
        x = ctx.mpf(0) if 2 * k == n else ctx.cos(ctx.pi * k / n)
        G = x * ctx.hyp2f1(ctx.mpf(1) / 2, ctx.mpf(5) / 8, ctx.mpf(3) / 2, x * x)
        q = qe * (1 - x * x) ** (ctx.mpf(5) / 8) if abs(x) < 1 else ctx.mpf(0)
        t = ctx.mpf(0) if k == 0 else (t_hat_e - G) / rate  # t* = 0 exactly at failure
        rows.append((float(t), float(1 + s1 * x), float(q)))
    return rows


def critical_slope():
    """S_f,crit* (``slump.critical``)."""
    return value(slump.critical(dps=DPS).sf_crit)


# --- CSV ----------------------------------------------------------------------------
def write_csv(path, rows, columns=None):
    """Write dict rows with exactly ``columns`` (default: the first row's keys; None ->
    empty cell)."""
    columns = list(rows[0]) if columns is None else columns
    with open(path, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(columns))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r[k] is None else r[k]) for k in columns})
    return path


def read_csv(path):
    """Rows as dicts of strings."""
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def num(row, key):
    """A float cell (NaN when empty)."""
    v = row[key]
    return float(v) if v != "" else float("nan")


def select(rows, **match):
    """Rows whose string cells equal ``match``."""
    return [r for r in rows if all(r[k] == str(v) for k, v in match.items())]


def column(rows, key):
    return [num(r, key) for r in rows]


def groups(rows, key, columns):
    """{value of ``key``: {column: float array}} of CSV rows, in first-seen order."""
    out = {}
    for label in dict.fromkeys(r[key] for r in rows):
        sel = [r for r in rows if r[key] == label]
        out[label] = {c: np.array([num(r, c) for r in sel]) for c in columns}
    return out


# --- plotting ------------------------------------------------------------------------
def pyplot():
    """matplotlib.pyplot on the Agg backend (no display)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def title(fig, text, variant=VARIANT):
    """The figure's caption: what it reproduces and which variant it draws (wrapped to
    the figure's width)."""
    width = int(fig.get_figwidth() * 15)
    lines = textwrap.wrap(text, width) + textwrap.wrap(VARIANT_NOTE[variant], width)
    fig.suptitle("\n".join(lines), fontsize=9)


def letters(axes, start="a"):
    """Panel letters (a), (b), ... at the top left of each axis."""
    for k, a in enumerate(axes):
        a.set_title(f"({chr(ord(start) + k)})", loc="left", fontsize=10)


def save(fig, out, stem):
    """Write ``stem``.png and ``stem``.pdf into ``out`` and close the figure."""
    fig.tight_layout()
    paths = [Path(out) / f"{stem}.{ext}" for ext in ("png", "pdf")]
    for p in paths:
        fig.savefig(p, dpi=150)
    pyplot().close(fig)
    return paths


def figure_main(name, compute_fn, plot_fn, argv=None):
    """Command line of the figure modules: ``--out DIR [--quick]``; compute (writes the
    CSV files and returns their paths), then plot from them only (returns the image
    paths); prints every file written and the two runtimes."""
    p = argparse.ArgumentParser(description=f"paper {name}")
    p.add_argument("--out", default="out", help="output folder (default ./out)")
    p.add_argument("--quick", action="store_true", help="fewer samples (tests)")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    data = compute_fn(out, args.quick)
    computed = time.perf_counter()
    images = plot_fn(out)
    for path in [*_paths(data), *_paths(images)]:
        print(path)
    print(f"{name}: compute {computed - start:.1f} s, plot "
          f"{time.perf_counter() - computed:.1f} s")
    return 0


def _paths(x):
    return [x] if isinstance(x, (str, Path)) else list(x)


def figure_status(stem, variant=VARIANT, data=()):
    """The one-line summary of the main job for a figure module (``data``: CSV files
    written besides ``stem``.csv)."""
    files = [f"{stem}.csv", *data, f"{stem}.png", f"{stem}.pdf"]
    return f"{variant} variant; wrote {', '.join(files)}"
