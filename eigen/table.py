"""Root tables λ_n, C_n, C'_n (paper table 1, (3.22)-(3.28)) on a grid of S_f*.

The grid ``S_f* = A + k (B − A)/(M − 1)`` is split into chunks of consecutive
points; each chunk is one continuation run (:func:`eigen.continuation.track`,
cold start at its first point) and is independent of the others, so chunks can
go to any :class:`concurrent.futures.Executor` (a local process pool by default;
``distributed.Client.get_executor()`` works the same way).  Each finished chunk
is appended to a CSV file at once, so an interrupted run is resumed by calling
again with the same arguments: points whose N rows are already in the file are
skipped.  Every number carries its error estimate (root: second precision;
C_n, C'_n: :func:`series.projection.project`); ``certify=True`` adds the
certified radius of :func:`eigen.certify.certify_roots`.
"""

import concurrent.futures
import csv
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path

import mpmath
from slump.series.projection import project

from .certify import certify_roots
from .continuation import track
from .errors import InputError
from .validate import check_count, check_dps, check_sf

COLUMNS = ("sf", "n", "lambda_re", "lambda_im", "lambda_error", "C_re", "C_im", "C_error",
           "Cprime_re", "Cprime_im", "Cprime_error", "radius", "iterations")
GUARD = 20


@dataclass(frozen=True)
class TableSpec:
    """What to compute: the grid, the number of roots, the digits, certification."""

    sf_from: str
    sf_to: str
    points: int
    n: int
    dps: int
    certify: bool = False

    def grid(self):
        """The grid values as decimal strings with ``dps + 10`` significant digits."""
        dps = check_dps(self.dps)
        check_count(self.n)
        if isinstance(self.points, bool) or not isinstance(self.points, int) or self.points < 1:
            raise InputError(f"points must be a positive integer, got {self.points!r}")
        with mpmath.workdps(dps + GUARD):
            a, b = check_sf(self.sf_from, dps), check_sf(self.sf_to, dps)
            if a <= 1 or b <= 1:
                raise InputError("S_f* must exceed 1 at both ends of the grid (no bypass "
                                 "stage otherwise)")
            if self.points > 1 and a == b:
                raise InputError("--sf-from and --sf-to must differ for more than one point")
            step = (b - a) / max(1, self.points - 1)
            return [mpmath.nstr(a + k * step, dps + 10) for k in range(self.points)]


def _fmt(x, dps):
    return mpmath.nstr(x, dps)


def _rows(point, modes, radii, iterations, sf_text, dps):
    rows = []
    for k, root in enumerate(point.roots):
        lam, C, P = root.value, modes.C[k], modes.Cprime[k]
        rows.append({
            "sf": sf_text, "n": str(root.n),
            "lambda_re": _fmt(mpmath.re(lam), dps), "lambda_im": _fmt(mpmath.im(lam), dps),
            "lambda_error": mpmath.nstr(root.error, 3),
            "C_re": _fmt(mpmath.re(C), dps), "C_im": _fmt(mpmath.im(C), dps),
            "C_error": mpmath.nstr(modes.C_error[k], 3),
            "Cprime_re": _fmt(mpmath.re(P), dps), "Cprime_im": _fmt(mpmath.im(P), dps),
            "Cprime_error": mpmath.nstr(modes.Cprime_error[k], 3),
            "radius": mpmath.nstr(radii[k], 3) if radii else "",
            "iterations": str(iterations[k])})
    return rows


def compute_chunk(sf_values, n, dps, certify=False):
    """Rows (dicts of strings, :data:`COLUMNS`) for consecutive grid values, by one
    continuation run; also the E evaluations it cost.  Picklable for executors."""
    path = track(sf_values, n, dps)
    rows = []
    for sf_text, point in zip(sf_values, path.points, strict=True):
        radii = certify_roots(point) if certify else None
        rows += _rows(point, project(point), radii,
                      [r.newton_steps for r in point.roots], sf_text, dps)
    return rows, path.evaluations


def read_rows(path):
    """Rows of an existing table CSV (empty if the file does not exist)."""
    path = Path(path)
    if not path.exists():
        return []
    with path.open(newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _done_points(rows, n):
    counts = {}
    for row in rows:
        counts[row["sf"]] = counts.get(row["sf"], 0) + 1
    return {sf for sf, c in counts.items() if c >= n}


def _append(path, rows):
    new = not path.exists() or path.stat().st_size == 0
    with path.open("a", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        if new:
            writer.writeheader()
        writer.writerows(rows)


def _pending_chunks(grid, done, size):
    """Runs of consecutive not-yet-computed grid values, cut into chunks of ``size``."""
    chunks, run = [], []
    for sf in grid + [None]:
        if sf is not None and sf not in done:
            run.append(sf)
            continue
        chunks += [run[i:i + size] for i in range(0, len(run), size)]
        run = []
    return chunks


class _Progress:
    def __init__(self, total, done, stream):
        self.total, self.done, self.stream = total, done, stream

    def update(self, k):
        self.done += k
        if self.stream is not None:
            pct = 100 * self.done // max(1, self.total)
            self.stream.write(f"\rslump table: {self.done}/{self.total} points ({pct}%)")
            if self.done >= self.total:
                self.stream.write("\n")
            self.stream.flush()


def build_table(spec, out, *, executor=None, chunk_size=None, progress=sys.stderr):
    """Compute (or finish) the table ``spec`` into the CSV file ``out``.

    Returns (rows in grid order, E evaluations spent in this call).  With
    ``executor=None`` a local ProcessPoolExecutor is used.
    """
    grid, out = spec.grid(), Path(out)
    done = _done_points(read_rows(out), spec.n) & set(grid)
    size = chunk_size or max(2, math.ceil(len(grid) / (os.cpu_count() or 1)))
    chunks = _pending_chunks(grid, done, size)
    bar = _Progress(len(grid), len(done), progress)
    bar.update(0)
    evaluations = 0
    if chunks:
        own = executor is None
        pool = concurrent.futures.ProcessPoolExecutor() if own else executor
        try:
            futures = {pool.submit(compute_chunk, c, spec.n, spec.dps, spec.certify): c
                       for c in chunks}
            for fut in concurrent.futures.as_completed(futures):
                rows, cost = fut.result()
                _append(out, rows)
                evaluations += cost
                bar.update(len(futures[fut]))
        finally:
            if own:
                pool.shutdown()
    return _sorted_rows(read_rows(out), grid, spec.n), evaluations


def _sorted_rows(rows, grid, n):
    order = {sf: i for i, sf in enumerate(grid)}
    keep = {}
    for row in rows:
        if row["sf"] in order:
            keep[(row["sf"], int(row["n"]))] = row
    return [keep[sf, k] for sf in grid for k in range(1, n + 1) if (sf, k) in keep]


def write_csv(path, rows):
    """Rewrite ``path`` with ``rows`` (grid order), atomically via a temporary file."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    tmp.replace(path)
