"""Reference solutions for other solvers: Richardson-estimated time series and velocity profiles.

``compute_reference`` runs the direct solver on a ladder of resolutions and samples, at the same
times on every level, the slope S, thickness h, discharge q = ∫_0^h u dy ((2.33)), basal shear
rate γ = -∂_y u(h) ((2.36)) and surface velocity u(0), plus profiles u(y) at chosen times.  Each
value carries the pointwise Richardson error of the finest level (design order 2).
``write_reference`` stores two CSV files (or, with ``formats``, the same data as two netCDF files
in the CF conventions, or both) and a JSON sidecar (format in the README) that records each file's
row count and SHA-256, which :func:`sidecar_check` verifies when a file is read back.  Columns and
variables are named by :mod:`slump.series.quantities.names` (``S``, ``S_error``, …); files of the
previous format, whose only change is names (``S_err``), are read as well.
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
from slump.eigen.errors import CheckFailed, InputError
from slump.series.app.files import file_digest, write_csv, write_json
from slump.series.quantities import frames, names

from .observables import Observables, profile, sample
from .richardson import richardson_array
from .solver import DEFAULT_CONTROLS
from .summary import DEFAULT_BASE, Milestones, ladder, milestones, solve_levels

SERIES_COLUMNS = names.STATE
FIELD_OF = dict(zip(SERIES_COLUMNS, Observables.FIELDS, strict=True))
#: 2: one vocabulary of names (``S_error`` for ``S_err``, ``u_error``), netCDF files.
FORMAT_VERSION = 2
REFERENCE_LEVELS = 4
#: the formats a reference set is written in, and the file suffix of each.
FORMATS = {"csv": ".csv", "netcdf": ".nc"}


@dataclass(frozen=True)
class SeriesEstimate:
    """Sampled observables (``values``) and their error bars (``errors``) at times ``t``."""

    t: np.ndarray
    stage: tuple
    values: Observables
    errors: Observables

    def columns(self):
        """{name: array}: t, stage, then each observable and its error (names.STATE)."""
        out = {names.T: np.asarray(self.t, float), names.STAGE: np.array(self.stage)}
        for col in SERIES_COLUMNS:
            out[col] = np.asarray(getattr(self.values, FIELD_OF[col]), float)
            out[names.error_of(col)] = np.asarray(getattr(self.errors, FIELD_OF[col]), float)
        return out

    def to_pandas(self):
        """One row per time (needs pandas)."""
        return frames.data_frame(self.columns())

    def to_xarray(self, **attrs):
        """A CF-style Dataset along ``t`` (needs xarray)."""
        columns = self.columns()
        t = columns.pop(names.T)
        return frames.dataset({names.T: ((names.T,), t)},
                              {k: ((names.T,), v) for k, v in columns.items()}, **attrs)


@dataclass(frozen=True)
class ProfileEstimate:
    """u(y) at times ``t`` (rows) and depths ``y`` (columns), with error bars."""

    t: np.ndarray
    y: np.ndarray
    u: np.ndarray
    u_error: np.ndarray

    def to_pandas(self):
        """One row per (t, y) (needs pandas)."""
        t, y = np.meshgrid(self.t, self.y, indexing="ij")
        return frames.data_frame({names.T: t.ravel(), names.Y: y.ravel(),
                                  names.U: np.asarray(self.u).ravel(),
                                  names.error_of(names.U): np.asarray(self.u_error).ravel()})

    def to_xarray(self, **attrs):
        """A CF-style Dataset of u and its error on the coordinates (t, y) (needs xarray)."""
        dims = (names.T, names.Y)
        return frames.dataset({names.T: ((names.T,), np.asarray(self.t, float)),
                               names.Y: ((names.Y,), np.asarray(self.y, float))},
                              {names.U: (dims, np.asarray(self.u, float)),
                               names.error_of(names.U): (dims, np.asarray(self.u_error, float))},
                              **attrs)


@dataclass(frozen=True)
class Reference:
    """Everything a reference file set holds."""

    sf: float
    milestones: Milestones
    series: SeriesEstimate
    profiles: ProfileEstimate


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
    return {
        "format": "slump-reference", "format_version": FORMAT_VERSION,
        "model": "dimensionless avalanche model, paper (2.33)-(2.37) with basal rule (2.10)-(2.12)",
        "parameters": {names.SF: ref.sf},
        "method": {
            "name": "direct",
            "description": "fixed layer eta=y/h, uniform grid in s=eta^(3/4), u=h^(3/2) w, "
                           "stretched time dt/dsigma=h^(3/2)/(S_f-1)^(3/4), BDF2, active-set "
                           "basal rule with exact switch landing, arrest by extinction law",
            "resolutions": [{"n": r.n, "dsigma": r.dsigma} for r in ref.milestones.resolutions],
        },
        "precision": "IEEE double; Newton tolerance 1e-12 relative; values are the doubles "
                     "computed, written by their shortest round-trip decimal",
        "error_bars": "pointwise Richardson: |f_fine - f_next| / 3 for the extrapolated value "
                      "(design order 2, observed order checked on the milestones); milestones: "
                      "change of the extrapolant between the last two level pairs",
        "versions": {"slump": _version("slump"), "numpy": np.__version__,
                     "scipy": _version("scipy"), "python": platform.python_version()},
        "milestones": ref.milestones.as_dict(),
        "files": files,
        "rows": {k: v[0] for k, v in written.items()},
        "sha256": {k: v[1] for k, v in written.items()},
        "columns": {"series": list(SERIES_HEADER), "profiles": list(PROFILE_HEADER)},
        "units": "dimensionless (2.32); t from failure, y depth below the free surface",
    }


def _fmt(v):
    """A double by its shortest round-trip decimal; a NaN or ∞ is never written."""
    v = float(v)
    if not math.isfinite(v):
        raise CheckFailed(f"a reference value is not finite ({v!r})")
    return repr(v)


def reference_stem(sf):
    """The file stem ``sf<X>`` shared by every file of one reference set."""
    return f"{names.SF}{sf:g}"


def write_reference(ref, out_dir, extra=None, formats=("csv",)):
    """Write ``sf<X>_series`` and ``sf<X>_profiles`` in each of ``formats`` (``.csv``, and
    ``.nc``: netCDF in the CF conventions, :func:`write_netcdf`) and the sidecar
    ``sf<X>.json`` into the existing directory ``out_dir``; return the paths (the sidecar
    last).  Each file is written whole or not at all; the sidecar records each file's row
    count and SHA-256.

    ``extra`` maps further sidecar keys to their blocks (e.g. "dimensional")."""
    out = Path(out_dir)
    stem = reference_stem(ref.sf)
    files, written, paths = {}, {}, []
    for fmt in formats:
        suffix = FORMATS[fmt]
        kinds = ("series", "profiles") if fmt == "csv" else ("series_netcdf", "profiles_netcdf")
        series_path, profile_path = (out / f"{stem}_series{suffix}",
                                     out / f"{stem}_profiles{suffix}")
        if fmt == "csv":
            written[kinds[0]] = write_csv(series_path, SERIES_HEADER, _series_rows(ref.series))
            written[kinds[1]] = write_csv(profile_path, PROFILE_HEADER,
                                          _profile_rows(ref.profiles))
        else:
            written[kinds[0]] = write_netcdf(series_path, ref.series.to_xarray(**_cf(ref)))
            written[kinds[1]] = write_netcdf(profile_path, ref.profiles.to_xarray(**_cf(ref)))
        files.update({kinds[0]: series_path.name, kinds[1]: profile_path.name})
        paths += [series_path, profile_path]
    meta = metadata_record(ref, files, written)
    meta.update(extra or {})
    return (*paths, write_json(out / f"{stem}.json", meta))


def _cf(ref):
    """Global attributes of a reference netCDF file."""
    return {"title": f"slump direct reference, S_f* = {ref.sf!r}",
            "references": "Liang & Capart 2024, J. Fluid Mech., (2.33)-(2.37)",
            "comment": "dimensionless (2.32); pointwise Richardson errors in *_error"}


def netcdf_engine():
    """The xarray engine that writes netCDF: netCDF4 (the reference library, netCDF-4
    files) where installed, else SciPy's netCDF-3 writer; ImportError naming the extra
    without xarray."""
    frames.xarray()
    try:
        import netCDF4  # noqa: F401
    except ImportError:
        return "scipy"
    return "netcdf4"


def write_netcdf(path, ds):
    """Write the Dataset ``ds`` to ``path`` atomically (a temporary sibling renamed into
    place); returns (records along the first dimension, SHA-256)."""
    import os

    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        ds.to_netcdf(tmp, engine=netcdf_engine())
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return int(ds.sizes[names.T]), file_digest(path)[1]


SERIES_HEADER = (names.T, names.STAGE) + tuple(c + s for c in SERIES_COLUMNS
                                                for s in ("", names.ERROR_SUFFIX))
PROFILE_HEADER = (names.T, names.Y, names.U, names.error_of(names.U))


def _series_rows(series):
    for k, t in enumerate(series.t):
        row = [_fmt(t), series.stage[k]]
        for col in SERIES_COLUMNS:
            field = FIELD_OF[col]
            row += [_fmt(getattr(series.values, field)[k]), _fmt(getattr(series.errors, field)[k])]
        yield row


def _profile_rows(prof):
    for i, t in enumerate(prof.t):
        for j, y in enumerate(prof.y):
            yield [_fmt(t), _fmt(y), _fmt(prof.u[i, j]), _fmt(prof.u_error[i, j])]


@dataclass(frozen=True)
class SeriesTable:
    """A time-series CSV read back: times and, per present column, values (errors or None)."""

    t: np.ndarray
    columns: tuple
    values: tuple
    errors: tuple


#: a number in a data file: plain decimal or scientific notation (no nan, inf, blanks).
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)
#: largest time accepted in a series file.
T_FILE_MAX = 1e4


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
    """Read a series file in the reference format: a CSV (``t`` and any of the value
    columns, each optionally with ``<column>_error``; the earlier ``<column>_err`` is read
    too), line by line and strictly: every row as long as the header, every cell a finite
    plain decimal; or a netCDF file (``.nc``, as :func:`write_reference` writes) with the
    same variables along ``t``.  0 ≤ t ≤ 1e4.  InputError names the line or variable."""
    if str(path).endswith(FORMATS["netcdf"]):
        t, data = _read_netcdf(path)
    else:
        t, data = _read_csv(path)
    present = tuple(c for c in SERIES_COLUMNS if c in data)
    if t.size == 0:
        raise InputError(f"{path}: no data rows")
    if np.any(t < 0) or np.any(t > T_FILE_MAX):
        raise InputError(f"{path}: column t must lie in [0, {T_FILE_MAX:g}] (time from "
                         "failure)")
    values = tuple(data[c] for c in present)
    errors = tuple(data.get(names.error_of(c)) for c in present)
    for c, e in zip(present, errors, strict=True):
        if e is not None and np.any(e < 0):
            raise InputError(f"{path}: column {names.error_of(c)} must be >= 0 (an error bar)")
    return SeriesTable(t, present, values, errors)


def _check_header(path, header):
    if header is None or names.T not in header:
        raise InputError(f"{path}: no 't' column (the header must name t and any of "
                         f"{', '.join(SERIES_COLUMNS)})")
    present = [c for c in SERIES_COLUMNS if c in header]
    if not present:
        raise InputError(f"{path}: none of the columns {', '.join(SERIES_COLUMNS)}")
    return [names.T] + present + [names.error_of(c) for c in present
                                  if names.error_of(c) in header]


def _read_csv(path):
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.reader(fh)
        first = next(reader, None)
        header = None if first is None else [names.current(c) for c in first]
        wanted = _check_header(path, header)
        index = {c: header.index(c) for c in wanted}
        data = {c: [] for c in wanted}
        for line, row in enumerate(reader, start=2):
            if len(row) != len(header):
                raise InputError(f"{path}: line {line} has {len(row)} fields, the header "
                                 f"{len(header)}")
            for c in wanted:
                data[c].append(read_cell(path, line, c, row[index[c]]))
    arrays = {c: np.array(v, dtype=float) for c, v in data.items()}
    return arrays.pop(names.T), arrays


def _read_netcdf(path):
    """(t, {name: array}) of a netCDF series file; every value finite."""
    xr = frames.xarray()
    try:
        with xr.open_dataset(path, engine=netcdf_engine()) as ds:
            header = [names.current(str(v)) for v in (*ds.coords, *ds.data_vars)]
            wanted = _check_header(path, header)
            data = {c: np.asarray(ds[c].values, dtype=float) for c in wanted}
    except (OSError, ValueError, TypeError) as exc:
        raise InputError(f"{path}: not a readable netCDF series file ({exc})") from None
    for c, v in data.items():
        if v.ndim != 1 or not np.all(np.isfinite(v)):
            raise InputError(f"{path}: variable {c} must be a 1-D array of finite numbers")
    return data.pop(names.T), data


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
                if name.endswith(FORMATS["netcdf"]):
                    lines = rows + 1  # a binary file: its checksum covers its records
                if lines - 1 != rows or digest != want:
                    raise InputError(
                        f"{path}: does not match its sidecar {sidecar.name} ({lines - 1} rows, "
                        f"recorded {rows}; checksum {'differs' if digest != want else 'agrees'}"
                        "): the file was truncated or changed after it was written")
                return "verified"
    return "absent"
