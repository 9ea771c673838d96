"""Shared tools of the benchmark studies: timing, work counters, errors, CSV, fits.

The machine-independent unit of cost is one evaluation of the entire root function E
(:func:`symbolic.generated.E`) in mpmath.  :class:`Counted` counts calls of any
generated function by patching :mod:`symbolic.generated` for the duration of a
``with`` block (every caller reaches the expressions through the module, so all are
seen); calls on an mpmath context (any ``mpmath.MPContext``, private or global) and
float64 samples (array sizes on :data:`eigen.float64.FLOAT64`) are counted apart.

Numbers computed here use private contexts (:func:`context`), never the global
mpmath context.
"""

import csv
import functools
import inspect
import math
import time
from dataclasses import dataclass, field
from pathlib import Path

import mpmath
import numpy as np
from slump.eigen.float64 import FLOAT64
from slump.symbolic import generated as gen

#: generated functions counted as "E evaluations" (E itself and its λ-derivative).
E_FAMILY = ("E", "dE", "E_terms")
#: generated functions that evaluate E, resp. dE/dλ, among others (E_terms: both at once).
_E_NAMES, _DE_NAMES = ("E", "E_terms"), ("dE", "E_terms")
#: generated function -> its ``ctx.hyp0f1`` calls per call (read off the generated text;
#: each function is one expression, so every call makes exactly these).
HYP0F1_CALLS = {name: n for name, fn in vars(gen).items() if inspect.isfunction(fn)
                and (n := inspect.getsource(fn).count("ctx.hyp0f1(")) > 0}


def context(dps):
    """A new private mpmath context at ``dps`` digits."""
    ctx = mpmath.MPContext()
    ctx.dps = dps
    return ctx


@dataclass
class Counted:
    """``with Counted(names) as c:`` counts calls of ``symbolic.generated.<name>``.

    ``mp[name]`` counts calls on an mpmath context (any ``MPContext`` instance),
    ``float64[name]`` the float64 values computed on :data:`FLOAT64` (the size of the
    array argument), ``other[name]`` calls on any other context (e.g. arb balls).
    """

    names: tuple = E_FAMILY
    mp: dict = field(default_factory=dict)
    float64: dict = field(default_factory=dict)
    other: dict = field(default_factory=dict)
    _saved: dict = field(default_factory=dict)

    def __enter__(self):
        for name in self.names:
            self.mp[name], self.float64[name], self.other[name] = 0, 0, 0
            original = getattr(gen, name)
            self._saved[name] = original
            setattr(gen, name, self._wrap(name, original))
        return self

    def _wrap(self, name, original):
        def counted(ctx, *args):
            if isinstance(ctx, mpmath.MPContext):
                self.mp[name] += 1
            elif ctx is FLOAT64:
                self.float64[name] += int(np.size(args[0])) if args else 1
            else:
                self.other[name] += 1
            return original(ctx, *args)
        return counted

    def __exit__(self, *exc):
        for name, original in self._saved.items():
            setattr(gen, name, original)
        return False

    @property
    def evaluations(self):
        """mpmath evaluations of E (by E or E_terms)."""
        return sum(self.mp.get(name, 0) for name in _E_NAMES)

    @property
    def derivative_evaluations(self):
        """mpmath evaluations of dE/dλ (by dE or E_terms)."""
        return sum(self.mp.get(name, 0) for name in _DE_NAMES)

    @property
    def float_samples(self):
        return sum(self.float64.values())

    @property
    def hyp0f1(self):
        """mpmath ``hyp0f1`` calls made inside the counted functions."""
        return sum(HYP0F1_CALLS.get(name, 0) * calls for name, calls in self.mp.items())


@dataclass(frozen=True)
class Measured:
    """A result with the wall-clock seconds and the work counters of computing it."""

    value: object
    seconds: float
    evaluations: int
    derivative_evaluations: int
    float_samples: int


def measure(fn, *args, names=E_FAMILY, **kwargs):
    """Run ``fn(*args, **kwargs)`` once, timed and counted."""
    with Counted(names) as c:
        t0 = time.perf_counter()
        value = fn(*args, **kwargs)
        seconds = time.perf_counter() - t0
    return Measured(value, seconds, c.evaluations, c.derivative_evaluations, c.float_samples)


def best_of(fn, repeat, *args, **kwargs):
    """Smallest wall-clock seconds of ``repeat`` runs (for sub-second timings)."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(*args, **kwargs)
        times.append(time.perf_counter() - t0)
    return min(times)


def seconds_per_E(dps, lam="26.3155150636", h="1.25743342968294"):
    """Seconds of one mpmath E(λ) evaluation at ``dps`` digits (best of a few batches).

    The default λ is λ_4 at S_f* = 3 (a typical root); values are parsed at ``dps``.
    """
    ctx = context(dps)
    z, hh = ctx.mpf(lam), ctx.mpf(h)
    batch = max(3, int(3000 / dps))
    return best_of(lambda: [gen.E(ctx, z, hh) for _ in range(batch)], 3) / batch


@functools.lru_cache(maxsize=8)
def reference_avalanche(sf, dps):
    """A fully evaluated Avalanche at ``dps`` digits, computed once per process (references
    only: timed runs always start from a fresh object)."""
    from slump.series.model.avalanche import Avalanche

    av = Avalanche(sf, dps=dps)
    av.errors()
    return av


def rel_error(value, reference, dps=60):
    """|value − reference| / |reference| computed at ``dps`` digits, as an mpf (errors
    of 1000-digit runs underflow a float)."""
    ctx = context(dps)
    ref = ctx.mpmathify(reference)
    diff = abs(ctx.mpmathify(value) - ref)
    return diff / abs(ref) if ref != 0 else diff


def max_rel_error(values, references, dps=60):
    """Largest relative error of paired values."""
    return max(rel_error(v, r, dps) for v, r in zip(values, references, strict=True))


def fit_exponent(x, y):
    """Least-squares slope of log y against log x (the observed growth exponent)."""
    lx, ly = np.log(np.asarray(x, float)), np.log(np.asarray(y, float))
    return float(np.polyfit(lx, ly, 1)[0])


def fmt(value, digits=4):
    """A number for a CSV cell: '' for None, %g otherwise."""
    if value is None:
        return ""
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value))
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, str):
        return value
    if hasattr(value, "_mpf_"):  # a real mpf of any mpmath context
        return value.context.nstr(value, digits, min_fixed=0, max_fixed=0) if value else "0"
    v = float(value)
    return "nan" if math.isnan(v) else f"{v:.{digits}g}"


def write_csv(path, columns, rows):
    """Write ``rows`` (dicts) with exactly the documented ``columns``; re-read the header.

    Raises AssertionError when a row has other keys than ``columns`` or the header
    read back differs (the README columns and the file cannot drift apart).
    """
    path = Path(path)
    for row in rows:
        assert tuple(row) == tuple(columns), (path.name, tuple(row), tuple(columns))
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow(columns)
        writer.writerows([[fmt(row[c]) for c in columns] for row in rows])
    with open(path, newline="", encoding="utf-8") as f:
        header = next(csv.reader(f))
    assert tuple(header) == tuple(columns), (path.name, header)
    return path


def read_csv(path):
    """Rows of a CSV written by :func:`write_csv`, as dicts of strings."""
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


@dataclass(frozen=True)
class Target:
    """One row of ``targets.csv``: a target of the cost report (docs/cost.md) and what was
    measured."""

    target: str
    measured: float | None
    goal: str
    met: bool
    note: str

    def row(self):
        return {"target": self.target, "measured": self.measured, "goal": self.goal,
                "met": self.met, "note": self.note}
