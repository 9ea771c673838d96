"""The files of a reference set: two CSV files and a JSON sidecar (format in the README).

``write_reference`` stores the series and profiles of a
:class:`~slump.series.direct.reference.Reference` and a sidecar that records each file's row
count and SHA-256, sealed by a checksum over its whole content, which
:func:`slump.series.app.output.sidecar.sidecar_check` verifies when a file is read back;
``read_series`` reads a series file (ours or another solver's) strictly.  With ``formats``
the same data go to netCDF files in the CF conventions (``.nc``, :func:`write_netcdf`),
beside or instead of the CSVs; ``read_series`` reads those too.  Columns and variables are
named by :mod:`slump.series.quantities.names` (``S``, ``S_error``, …); files of the
previous format, whose only change is names (``S_err``), are read as well.
"""

import csv
import math
import platform
import re
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import numpy as np
from slump.eigen.enclose import enclose, meaningful_digits
from slump.eigen.errors import CheckFailed, InputError
from slump.series.app.files import atomic_text, write_csv
from slump.series.app.output.sidecar import FORMAT_VERSION, seal
from slump.series.direct.reference import FIELD_OF, SERIES_COLUMNS
from slump.series.quantities import frames, names

#: the formats a reference set is written in, and the file suffix of each.
FORMATS = {"csv": ".csv", "netcdf": ".nc"}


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
        "parameters": {names.SF: ref.sf},
        "method": {k: method[k] for k in ("name", "description", "resolutions")},
        "precision": method["precision"],
        "error_bars": method["error_bars"],
        "versions": {"slump": _version("slump"), "numpy": np.__version__,
                     "scipy": _version("scipy"), "python": platform.python_version()},
        "milestones": _milestone_record(ref.milestones),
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
    return f"{names.SF}{sf:g}"


def write_reference(ref, out_dir, extra=None, formats=("csv",)):
    """Write ``sf<X>_series`` and ``sf<X>_profiles`` in each of ``formats`` (``.csv``, and
    ``.nc``: netCDF in the CF conventions, :func:`write_netcdf`) and the sidecar
    ``sf<X>.json`` into the existing directory ``out_dir``; return the paths (the sidecar
    last).  Each file is written whole or not at all; the sidecar records each file's row
    count and SHA-256 and is sealed (:func:`~slump.series.app.output.sidecar.seal`).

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
    json_path = out / f"{stem}.json"
    with atomic_text(json_path) as fh:
        fh.write(seal(meta))
    return (*paths, json_path)


def _cf(ref):
    """Global attributes of a reference netCDF file."""
    return {"title": f"slump direct reference, S_f* = {ref.sf!r}",
            "references": "Liang & Capart 2024, J. Fluid Mech., (2.33)-(2.37)",
            "comment": "dimensionless (2.32); absolute error bars in *_error (the sidecar's "
                       "error_bars says how they were obtained)"}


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
    place); returns (records along ``t``, SHA-256)."""
    import os

    from slump.series.app.files import file_digest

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
            row += _pair(getattr(series.values, field)[k], getattr(series.errors, field)[k])
        yield row


def _profile_rows(prof):
    for i, t in enumerate(prof.t):
        for j, y in enumerate(prof.y):
            yield [_fmt(t), _fmt(y), *_pair(prof.u[i, j], prof.u_error[i, j])]


@dataclass(frozen=True)
class SeriesTable:
    """A time-series file read back: times and, per present column, values (errors or None);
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


def csv_records(path, fh):
    """The records of the open CSV file ``fh`` as (line number, cells); a record csv cannot
    read (a cell longer than its field limit of 128 KiB: no number is that long) is an
    InputError naming the file and the line."""
    reader = csv.reader(fh)
    while True:
        try:
            row = next(reader)
        except StopIteration:
            return
        except csv.Error as exc:
            raise InputError(f"{path}: line {reader.line_num} is not a CSV record of numbers "
                             f"({exc})") from None
        yield reader.line_num, row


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
    return SeriesTable(t, present, values, errors, _resolution(path, data))


def _resolution(path, data):
    """The file's resolution column: one positive value on every row, or None."""
    if RESOLUTION_COLUMN not in data:
        return None
    values = set(np.asarray(data[RESOLUTION_COLUMN], float).tolist())
    if len(values) != 1 or not min(values) > 0:
        raise InputError(f"{path}: column {RESOLUTION_COLUMN} must hold one positive value "
                         f"(the run's spacing) on every row, got {len(values)} distinct")
    return values.pop()


def _wanted(path, header):
    """The columns to read: t, the value columns present and their errors."""
    if header is None or names.T not in header:
        raise InputError(f"{path}: no 't' column (the header must name t and any of "
                         f"{', '.join(SERIES_COLUMNS)})")
    present = [c for c in SERIES_COLUMNS if c in header]
    if not present:
        raise InputError(f"{path}: none of the columns {', '.join(SERIES_COLUMNS)}")
    return ([names.T] + present + [names.error_of(c) for c in present
                                   if names.error_of(c) in header]
            + [RESOLUTION_COLUMN] * (RESOLUTION_COLUMN in header))


def _read_csv(path):
    with open(path, newline="", encoding="utf-8") as fh:
        records = csv_records(path, fh)
        first = next(records, (1, None))[1]
        header = None if first is None else [names.current(c) for c in first]
        wanted = _wanted(path, header)
        index = {c: header.index(c) for c in wanted}
        data = {c: [] for c in wanted}
        for line, row in records:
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
            wanted = _wanted(path, header)
            data = {c: np.asarray(ds[c].values, dtype=float) for c in wanted}
    except (OSError, ValueError, TypeError) as exc:
        raise InputError(f"{path}: not a readable netCDF series file ({exc})") from None
    for c, v in data.items():
        if v.ndim != 1 or not np.all(np.isfinite(v)):
            raise InputError(f"{path}: variable {c} must be a 1-D array of finite numbers")
    return data.pop(names.T), data
