"""Root tables λ_n, C_n, C'_n (paper table 1, (3.22)-(3.28)) on a grid of S_f*.

The grid ``S_f* = A + k (B − A)/(M − 1)`` is split into chunks of consecutive points;
each chunk is one continuation run (:func:`eigen.continuation.track`, cold start at
its first point), independent of the others, so chunks can go to any
:class:`concurrent.futures.Executor`: a local pool of worker processes by default,
a thread pool, or ``distributed.Client(...).get_executor()`` for a dask cluster.

The table file (:class:`TableFile`) is written so that it cannot be corrupted:

* its first line records the settings (grid, n, dps or rtol, certify, variant, slump
  version, format version) as JSON after ``# slump table``; a resume with other
  settings is refused and says which differ;
* rows are appended whole, one write and one fsync per finished chunk; a write that
  fails (a full disk) is cut back to the last whole row, and a torn last row left by a
  killed process is detected and dropped when the file is opened again;
* each row ends in a check (16 hex digits of a SHA-256 over the settings line and the
  row): a resume keeps only rows whose check matches, in the order they were written
  (every point once, its roots n = 1..N); an edited, invented or duplicated row is
  refused, never carried into the output;
* the file is locked (:func:`slump.series.app.files.locked`, a ``filelock`` lock) while a
  sweep writes it: a second writer is refused;
* resuming computes only the grid points whose N rows are not in the file yet; the
  file is read line by line, never whole.

Rows are appended in the order chunks finish; when the last point is in, the file is
rewritten in grid order (sorted by ``sf`` then ``n``, atomically: a reader sees the file
before or after), so a finished table, after a parallel run or a resumed one, is in grid
order.  The columns are named by :mod:`slump.series.quantities.names`.  Every number is
printed by the enclosure rule (:func:`eigen.enclose.enclose`): the truth lies within
``*_error`` of the printed λ, C, C'.  With ``certify`` each point's roots are proven
(:func:`eigen.certify.certify_first` at the exact grid value): λ, C, C' are the midpoints
of their balls, every ``*_error`` is a proven radius (for λ, that of its Krawczyk disc),
and ``proven`` is ``1`` (the first n roots are proven to be all the roots of a circle
whose count is proven); uncertified rows have ``proven`` ``0``.  Ctrl-C cancels the queued
chunks, stops the local workers and keeps every row written; the local workers also exit
if the parent dies.  :class:`TableResult` is what :func:`slump.table` returns and
:func:`read_table` reads back (also from a file of an earlier format whose only change
is names).
"""

import concurrent.futures
import csv
import hashlib
import io
import json
import math
import multiprocessing
import os
import re
import signal
import threading
from dataclasses import dataclass
from pathlib import Path

import mpmath
from slump.eigen.accuracy import check_dps
from slump.eigen.enclose import enclose_complex
from slump.eigen.errors import InputError
from slump.eigen.estimate import Estimate
from slump.eigen.inputs import read_count, read_real
from slump.eigen.validate import check_count, check_excess
from slump.series.app.files import Appender, atomic_text, locked
from slump.series.app.results import ItemsResult
from slump.series.quantities import frames, names
from slump.series.quantities.records import version

COLUMNS = (names.SF, names.N,
           *(c for q in names.MODE for c in (*names.parts_of(q), names.error_of(q))),
           names.PROVEN, names.ITERATIONS)
#: the columns of the file: the values and each row's check (:func:`row_check`).
FILE_COLUMNS = (*COLUMNS, "check")
#: longest line of a table file read (a row at 5000 digits has about 40 kB).
LINE_MAX = 1 << 20
_COUNT = re.compile(r"[1-9][0-9]{0,5}", re.ASCII)
#: first characters of the settings line of a table file.
SETTINGS_MARK = "# slump table "
#: 5: one vocabulary of names and one error per number (the ``radius`` column, equal to
#: ``lambda_error`` in a certified row, is gone); 4: each row's check.
FORMAT_VERSION = 5
#: digits of the grid values beyond the table's dps.
GRID_GUARD = 10
#: largest number of grid points.
POINTS_MAX = 100_000
#: most grid points per chunk by default (a chunk's rows are written when it ends).
CHUNK_MAX = 64
#: seconds between checks for finished chunks (and for Ctrl-C).
POLL = 0.2


@dataclass(frozen=True)
class TableSpec:
    """What to compute: the grid, the number of roots, the digits (``dps``; ``rtol``
    when the digits came from a relative tolerance), certification."""

    sf_from: str
    sf_to: str
    points: int
    n: int
    dps: int
    certify: bool = False
    rtol: float | None = None

    def grid(self):
        """The grid values as decimal strings with ``dps + 10`` significant digits, plus the
        digits that S_f* − 1 cancels at the end nearer 1 (so that every grid value keeps
        ``dps + 10`` digits of S_f* − 1: 1 + 1e-300 stays above 1)."""
        check_dps(self.dps)
        check_count(self.n)
        if self.certify:
            from slump.eigen.certify import check_certify

            check_certify(self.rtol, self.n)
        read_count(self.points, "points", 1, POINTS_MAX)
        a, b = read_real(self.sf_from, "sf_from"), read_real(self.sf_to, "sf_to")
        if a.compare(1) <= 0 or b.compare(1) <= 0:
            raise InputError("S_f* must exceed 1 at both ends of the grid (no bypass "
                             "stage otherwise)")
        check_excess(a)
        check_excess(b)
        if self.points > 1 and a.fraction == b.fraction:
            raise InputError("the two ends of the grid must differ for more than one point")
        digits = self.dps + GRID_GUARD + max(a.cancelled_digits(), b.cancelled_digits())
        ctx = mpmath.MPContext()
        ctx.dps = digits + max(a.digits or 0, b.digits or 0)
        lo, hi = a.at(digits), b.at(digits)
        step = (ctx.mpf(hi) - lo) / max(1, self.points - 1)
        return [ctx.nstr(lo + k * step, digits) for k in range(self.points)]

    def settings(self):
        """What a table file records about how it was computed."""
        return {"format_version": FORMAT_VERSION, "slump": version(),
                "sf_from": str(self.sf_from), "sf_to": str(self.sf_to),
                "points": self.points, "n": self.n, "dps": self.dps,
                "rtol": None if self.rtol is None else repr(float(self.rtol)),
                "certify": bool(self.certify), "variant": None}


# --- computing one chunk -----------------------------------------------------------------
def _cells(value, error, digits):
    """(re, im, error) strings of a real or complex number by the enclosure rule (the parts
    taken exactly, never rounded by arithmetic)."""
    im = getattr(value, "imag", 0)  # mpc of any context (a private one's is no mpmath.mpc)
    p = enclose_complex(value.real, im, error, digits)
    return p["re"], p["im"], p["error"]


def _row(sf_text, n, lam, C, Cprime, proven, steps, digits):
    """One row of Estimates λ, C, C' (their errors proven radii when ``proven``)."""
    cells = (sf_text, str(n), *_cells(lam.value, lam.error, digits),
             *_cells(C.value, C.error, digits), *_cells(Cprime.value, Cprime.error, digits),
             str(int(proven)), str(steps))
    return dict(zip(COLUMNS, cells, strict=True))


def _estimated_rows(point, sf_text, digits):
    from slump.eigen.projection import project

    modes = project(point)
    return [_row(sf_text, root.n, Estimate(root.value, root.error),
                 Estimate(modes.C[k], modes.C_error[k]),
                 Estimate(modes.Cprime[k], modes.Cprime_error[k]), False, root.newton_steps,
                 digits)
            for k, root in enumerate(point.roots)]


def _certified_rows(point, sf_text, n, dps, digits):
    """Rows of the first ``n`` roots proven at the exact grid value ``sf_text``, the
    continuation roots (at least n + 2) only starting points."""
    from slump.eigen.certify import certify_first, mode_estimates

    cert = certify_first(read_real(sf_text, "S_f*"), [r.value for r in point.roots], n, dps)
    ctx = mpmath.MPContext()
    ctx.dps = dps + GRID_GUARD + 10
    return [_row(sf_text, m.n, *mode_estimates(m, ctx), True, root.newton_steps, digits)
            for m, root in zip(cert.modes[:n], point.roots)]


def compute_chunk(sf_values, n, dps, certify=False, digits=None):
    """Rows (dicts of strings, :data:`COLUMNS`) for consecutive grid values by one
    continuation run, printed to ``digits`` (default ``dps``) significant digits; also
    the E evaluations it cost.  Picklable for executors."""
    from slump.eigen.continuation import track  # the root finder: imported where it works

    # certified: two roots more as starting points, so that they end past the pair
    path = track(sf_values, n + 2 if certify else n, dps)
    rows = []
    for sf_text, point in zip(sf_values, path.points, strict=True):
        if certify:
            rows += _certified_rows(point, sf_text, n, dps, digits or dps)
        else:
            rows += _estimated_rows(point, sf_text, digits or dps)
    return rows, path.evaluations


# --- the table file ----------------------------------------------------------------------
def _csv_line(cells):
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow(cells)
    return buf.getvalue()


def _settings_line(settings):
    return SETTINGS_MARK + json.dumps(settings, sort_keys=True) + "\n"


def row_check(settings_line, cells):
    """The check of a row: 16 hex digits of the SHA-256 of the file's settings line and the
    row's value cells (so that a row edited, invented, or taken from a table of other
    settings is seen)."""
    text = settings_line + _csv_line(cells)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


class TableFile:
    """An open, locked table file: its settings checked, every kept row checked, a torn
    tail dropped, the points already complete in :attr:`done`.  Use as a context manager.

    A row is kept only if it is whole UTF-8 text with the fields of :data:`FILE_COLUMNS`,
    its check (:func:`row_check`) matches, and it continues the rows n = 1, 2, ... of a
    grid point not seen before; the last point may be incomplete (a run was killed while
    writing it) and is dropped with a torn last line.  Any other row — edited, junk, a
    duplicate point, a point cut short in the middle — is refused (InputError naming the
    line): its values would otherwise be carried into the output.
    """

    def __init__(self, spec, path, what="--out"):
        self.spec, self.path, self.what = spec, Path(path), what
        self.grid = spec.grid()
        self.settings_line = _settings_line(spec.settings())
        self.done = set()
        #: rows dropped from the tail when the file was opened (a torn or partial point).
        self.dropped = 0
        self._lock = self._appender = None

    def __enter__(self):
        self._lock = locked(self.path, self.what)
        fd = self._lock.__enter__()
        try:
            self._appender = Appender(fd)
            self.done, end = self._scan()
            os.ftruncate(fd, end)
            if end == 0:
                self._appender.append(self.settings_line + _csv_line(FILE_COLUMNS))
        except BaseException:
            self._lock.__exit__(None, None, None)
            raise
        return self

    def __exit__(self, *exc):
        return self._lock.__exit__(*exc)

    def _refuse(self, line_no, why):
        return InputError(f"{self.what} {self.path}: line {line_no} {why}, so resuming "
                          "cannot trust the file; choose another file")

    def _lines(self, fh):
        """(line number, bytes) of every line, each at most :data:`LINE_MAX` bytes."""
        line_no = 0
        while raw := fh.readline(LINE_MAX + 1):
            line_no += 1
            if len(raw) > LINE_MAX:
                raise self._refuse(line_no, f"is longer than {LINE_MAX} bytes (not a row)")
            yield line_no, raw

    def _scan(self):
        """(points complete in the file, offset to keep): everything after the last whole
        row of the last complete point is dropped.  InputError for a foreign or damaged
        file or for other settings."""
        grid, n = set(self.grid), self.spec.n
        done, offset, point_start, current, count = set(), 0, 0, None, n
        with open(self.path, "rb") as fh:
            for line_no, raw in self._lines(fh):
                if not raw.endswith(b"\n"):
                    self.dropped += line_no > 2  # torn while written: only the last line
                    break
                if line_no <= 2:
                    self._check_head(line_no, raw)
                    offset += len(raw)
                    continue
                sf, k = self._row(line_no, raw, grid)
                if sf != current:
                    if count != n:
                        raise self._refuse(line_no - 1, f"ends the point S_f* = {current} "
                                           f"after {count} of its {n} rows")
                    if sf in done:
                        raise self._refuse(line_no, f"repeats the point S_f* = {sf}")
                    current, count, point_start = sf, 0, offset
                if k != count + 1:
                    raise self._refuse(line_no, f"holds root n = {k} of S_f* = {sf} where "
                                       f"n = {count + 1} is due")
                count += 1
                if count == n:
                    done.add(sf)
                offset += len(raw)
        if count != n:
            self.dropped += count
            offset = point_start
        return done, offset

    def _check_head(self, line_no, raw):
        text = raw.decode("utf-8", errors="replace")
        if line_no == 1:
            self._check_settings(text)
        elif text != _csv_line(FILE_COLUMNS):
            raise InputError(f"{self.what} {self.path}: line 2 is not the header of a slump "
                             f"table (format version {FORMAT_VERSION})")

    def _row(self, line_no, raw, grid):
        """(S_f*, n) of a whole row, checked."""
        try:
            cells = next(csv.reader([raw.decode("utf-8")]), [])
        except UnicodeDecodeError:
            raise self._refuse(line_no, "is not UTF-8 text") from None
        except csv.Error as exc:
            raise self._refuse(line_no, f"is not a CSV row ({exc})") from None
        if len(cells) != len(FILE_COLUMNS):
            raise self._refuse(line_no, f"has {len(cells)} fields, a row {len(FILE_COLUMNS)}")
        if cells[-1] != row_check(self.settings_line, cells[:-1]):
            raise self._refuse(line_no, "does not match its check (the row was changed or "
                               "added after it was written)")
        if cells[0] not in grid or not _COUNT.fullmatch(cells[1]):
            raise self._refuse(line_no, "is not a row of this grid")
        return cells[0], int(cells[1])

    def _check_settings(self, text):
        if not text.startswith(SETTINGS_MARK):
            raise InputError(f"{self.what} {self.path} exists and is not a slump table file "
                             f"(its first line does not start with {SETTINGS_MARK.strip()!r}); "
                             "choose another file")
        try:
            recorded = json.loads(text[len(SETTINGS_MARK):])
        except json.JSONDecodeError:
            raise InputError(f"{self.what} {self.path}: the settings line is damaged") from None
        wanted = self.spec.settings()
        differ = [f"{k} {json.dumps(recorded.get(k))} (now {json.dumps(v)})"
                  for k, v in wanted.items() if recorded.get(k) != v]
        if differ:
            raise InputError(f"{self.what} {self.path} was computed with other settings: "
                             f"{', '.join(differ)}; resume with the same settings or choose "
                             "another file")
        if text != self.settings_line:
            raise self._refuse(1, "(the settings) was changed after it was written")

    def finish(self):
        """Rewrite the file in grid order (atomically) once every point is in it; a file
        already in grid order is left as it is."""
        rows = read_rows(self.path)
        ordered = _sorted_rows(rows, self.grid, self.spec.n)
        if len(ordered) != len(self.grid) * self.spec.n or ordered == rows:
            return
        with atomic_text(self.path) as fh:
            fh.write(self.settings_line + _csv_line(FILE_COLUMNS))
            fh.writelines(self._line([r[c] for c in COLUMNS]) for r in ordered)

    def append(self, rows):
        """Append ``rows`` (dicts of strings) whole, synced to disk (an OSError names the
        file; the file is left ending in a whole row)."""
        try:
            self._appender.append("".join(self._line([r[c] for c in COLUMNS]) for r in rows))
        except OSError as exc:
            raise OSError(exc.errno, exc.strerror, str(self.path)) from exc

    def _line(self, cells):
        return _csv_line([*cells, row_check(self.settings_line, cells)])


def is_table_file(path):
    """Whether the file ``path`` is a table file slump wrote (its settings line)."""
    try:
        with open(path, "rb") as fh:
            return fh.read(len(SETTINGS_MARK)) == SETTINGS_MARK.encode("ascii")
    except OSError:
        return False


def read_rows(path):
    """Rows of a table file as dicts of strings (empty if the file does not exist);
    read line by line."""
    path = Path(path)
    if not path.exists():
        return []
    with path.open(newline="", encoding="utf-8") as f:
        first = f.readline()
        if not first.startswith(SETTINGS_MARK):
            f.seek(0)
        return [{c: row[c] for c in COLUMNS} for row in csv.DictReader(f)
                if None not in row.values() and len(row) == len(FILE_COLUMNS)]


# --- the sweep ---------------------------------------------------------------------------
def pending_chunks(grid, done, size):
    """Runs of consecutive not-yet-computed grid values, cut into chunks of ``size``."""
    chunks, run = [], []
    for sf in grid + [None]:
        if sf is not None and sf not in done:
            run.append(sf)
            continue
        chunks += [run[i:i + size] for i in range(0, len(run), size)]
        run = []
    return chunks


def default_chunk_size(points, workers=None):
    """A few chunks per worker, each of at most :data:`CHUNK_MAX` points (at least 2:
    a chunk's first point is a cold start)."""
    workers = workers or os.cpu_count() or 1
    return max(2, min(CHUNK_MAX, math.ceil(points / (4 * workers))))


def _watch_parent():
    """In a worker: exit as soon as the parent process is gone (it was killed)."""
    parent = multiprocessing.parent_process()
    while parent is not None and parent.is_alive():
        threading.Event().wait(0.5)
    os._exit(1)


def _init_worker():
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # terminate() stops a worker at once
    threading.Thread(target=_watch_parent, daemon=True).start()


def start_method():
    """How local workers start: ``forkserver`` where the platform has it (a clean,
    single-threaded server forks them: safe under a threaded parent), else ``spawn``;
    never a fork of the parent itself."""
    return "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() \
        else "spawn"


class WorkerPool(concurrent.futures.ProcessPoolExecutor):
    """Local worker processes (started by :func:`start_method`) that ignore Ctrl-C (the
    parent stops them), exit when the parent dies, and can be stopped at once with
    :meth:`terminate`."""

    def __init__(self, workers=None):
        context = multiprocessing.get_context(start_method())
        if start_method() == "forkserver":
            context.set_forkserver_preload([__name__])
        super().__init__(workers or os.cpu_count() or 1, mp_context=context,
                         initializer=_init_worker)

    def terminate(self):
        """Cancel the queued chunks and stop the workers now (a chunk being computed is
        abandoned)."""
        stop = getattr(super(), "terminate_workers", None)  # Python >= 3.14
        if stop is not None:
            stop()
        else:
            for process in list((self._processes or {}).values()):
                process.terminate()
        self.shutdown(wait=True, cancel_futures=True)


def sweep(spec, table, *, executor=None, workers=None, chunk_size=None, progress=None,
          digits=None):
    """Compute the points of ``spec`` missing from the open :class:`TableFile` ``table``
    and append them; returns the E evaluations spent.

    ``executor`` runs the chunks (default: a :class:`WorkerPool` of ``workers``
    processes, one per core by default); ``progress`` is an
    object with ``update(points)``; ``digits`` the significant digits printed (default
    ``spec.dps``).  An exception or Ctrl-C cancels the queued chunks (and stops the
    local workers); the rows already appended stay.
    """
    chunks = pending_chunks(table.grid, table.done, chunk_size
                            or default_chunk_size(len(table.grid), workers))
    if not chunks:
        table.finish()
        return 0
    own = executor is None
    pool = WorkerPool(min(workers or os.cpu_count() or 1, len(chunks))) if own else executor
    pending, evaluations = {}, 0
    try:
        for c in chunks:
            pending[pool.submit(compute_chunk, c, spec.n, spec.dps, spec.certify,
                                digits)] = c
        while pending:
            finished, _ = concurrent.futures.wait(
                pending, timeout=POLL, return_when=concurrent.futures.FIRST_COMPLETED)
            for fut in finished:
                chunk = pending.pop(fut)
                rows, cost = fut.result()
                table.append(rows)
                evaluations += cost
                if progress is not None:
                    progress.update(len(chunk))
    except BaseException:
        for fut in pending:
            fut.cancel()
        if own:
            pool.terminate()
        raise
    if own:
        pool.shutdown()
    table.finish()
    return evaluations


def build_table(spec, out, *, executor=None, chunk_size=None, progress=None, collect=True,
                what="--out", digits=None):
    """Compute (or finish) the table ``spec`` into the file ``out`` (``what`` names it in
    messages: ``"out"`` from Python, ``"--out"`` on the command line), its numbers printed
    to ``digits`` significant digits (default ``spec.dps``).

    Returns the :class:`TableResult` (its rows in grid order; with ``collect=False`` the
    rows are not read back and the result has none).
    """
    with TableFile(spec, out, what) as table:
        evaluations = sweep(spec, table, executor=executor, chunk_size=chunk_size,
                            progress=progress, digits=digits)
        rows = _sorted_rows(read_rows(out), table.grid, spec.n) if collect else []
    return TableResult(path=Path(out), settings=spec.settings(), rows=tuple(rows),
                       evaluations=evaluations)


def _sorted_rows(rows, grid, n):
    order = {sf: i for i, sf in enumerate(grid)}
    keep = {}
    for row in rows:
        if row[names.SF] in order:
            keep[(row[names.SF], int(row[names.N]))] = row
    return [keep[sf, k] for sf in grid for k in range(1, n + 1) if (sf, k) in keep]


# --- the result --------------------------------------------------------------------------
#: how each column of a table is typed in a DataFrame (the rest are floats).
_INTEGERS = (names.N, names.ITERATIONS)


@dataclass(frozen=True, repr=False)
class TableResult(ItemsResult):
    """A root table: ``rows`` in grid order (dicts of the printed decimal strings, keys
    :data:`COLUMNS`), the ``settings`` it was computed with, and the file ``path`` (None
    when it was written to a temporary file)."""

    path: Path | None
    settings: dict
    rows: tuple
    evaluations: int = 0
    ITEMS = "rows"

    @property
    def certified(self):
        return bool(self.settings.get("certify"))

    def __repr__(self):
        from slump.series.model.text_table import table_text

        points = len(dict.fromkeys(r[names.SF] for r in self.rows))
        head = (f"TableResult({points} points x {self.settings.get('n')} roots, "
                f"dps={self.settings.get('dps')}{', certified' if self.certified else ''}"
                f"{', ' + str(self.path) if self.path else ''})")
        shown = [[r[names.SF], r[names.N], _complex_text(r, names.LAMBDA)]
                 for r in self.rows[:6]]
        more = f"\n... {len(self.rows) - 6} more rows" if len(self.rows) > 6 else ""
        return head + "\n" + table_text(shown, [names.SF, names.N, names.LAMBDA]) + more

    def to_pandas(self, decimal=False):
        """The rows as a DataFrame: numeric columns (floats; ``n``, ``iterations`` ints,
        ``proven`` bools), or with ``decimal`` the printed decimal strings with all their
        digits (needs pandas)."""
        frame = frames.data_frame({c: [r[c] for r in self.rows] for c in COLUMNS})
        if decimal:
            return frame
        for c in COLUMNS:
            if c in _INTEGERS:
                frame[c] = frame[c].astype(int)
            elif c == names.PROVEN:
                frame[c] = frame[c] == "1"
            else:
                frame[c] = frame[c].astype(float)
        return frame

    def to_xarray(self):
        """A CF-style Dataset on the coordinates (sf, n) (needs xarray)."""
        import numpy as np

        frame = self.to_pandas()
        sf = list(dict.fromkeys(frame[names.SF]))
        n = sorted(set(frame[names.N]))
        shape = (len(sf), len(n))
        variables = {}
        for c in COLUMNS[2:]:
            values = np.asarray(frame[c], dtype=float if c != names.PROVEN else "i1")
            if values.size != shape[0] * shape[1]:
                raise ValueError("the table is not complete: every point needs every root")
            variables[c] = ((names.SF, names.N), values.reshape(shape))
        return frames.dataset({names.SF: ((names.SF,), np.array(sf)),
                               names.N: ((names.N,), np.array(n))}, variables,
                              certified=int(self.certified))


def _complex_text(row, name):
    re_name, im_name = names.parts_of(name)
    im = row[im_name]
    shown = row[re_name] if im == "0" else f"({row[re_name]}{'' if im[0] == '-' else '+'}{im}j)"
    return f"{shown} ± {row[names.error_of(name)]}"


def read_table(path):
    """The :class:`TableResult` of a table file (its rows as written; an earlier format's
    names are read as today's, and its ``radius`` column, equal to ``lambda_error`` in a
    proven row, is dropped)."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such table file")
    with path.open(newline="", encoding="utf-8") as f:
        first = f.readline()
        settings = {}
        if first.startswith(SETTINGS_MARK):
            try:
                settings = json.loads(first[len(SETTINGS_MARK):])
            except json.JSONDecodeError:
                raise InputError(f"{path}: the settings line is damaged") from None
        else:
            f.seek(0)
        reader = csv.reader(f)
        header = [names.current(c) for c in next(reader, [])]
        missing = [c for c in COLUMNS if c not in header]
        if missing:
            raise InputError(f"{path}: not a slump table (no column {', '.join(missing)})")
        rows = [{c: row[header.index(c)] for c in COLUMNS} for row in reader
                if len(row) == len(header)]
    return TableResult(path=path, settings=settings, rows=tuple(rows))


def iter_rows(path):
    """The rows of a table file one by one (dicts of strings), without reading it whole."""
    with Path(path).open(newline="", encoding="utf-8") as f:
        first = f.readline()
        if not first.startswith(SETTINGS_MARK):
            f.seek(0)
        for row in csv.DictReader(f):
            yield {c: row[c] for c in COLUMNS}
