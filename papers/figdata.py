"""Shared data pieces of the figure modules: sampling through the public API, and CSV files
that say what they hold.

States come from ``slump.avalanche(sf, dps=DPS, variant=...)`` only: its quantities
(``te, td, ta, ...``), ``sample(times)`` (S*, q*, h*, γ*, surface velocity and stage at an
array of times) and ``profile(eta, t)`` (u*(η, t*)).  Two curves the API does not give are
written out from the paper's formulas: the entrainment closed forms continued past t_e*
(:func:`entrainment_orbit`, Fig. 3a,b) and the bypass series continued past t_d*
(:func:`papers.modal.continued`, Fig. 3c,d); tests check both against the API where the
stage is valid.

Every figure CSV starts with one provenance line, ``# slump figure {...}`` (JSON: the figure
module, slump version, the command that reproduces the file, the date, ``quick`` or
``full``, the variant drawn, and each column's ``units`` and ``long_name``), then the
header row.  Column names are the vocabulary's (:mod:`slump.series.quantities.names`)
where it names the quantity, else the figure module's own (its ``LOCAL``).  Read a file
with :func:`read_csv` and :func:`provenance`, or ``pandas.read_csv(path, comment="#")``.
The plotting half of a figure module is in :mod:`papers.plotting`.
"""

import csv
import json
from dataclasses import dataclass
from datetime import datetime, timezone
from functools import lru_cache
from pathlib import Path

import numpy as np
import slump
from slump.eigen.accuracy import Accuracy
from slump.series.quantities import names

#: the paper's five failure slopes (Tables 1-2, Fig. 3).
SF_PAPER = ("1.4", "2.2", "3.0", "3.8", "4.6")
DPS = 15
#: the variant every figure draws.
VARIANT = "exact"
#: first characters of the provenance line of a figure CSV.
PROVENANCE_MARK = "# slump figure "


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
def describe(columns, local=()):
    """{column: {"units", "long_name"}}: the vocabulary's for the names it holds, ``local``'s
    ({name: (units, long name)}) for a figure's own; a local name the vocabulary also
    holds is refused (one name, one meaning)."""
    local = dict(local)
    shadowed = sorted(set(local) & set(names.QUANTITIES))
    if shadowed:
        raise ValueError(f"{shadowed} are vocabulary names (slump.series.quantities.names): "
                         "use them, do not redefine them")
    out = {}
    for c in columns:
        if c in local:
            out[c] = {"units": local[c][0], "long_name": local[c][1]}
        else:
            out[c] = names.QUANTITIES[c].attrs()
    return out


@dataclass(frozen=True)
class FigureRun:
    """One run of a figure module (``module``, e.g. ``fig3``) into folder ``out``, quick or
    full, drawing ``variant`` (None: no avalanche is involved)."""

    module: str
    out: Path
    quick: bool = False
    variant: str | None = VARIANT

    def command(self):
        """The command that writes the same files."""
        return (f"python -m slump.papers.{self.module} --out {self.out}"
                + (" --quick" if self.quick else ""))

    def provenance(self, columns, local=()):
        """The provenance record of a CSV with ``columns``."""
        return {"figure": self.module, "slump": slump.__version__, "command": self.command(),
                "date": datetime.now(timezone.utc).isoformat(timespec="seconds"),
                "mode": "quick" if self.quick else "full", names.VARIANT: self.variant,
                "columns": describe(columns, local)}

    def write_csv(self, name, rows, columns=None, local=()):
        """``out/name.csv``: the provenance line, then dict rows with exactly ``columns``
        (default: the first row's keys; None -> empty cell)."""
        columns = list(rows[0]) if columns is None else list(columns)
        path = Path(self.out) / f"{name}.csv"
        record = json.dumps(self.provenance(columns, local), ensure_ascii=False)
        with open(path, "w", newline="", encoding="utf-8") as fh:
            fh.write(PROVENANCE_MARK + record + "\n")
            w = csv.DictWriter(fh, fieldnames=columns)
            w.writeheader()
            for r in rows:
                w.writerow({k: ("" if r[k] is None else r[k]) for k in columns})
        return path


def provenance(path):
    """The provenance record of a figure CSV (None for a file without one)."""
    with open(path, encoding="utf-8") as fh:
        first = fh.readline()
    return json.loads(first[len(PROVENANCE_MARK):]) if first.startswith(PROVENANCE_MARK) else None


def read_csv(path):
    """Rows as dicts of strings (the provenance line skipped)."""
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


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
