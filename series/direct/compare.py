"""Error norms of another solver's time series against a reference of the full problem, and the
direct milestones against the semi-analytic solution of paper §3 (:func:`slump.avalanche`).

A file value is flagged when it differs from the reference by more than the combined error bar
(reference error + the file's own ``*_err`` column when present) plus ``rel_tol`` times the
reference scale of that column.  A file written by ``slump reference`` with the same resolutions
reproduces the reference bit for bit: all norms are exactly zero.  Several files at several
resolutions are studied for their order of accuracy by :mod:`series.direct.verification`.
"""

import math
from dataclasses import dataclass

import numpy as np

from .reference import FIELD_OF
from .summary import MILESTONES


@dataclass(frozen=True)
class ColumnReport:
    """Norms of file - reference for one column; ``worst`` is max |diff| / tolerance."""

    name: str
    max_abs: float
    rms: float
    worst: float
    flagged: bool


@dataclass(frozen=True)
class ComparisonReport:
    """Per-column norms over ``count`` sample times; ``flagged`` if any column is."""

    path: str
    sf: float
    count: int
    columns: tuple

    @property
    def flagged(self):
        return any(c.flagged for c in self.columns)


def _column_report(name, diff, tolerance):
    worst = float(np.max(np.abs(diff) / tolerance))
    return ColumnReport(name, float(np.max(np.abs(diff))), float(np.sqrt(np.mean(diff**2))),
                        worst, bool(worst > 1.0))


def compare_table(table, path, sf, ref, rel_tol=0.0):
    """Compare a series table read from ``path`` (times ``t``, ``columns``, ``values``,
    ``errors``: a :class:`~slump.series.app.output.reference.SeriesTable`) with the
    reference ``ref`` (a :class:`~series.direct.reference.SeriesEstimate` at the table's own
    sample times)."""
    reports = []
    for name, values, errors in zip(table.columns, table.values, table.errors, strict=True):
        field = FIELD_OF[name]
        ref_val = np.asarray(getattr(ref.values, field), float)
        ref_err = np.asarray(getattr(ref.errors, field), float)
        scale = max(float(np.max(np.abs(ref_val))), 1e-300)
        tol = ref_err + (0.0 if errors is None else np.abs(errors)) + rel_tol * scale
        tol = np.maximum(tol, 1e-300)
        reports.append(_column_report(name, values - ref_val, tol))
    return ComparisonReport(str(path), float(sf), len(table.t), tuple(reports))


@dataclass(frozen=True)
class Agreement:
    """direct - semi-analytic for one milestone, with the combined error bar.

    ``within_error`` means |difference| ≤ ``factor`` × combined error (only expected where
    the semi-analytic value is exact: entrainment and bypass; for t_a, S_a the difference is
    the error of the closure (3.31)).  Field names: those of
    :data:`slump.series.quantities.names.AGREEMENT`."""

    name: str
    direct: float
    direct_error: float
    semi_analytic: float
    semi_analytic_error: float
    difference: float
    combined_error: float
    within_error: bool

    def as_dict(self):
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def _semi(av, name):
    """(value, error) of the semi-analytic milestone at its own precision (None if absent)."""
    est = getattr(av, name)
    if est is None or est.value == math.inf:
        return None
    return est.value, est.error


def against_semianalytic(m, av, factor=1.0):
    """Agreement for every milestone present in both the direct result ``m`` and ``av``."""
    out = []
    for name in MILESTONES:
        direct, semi = getattr(m, name), _semi(av, name)
        if direct is None or semi is None:
            continue
        if isinstance(direct.value, float):  # a double-precision solver: compare in doubles
            semi = float(semi[0]), float(semi[1])
        diff = direct.value - semi[0]
        combined = direct.error + semi[1]
        out.append(Agreement(name, direct.value, direct.error, semi[0], semi[1], diff, combined,
                             bool(abs(diff) <= factor * combined)))
    return tuple(out)
