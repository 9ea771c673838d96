"""Shared helpers of the solution figures 3-6: CSV I/O, the stage samplers, plotting.

The bypass stage is sampled from the truncated series itself (``Avalanche.series`` at
tolerance TOL = 1e-12, which also serves times past t_d* for the dashed continuations);
at τ = t* - t_e* = 0 the series converges only algebraically, so that instant takes
the exact initial condition (3.21) instead (S* = 1, q* = q_e*, γ* = h_e*^{1/2},
Bagnold profile).  Detrainment states come from the library's solved trajectory
(:func:`series.detrainment.state_at`, as ``Avalanche.state_at`` uses it) and the
self-similar profile (3.31), u*(η, t*) = u_d*(η) ū*(t*)/ū_d*.
"""

import argparse
import csv
import time
from functools import lru_cache
from pathlib import Path

import mpmath
from slump.series.avalanche import Avalanche
from slump.series.detrainment import state_at as detrainment_state
from slump.symbolic import generated as gen

#: the paper's five failure slopes (Tables 1-2, Fig. 3).
SF_PAPER = ("1.4", "2.2", "3.0", "3.8", "4.6")
#: tail tolerance of the bypass series samples.
TOL = mpmath.mpf(10) ** -12
DPS = 15
#: stage colours of the paper: entrainment, bypass, detrainment.
COLOURS = {"entrainment": "tab:blue", "bypass": "tab:green", "detrainment": "m"}


def f(x):
    """A float, with None for an absent value (written as an empty CSV cell)."""
    return None if x is None else float(x)


class Solution:
    """One avalanche's stages, sampled without recomputing the modal projection.

    ``Avalanche.series`` projects the modes anew on every call, so the series is built
    once for the smallest τ asked for (its tails only shrink at later τ) and reused.
    """

    def __init__(self, sf):
        self.sf = sf
        self.av = av = Avalanche(sf, dps=DPS)
        self.te, self.he, self.qe = av.te.value, av.he.value, av.qe.value
        self.ue = gen.ue(mpmath.mp, mpmath.mpf(sf))
        td = av.td
        self.td = None if td is None else td.value
        self._series, self._tau = None, None
        if td is not None:
            self.taud = self.td - self.te
            self.Sd, self.qd = av.Sd.value, av.qd.value
            self.ubd = self.qd / self.he
            self.ta, self.Sa = av.ta.value, av.Sa.value
            self.trajectory = av.detrainment[0]
            self.u_top = self.profile([0], self.taud)[0] / self.ubd  # u_d*(0)/ū_d*

    def series(self, tau):
        """A bypass series whose tails at ``tau`` > 0 (and later) are below TOL."""
        tau = mpmath.mpf(tau)
        if self._series is None or tau < self._tau:
            self._series, self._tau = self.av.series(tau, TOL), tau
        return self._series

    def bypass(self, tau):
        """(S*, q*, γ*, surface velocity) at τ = t* - t_e* ≥ 0 of the bypass series."""
        tau = mpmath.mpf(tau)
        if tau == 0:
            return mpmath.mpf(1), self.qe, mpmath.sqrt(self.he), self.ue
        s = self.series(tau)
        return s.value("S", tau), s.value("q", tau), s.value("gamma", tau), s.profile(0, tau)

    def profile(self, etas, tau):
        """u*(η) of the bypass stage at τ (the Bagnold profile (3.21b) at τ = 0)."""
        tau = mpmath.mpf(tau)
        if tau == 0:
            return [gen.bagnold_u(mpmath.mp, eta, self.he) for eta in etas]
        s = self.series(tau)
        return [s.profile(eta, tau) for eta in etas]

    def detrainment(self, t):
        """(S*, h*, ū*, surface velocity) at t* in [t_d*, t_a*] (3.32)-(3.38)."""
        if t >= self.ta:
            return self.Sa, mpmath.mpf(0), mpmath.mpf(0), mpmath.mpf(0)
        S, h, ub = detrainment_state(self.trajectory, t)
        return S, h, ub, self.u_top * ub

    def detrainment_times(self, n):
        """n + 1 times from t_d* to t_a*, closer together near the abrupt arrest."""
        td, ta = self.td, self.ta
        return [td + (ta - td) * (1 - (1 - mpmath.mpf(k) / n) ** 2) for k in range(n + 1)]


@lru_cache(maxsize=64)
def solution(sf):
    """The :class:`Solution` at S_f* = ``sf`` (a decimal string), shared between figures."""
    return Solution(sf)


def linspace(a, b, n):
    """n + 1 equally spaced mpf values from a to b (both included)."""
    a, b = mpmath.mpf(a), mpmath.mpf(b)
    return [a + (b - a) * k / n for k in range(n + 1)]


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


# --- plotting ------------------------------------------------------------------------
def pyplot():
    """matplotlib.pyplot on the Agg backend (no display)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def save(fig, out, stem):
    """Write ``stem``.png and ``stem``.pdf into ``out`` and close the figure."""
    fig.tight_layout()
    paths = [Path(out) / f"{stem}.{ext}" for ext in ("png", "pdf")]
    for p in paths:
        fig.savefig(p, dpi=150)
    pyplot().close(fig)
    return paths


def figure_main(name, compute_fn, plot_fn, argv=None):
    """Command line of the figure modules: ``--out DIR [--quick]``; compute, then plot
    from what compute wrote; prints the files and the two runtimes."""
    p = argparse.ArgumentParser(description=f"paper {name}")
    p.add_argument("--out", default="out", help="output folder (default ./out)")
    p.add_argument("--quick", action="store_true", help="fewer samples (tests)")
    args = p.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    csv_path = compute_fn(out, args.quick)
    computed = time.perf_counter()
    for path in [csv_path, *(plot_fn(out) or [])]:
        print(path)
    print(f"{name}: compute {computed - start:.1f} s, plot "
          f"{time.perf_counter() - computed:.1f} s")
    return 0
