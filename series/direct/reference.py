"""Reference solutions for other solvers: Richardson-estimated time series and velocity profiles.

``compute_reference`` runs the direct solver on a ladder of resolutions and samples, at the same
times on every level, the slope S, thickness h, discharge q = ∫_0^h u dy ((2.33)), basal shear
rate γ = -∂_y u(h) ((2.36)) and surface velocity u(0), plus profiles u(y) at chosen times.  Each
value carries the pointwise Richardson error of the finest level (design order 2).
``write_reference`` stores two CSV files and a JSON sidecar (format in the README) that records
each file's row count and SHA-256, which :func:`sidecar_check` verifies when a file is read back.
"""

import csv
import json
import math
import platform
import re
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import numpy as np
from slump.eigen.enclose import enclose, meaningful_digits
from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.files import file_digest, write_csv, write_json

from .observables import Observables, profile, sample
from .richardson import richardson_array
from .solver import DEFAULT_CONTROLS
from .summary import DEFAULT_BASE, Milestones, ladder, milestones, solve_levels

SERIES_COLUMNS = ("S", "h", "q", "gamma_b", "u_s")
FIELD_OF = dict(zip(SERIES_COLUMNS, Observables.FIELDS, strict=True))
FORMAT_VERSION = 1
REFERENCE_LEVELS = 4


@dataclass(frozen=True)
class SeriesEstimate:
    """Sampled observables (``values``) and their error bars (``errors``) at times ``t``."""

    t: np.ndarray
    stage: tuple
    values: Observables
    errors: Observables


@dataclass(frozen=True)
class ProfileEstimate:
    """u(y) at times ``t`` (rows) and depths ``y`` (columns), with error bars."""

    t: np.ndarray
    y: np.ndarray
    u: np.ndarray
    u_err: np.ndarray


#: the sidecar's "method" block of the BDF2 ladder.
BDF2_METHOD = {
    "name": "bdf2",
    "description": "fixed layer eta=y/h, uniform grid in s=eta^(3/4), u=h^(3/2) w, "
                   "stretched time dt/dsigma=h^(3/2)/(S_f-1)^(3/4), BDF2, active-set "
                   "basal rule with exact switch landing, arrest by extinction law",
    "precision": "IEEE double; Newton tolerance 1e-12 relative; values are the doubles "
                 "computed, written by their shortest round-trip decimal",
    "error_bars": "pointwise Richardson: |f_fine - f_next| / 3 for the extrapolated value "
                  "(design order 2, observed order checked on the milestones); milestones: "
                  "change of the extrapolant between the last two level pairs",
}


@dataclass(frozen=True)
class Reference:
    """Everything a reference file set holds; ``method`` is the sidecar's method block
    (None: the BDF2 ladder of :data:`BDF2_METHOD`, with the milestones' resolutions)."""

    sf: float
    milestones: Milestones
    series: SeriesEstimate
    profiles: ProfileEstimate
    method: dict | None = None

    def method_record(self):
        if self.method is not None:
            return self.method
        return {**BDF2_METHOD, "resolutions": [{"n": r.n, "dsigma": r.dsigma}
                                               for r in self.milestones.resolutions]}


def default_times(m, count=241):
    """Uniform times from failure to 10 % past arrest (or to 4 t_e without arrest)."""
    end = 1.1 * m.ta.value if m.ta is not None else 4.0 * m.te.value
    return np.round(np.linspace(0.0, end, count), 6)


def default_profile_times(m):
    """Mid-entrainment, t_e, mid-bypass, t_d, mid-detrainment (rounded to 1e-3)."""
    te = m.te.value
    times = [0.5 * te, te]
    if m.td is not None:
        times += [0.5 * (te + m.td.value), m.td.value]
        if m.ta is not None:
            times.append(0.5 * (m.td.value + m.ta.value))
    return np.round(times, 3)


def sample_levels(trajs, times):
    """Pointwise Richardson estimates of the observables at ``times`` (the stage of the finest)."""
    samples = [sample(t, times) for t in trajs]
    fields = {}
    for name in Observables.FIELDS:
        fields[name] = richardson_array([getattr(s, name) for s in samples])
    values = Observables(samples[-1].t, **{k: v.value for k, v in fields.items()},
                         stage=samples[-1].stage)
    errors = Observables(samples[-1].t, **{k: v.error for k, v in fields.items()},
                         stage=samples[-1].stage)
    return SeriesEstimate(samples[-1].t, samples[-1].stage, values, errors)


def profile_levels(trajs, times, y):
    """Richardson estimates of u(y) at each of ``times``."""
    rows = [richardson_array([profile(tr, t, y) for tr in trajs]) for t in times]
    return ProfileEstimate(np.asarray(times, float), np.asarray(y, float),
                           np.array([r.value for r in rows]), np.array([r.error for r in rows]))


def build_reference(sf, trajs, m, times=None, profile_times=None, y=None):
    """Sample a solved ladder ``trajs`` with milestones ``m``; defaults as in ``default_times``,
    ``default_profile_times`` and 43 depths from 0 to 1.05 h_e."""
    times = default_times(m) if times is None else np.asarray(times, float)
    profile_times = default_profile_times(m) if profile_times is None else profile_times
    y = np.round(np.linspace(0.0, 1.05 * m.he.value, 43), 6) if y is None else y
    return Reference(float(sf), m, sample_levels(trajs, times),
                     profile_levels(trajs, profile_times, y))


def compute_reference(sf, resolutions=None, controls=DEFAULT_CONTROLS, **sampling):
    """Solve the ladder (default: 4 levels from n=20, dσ=0.04) and sample it."""
    resolutions = resolutions or ladder(DEFAULT_BASE, REFERENCE_LEVELS)
    trajs = solve_levels(sf, resolutions, controls)
    return build_reference(sf, trajs, milestones(trajs), **sampling)


def _version(name):
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "unknown"


def metadata_record(ref, files, written=None):
    """The JSON sidecar: model, parameters, method, precision, versions, error bars, columns,
    and for each file written its row count and SHA-256 (``written``: {kind: (rows, sha)})."""
    written = written or {}
    method = ref.method_record()
    return {
        "format": "slump-reference", "format_version": FORMAT_VERSION,
        "model": "dimensionless avalanche model, paper (2.33)-(2.37) with basal rule (2.10)-(2.12)",
        "parameters": {"sf": ref.sf},
        "method": {k: method[k] for k in ("name", "description", "resolutions")},
        "precision": method["precision"],
        "error_bars": method["error_bars"],
        "versions": {"slump": _version("slump"), "numpy": np.__version__,
                     "scipy": _version("scipy"), "python": platform.python_version()},
        "milestones": _milestone_record(ref.milestones),
        "files": files,
        "rows": {k: v[0] for k, v in written.items()},
        "sha256": {k: v[1] for k, v in written.items()},
        "columns": {
            "series": ["t", "stage"] + [c + s for c in SERIES_COLUMNS for s in ("", "_err")],
            "profiles": ["t", "y", "u", "u_err"],
        },
        "units": "dimensionless (2.32); t from failure, y depth below the free surface",
    }


def _fmt(v):
    """A double by its shortest round-trip decimal; a NaN or ∞ is never written."""
    v = float(v)
    if not math.isfinite(v):
        raise CheckFailed(f"a reference value is not finite ({v!r})")
    return repr(v)


def _pair(value, error):
    """(value, error) as CSV cells: a double and its bar by their shortest round-trip
    decimals; a multiple-precision value by the enclosure rule (its meaningful digits,
    the error covering their rounding, rounded up)."""
    if isinstance(value, (float, int, np.floating)):
        return _fmt(value), _fmt(error)
    _fmt(value)  # refuses NaN and infinities
    printed = enclose(value, error, max(1, meaningful_digits(abs(value), error)))
    return printed["value"], printed["error"]


def _milestone_record(m):
    """The milestones of the sidecar: doubles as numbers, multiple precision as strings
    printed by the enclosure rule."""
    out = {}
    for name, rec in m.as_dict().items():
        if rec is not None and not isinstance(rec["value"], (float, int)):
            value, error = _pair(rec["value"], rec["error"])
            rec = {**rec, "value": value, "error": error}
        out[name] = rec
    return out


def reference_stem(sf):
    """The file stem ``sf<X>`` shared by every file of one reference set."""
    return f"sf{sf:g}"


def write_reference(ref, out_dir, extra=None):
    """Write ``sf<X>_series.csv``, ``sf<X>_profiles.csv`` and ``sf<X>.json`` into the
    existing directory ``out_dir``; return the paths.  Each file is written whole or not
    at all; the sidecar records each CSV's row count and SHA-256.

    ``extra`` maps further sidecar keys to their blocks (e.g. "dimensional")."""
    out = Path(out_dir)
    stem = reference_stem(ref.sf)
    series_path, profile_path = out / f"{stem}_series.csv", out / f"{stem}_profiles.csv"
    written = {"series": write_csv(series_path, SERIES_HEADER, _series_rows(ref.series)),
               "profiles": write_csv(profile_path, PROFILE_HEADER, _profile_rows(ref.profiles))}
    meta = metadata_record(ref, {"series": series_path.name, "profiles": profile_path.name},
                           written)
    meta.update(extra or {})
    json_path = write_json(out / f"{stem}.json", meta)
    return series_path, profile_path, json_path


SERIES_HEADER = ("t", "stage") + tuple(c + s for c in SERIES_COLUMNS for s in ("", "_err"))
PROFILE_HEADER = ("t", "y", "u", "u_err")


def _series_rows(series):
    for k, t in enumerate(series.t):
        row = [_fmt(t), series.stage[k]]
        for col in SERIES_COLUMNS:
            field = FIELD_OF[col]
            row += _pair(getattr(series.values, field)[k], getattr(series.errors, field)[k])
        yield row


def _profile_rows(prof):
    for i, t in enumerate(prof.t):
        for j, y in enumerate(prof.y):
            yield [_fmt(t), _fmt(y), *_pair(prof.u[i, j], prof.u_err[i, j])]


@dataclass(frozen=True)
class SeriesTable:
    """A time-series CSV read back: times and, per present column, values (errors or None);
    ``resolution`` the file's :data:`RESOLUTION_COLUMN` (one value for the whole file) or
    None."""

    t: np.ndarray
    columns: tuple
    values: tuple
    errors: tuple
    resolution: float | None = None


#: a number in a data file: plain decimal or scientific notation (no nan, inf, blanks).
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)
#: largest time accepted in a series file.
T_FILE_MAX = 1e4
#: the optional column giving the resolution (a representative spacing: smaller is finer)
#: of the solver run that wrote a series file (``slump compare`` with several files).
RESOLUTION_COLUMN = "resolution"


def read_cell(path, line, name, text):
    """A finite float from the cell ``text`` of a data file (InputError naming the file,
    the line and the column otherwise)."""
    if not _NUMBER.fullmatch(text):
        raise InputError(f"{path}: line {line}, column {name}: {text[:30]!r} is not a plain "
                         "decimal number (nan, inf and blanks are refused)")
    value = float(text)
    if not math.isfinite(value):
        raise InputError(f"{path}: line {line}, column {name}: {text[:30]!r} is out of the "
                         "double range")
    return value


def read_series(path):
    """Read a series CSV in the reference format (``t`` and any of the value columns, each
    optionally with ``<column>_err``), line by line and strictly: every row as long as the
    header, every cell a finite plain decimal, 0 ≤ t ≤ 1e4.  InputError names the line."""
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.reader(fh)
        header = next(reader, None)
        if header is None or "t" not in header:
            raise InputError(f"{path}: no 't' column (the header must name t and any of "
                             f"{', '.join(SERIES_COLUMNS)})")
        present = tuple(c for c in SERIES_COLUMNS if c in header)
        if not present:
            raise InputError(f"{path}: none of the columns {', '.join(SERIES_COLUMNS)}")
        wanted = ["t"] + [c for c in present] + [c + "_err" for c in present
                                                 if c + "_err" in header]
        wanted += [RESOLUTION_COLUMN] if RESOLUTION_COLUMN in header else []
        index = {c: header.index(c) for c in wanted}
        data = {c: [] for c in wanted}
        for line, row in enumerate(reader, start=2):
            if len(row) != len(header):
                raise InputError(f"{path}: line {line} has {len(row)} fields, the header "
                                 f"{len(header)}")
            for c in wanted:
                data[c].append(read_cell(path, line, c, row[index[c]]))
    if not data["t"]:
        raise InputError(f"{path}: no data rows")
    t = np.array(data["t"])
    if np.any(t < 0) or np.any(t > T_FILE_MAX):
        raise InputError(f"{path}: column t must lie in [0, {T_FILE_MAX:g}] (time from "
                         "failure)")
    values = tuple(np.array(data[c]) for c in present)
    errors = tuple(np.array(data[c + "_err"]) if c + "_err" in data else None for c in present)
    for c, e in zip(present, errors, strict=True):
        if e is not None and np.any(e < 0):
            raise InputError(f"{path}: column {c}_err must be >= 0 (an error bar)")
    return SeriesTable(t, present, values, errors, _resolution(path, data))


def _resolution(path, data):
    """The file's resolution column: one positive value on every row, or None."""
    if RESOLUTION_COLUMN not in data:
        return None
    values = set(data[RESOLUTION_COLUMN])
    if len(values) != 1 or not min(values) > 0:
        raise InputError(f"{path}: column {RESOLUTION_COLUMN} must hold one positive value "
                         f"(the run's spacing) on every row, got {len(values)} distinct")
    return values.pop()


def sidecar_check(path):
    """Check the series file ``path`` against the sidecar of its reference set, if it has
    one (``<stem>.json`` beside it naming the file): "verified", or "absent"; a file whose
    row count or SHA-256 differs from the recorded ones raises InputError."""
    path = Path(path)
    name = path.name
    stem = name.rsplit("_", 1)[0] if "_" in name else path.stem
    sidecar = path.with_name(f"{stem}.json")
    if not sidecar.is_file():
        return "absent"
    try:
        meta = json.loads(sidecar.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"{path}: its sidecar {sidecar.name} is unreadable ({exc})") from None
    blocks = [meta] + ([meta["dimensional"]] if isinstance(meta.get("dimensional"), dict)
                       else [])
    for block in blocks:
        files = block.get("files") if isinstance(block, dict) else None
        if not isinstance(files, dict):
            continue
        for kind, fname in files.items():
            if fname == name and kind in block.get("sha256", {}):
                lines, digest = file_digest(path)
                rows, want = block["rows"][kind], block["sha256"][kind]
                if lines - 1 != rows or digest != want:
                    raise InputError(
                        f"{path}: does not match its sidecar {sidecar.name} ({lines - 1} rows, "
                        f"recorded {rows}; checksum {'differs' if digest != want else 'agrees'}"
                        "): the file was truncated or changed after it was written")
                return "verified"
    return "absent"
