"""Order of accuracy of another solver from its time series at several resolutions.

A verifier runs their solver at resolutions h_1 < h_2 < h_3 < ... (a representative spacing:
Δt, 1/N, ...; smaller is finer) and writes one series file per run.  Per variable (S, h, q,
γ_b, u_s) and per file, against the reference sampled at the file's own times:

- error norms over time, e = file - reference: L1 and L2 (trapezoidal in t, divided by the
  time span) and L∞; and the errors at the samples nearest t_e*, t_d*, t_a* (those inside
  the file's time span);
- the observed order between successive resolutions, p = ln(E_coarse/E_fine)/ln(h_c/h_f),
  for each norm;

and, from the three finest files alone at their common times (what a verifier without a
reference would do, Roache 1994, *J. Fluids Eng.* 116:405; Celik et al. 2008, *J. Fluids
Eng.* 130:078001):

- the observed order p_R = ln(‖φ_3 - φ_2‖/‖φ_2 - φ_1‖)/ln r (L2 norms of differences; for
  unequal ratios r_21 ≠ r_32 the fixed-point form of Celik et al., eq. (4));
- the Richardson extrapolation φ_ext = φ_1 + (φ_1 - φ_2)/(r_21^p_R - 1), and its error
  norms against the reference;
- Roache's grid-convergence index of the finest file, GCI = F_s |φ_2 - φ_1|/(r_21^p_R - 1)
  with F_s = 1.25 (three or more grids), as a band over time (L∞ reported), next to the
  finest file's actual L∞ error.

The data "look asymptotic" when the observed orders of successive pairs agree within
:data:`ORDER_SPREAD` (L2 norms), the reference-free p_R agrees with them within the same
margin, and the finest file's error is at least :data:`BAR_MARGIN` times the reference's own
error bar (else the comparison measures the reference, not the file).
"""

import math
from dataclasses import dataclass

import numpy as np
from slump.eigen.errors import InputError

from .reference import FIELD_OF

#: observed orders of successive pairs that agree within this count as one order.
ORDER_SPREAD = 0.2
#: the finest file's L∞ error must exceed the reference bar this many times.
BAR_MARGIN = 10.0
#: Roache's safety factor for three or more grids.
GCI_SAFETY = 1.25
NORMS = ("L1", "L2", "Linf")
MILESTONE_TIMES = ("te", "td", "ta")


@dataclass(frozen=True)
class RunFile:
    """One file of the study: its path, resolution and table (:class:`SeriesTable`)."""

    path: str
    resolution: float
    table: object


@dataclass(frozen=True)
class VariableStudy:
    """The study of one variable (see the module docstring); per-file lists are in the
    order of decreasing resolution spacing (coarsest first)."""

    name: str
    norms: tuple
    at_milestones: tuple
    orders: tuple
    reference_bar: float
    richardson_order: float | None
    richardson_norms: dict | None
    gci: float | None
    finest_error: float
    asymptotic: bool
    reasons: tuple

    def as_dict(self):
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


@dataclass(frozen=True)
class Study:
    """The convergence study of several files against one reference."""

    sf: float
    files: tuple
    variables: tuple

    @property
    def asymptotic(self):
        return all(v.asymptotic for v in self.variables)


def order_files(files):
    """The files sorted coarsest first; InputError on repeated or missing resolutions."""
    for f in files:
        if f.resolution is None or not (math.isfinite(f.resolution) and f.resolution > 0):
            raise InputError(f"{f.path}: no resolution (give a '{'resolution'}' column or "
                             "--resolutions)")
    ordered = sorted(files, key=lambda f: -f.resolution)
    spacings = [f.resolution for f in ordered]
    if len(set(spacings)) != len(spacings):
        raise InputError(f"two files have the same resolution {spacings}; each file must be "
                         "a different resolution")
    return tuple(ordered)


def _weights(t):
    """Trapezoidal weights in t normalised to sum 1 (equal weights for a single time)."""
    t = np.asarray(t, float)
    if len(t) < 2 or t[-1] == t[0]:
        return np.full(len(t), 1.0 / len(t))
    order = np.argsort(t)
    ts = t[order]
    w = np.zeros(len(t))
    gaps = np.diff(ts)
    w_sorted = np.concatenate(([gaps[0]], gaps[:-1] + gaps[1:], [gaps[-1]])) / 2
    w[order] = w_sorted
    return w / w.sum()


def norms(e, t):
    """{"L1", "L2", "Linf"} of the error samples ``e`` at times ``t``."""
    e = np.abs(np.asarray(e, float))
    w = _weights(t)
    return {"L1": float(w @ e), "L2": float(math.sqrt(w @ e**2)), "Linf": float(np.max(e))}


def observed(e_coarse, e_fine, ratio):
    """ln(e_coarse/e_fine)/ln(ratio); None where an error vanishes."""
    if not (e_coarse > 0 and e_fine > 0 and ratio > 1):
        return None
    return math.log(e_coarse / e_fine) / math.log(ratio)


def richardson_order(d21, d32, r21, r32, iterations=100):
    """Observed order from the difference norms of three grids (Celik et al. 2008,
    eqs. (3)-(4): fixed point for unequal refinement ratios); None if undefined."""
    if not (d21 > 0 and d32 > 0):
        return None
    s = 1.0 if d32 / d21 > 0 else -1.0
    p = abs(math.log(d32 / d21)) / math.log(r21)
    for _ in range(iterations):
        q = math.log((r21**p - s) / (r32**p - s)) if r21 != r32 else 0.0
        new = abs(math.log(d32 / d21) + q) / math.log(r21)
        if abs(new - p) <= 1e-12:
            return new
        p = new
    return p


def _nearest(t, times):
    return int(np.argmin(np.abs(np.asarray(times) - t)))


def _variable_errors(files, name, ref, ref_times):
    """Per file: (times, file values, reference values, reference bars)."""
    index = {float(t): k for k, t in enumerate(ref_times)}
    field = FIELD_OF[name]
    out = []
    for f in files:
        col = f.table.columns.index(name)
        k = [index[float(t)] for t in f.table.t]
        out.append((np.asarray(f.table.t, float), np.asarray(f.table.values[col], float),
                    np.asarray(getattr(ref.values, field), float)[k],
                    np.asarray(getattr(ref.errors, field), float)[k]))
    return out


def _common(files, name):
    """The three finest files' values at their common times: (times, φ_1, φ_2, φ_3)."""
    finest = files[-3:][::-1]
    common = set.intersection(*(set(map(float, f.table.t)) for f in finest))
    if not common:
        return None
    times = np.array(sorted(common))
    cols = []
    for f in finest:
        lookup = dict(zip(map(float, f.table.t), f.table.values[f.table.columns.index(name)],
                          strict=True))
        cols.append(np.array([lookup[t] for t in times]))
    return (times, *cols)


def _richardson(files, name, ref_of):
    """(p_R, norms of φ_ext - reference, GCI band L∞) from the three finest files."""
    if len(files) < 3:
        return None, None, None
    common = _common(files, name)
    if common is None:
        return None, None, None
    times, p1, p2, p3 = common
    h1, h2, h3 = (f.resolution for f in files[-3:][::-1])
    r21, r32 = h2 / h1, h3 / h2
    d21, d32 = norms(p2 - p1, times)["L2"], norms(p3 - p2, times)["L2"]
    p = richardson_order(d21, d32, r21, r32)
    if p is None or p <= 0:
        return p, None, None
    ext = p1 + (p1 - p2) / (r21**p - 1)
    gci = GCI_SAFETY * np.abs(p2 - p1) / (r21**p - 1)
    return p, norms(ext - ref_of(times), times), float(np.max(gci))


def study_variable(files, name, ref, ref_times, milestones):
    """The :class:`VariableStudy` of ``name`` (files coarsest first)."""
    errs = _variable_errors(files, name, ref, ref_times)
    per_file = [norms(v - r, t) for t, v, r, _ in errs]
    at = []
    for t, v, r, _ in errs:
        row = {}
        for key in MILESTONE_TIMES:
            mt = getattr(milestones, key)
            if mt is not None and t.min() <= float(mt.value) <= t.max():
                k = _nearest(float(mt.value), t)
                row[key] = {"t": float(t[k]), "error": float(abs(v[k] - r[k]))}
        at.append(row)
    orders = []
    for k in range(len(files) - 1):
        ratio = files[k].resolution / files[k + 1].resolution
        orders.append({n: observed(per_file[k][n], per_file[k + 1][n], ratio) for n in NORMS})
    bar = float(max(np.max(b) for *_, b in errs))
    field = FIELD_OF[name]
    ref_lookup = dict(zip(map(float, ref_times), np.asarray(getattr(ref.values, field), float),
                          strict=True))
    p_r, rich, gci = _richardson(files, name, lambda ts: np.array([ref_lookup[t] for t in ts]))
    finest = per_file[-1]["Linf"]
    asymptotic, reasons = _asymptotic(orders, p_r, finest, bar)
    return VariableStudy(name, tuple(per_file), tuple(at), tuple(orders), bar, p_r, rich, gci,
                         finest, asymptotic, reasons)


def _asymptotic(orders, p_r, finest, bar):
    """Whether the data look asymptotic, and the reasons when not."""
    reasons = []
    l2 = [o["L2"] for o in orders]
    if len(l2) < 2:
        reasons.append("fewer than three files: one observed order cannot be checked")
    if any(p is None for p in l2):
        reasons.append("an error vanishes: no observed order")
    elif len(l2) >= 2 and max(l2) - min(l2) > ORDER_SPREAD:
        reasons.append(f"observed orders {', '.join(f'{p:.2f}' for p in l2)} differ by more "
                       f"than {ORDER_SPREAD}")
    if p_r is None:
        reasons.append("no reference-free order from the three finest files")
    elif l2 and l2[-1] is not None and abs(p_r - l2[-1]) > ORDER_SPREAD:
        reasons.append(f"the reference-free order {p_r:.2f} differs from the observed "
                       f"{l2[-1]:.2f}")
    if not finest >= BAR_MARGIN * bar:
        reasons.append(f"the finest error {finest:.2e} is within {BAR_MARGIN:g}x the "
                       f"reference's error bar {bar:.2e}")
    return not reasons, tuple(reasons)


def study(files, ref, ref_times, milestones, sf):
    """The :class:`Study` of the variables present in every file."""
    files = order_files(files)
    names = [c for c in files[0].table.columns if all(c in f.table.columns for f in files)]
    if not names:
        raise InputError("the files share no value column (S, h, q, gamma_b, u_s)")
    return Study(float(sf), files, tuple(study_variable(files, n, ref, ref_times, milestones)
                                         for n in names))
