"""The files of a reference set: two CSV files and a JSON sidecar (format in the README).

``write_reference`` stores the series and profiles of a
:class:`~slump.series.direct.reference.Reference` and a sidecar that records each file's row
count and SHA-256, sealed by a checksum over its whole content, which
:func:`slump.series.app.output.sidecar.sidecar_check` verifies when a file is read back;
``read_series`` reads a series file (ours or another solver's) strictly.
"""

import csv
import math
import platform
import re
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

import numpy as np
from slump.eigen.errors import CheckFailed, InputError
from slump.series.app.files import atomic_text, write_csv
from slump.series.app.output.sidecar import FORMAT_VERSION, seal
from slump.series.direct.reference import FIELD_OF, SERIES_COLUMNS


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
        "parameters": {"sf": ref.sf},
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


def reference_stem(sf):
    """The file stem ``sf<X>`` shared by every file of one reference set."""
    return f"sf{sf:g}"


def write_reference(ref, out_dir, extra=None):
    """Write ``sf<X>_series.csv``, ``sf<X>_profiles.csv`` and ``sf<X>.json`` into the
    existing directory ``out_dir``; return the paths.  Each file is written whole or not
    at all; the sidecar records each CSV's row count and SHA-256 and is sealed
    (:func:`~slump.series.app.output.sidecar.seal`).

    ``extra`` maps further sidecar keys to their blocks (e.g. "dimensional")."""
    out = Path(out_dir)
    stem = reference_stem(ref.sf)
    series_path, profile_path = out / f"{stem}_series.csv", out / f"{stem}_profiles.csv"
    written = {"series": write_csv(series_path, SERIES_HEADER, _series_rows(ref.series)),
               "profiles": write_csv(profile_path, PROFILE_HEADER, _profile_rows(ref.profiles))}
    meta = metadata_record(ref, {"series": series_path.name, "profiles": profile_path.name},
                           written)
    meta.update(extra or {})
    json_path = out / f"{stem}.json"
    with atomic_text(json_path) as fh:
        fh.write(seal(meta))
    return series_path, profile_path, json_path


SERIES_HEADER = ("t", "stage") + tuple(c + s for c in SERIES_COLUMNS for s in ("", "_err"))
PROFILE_HEADER = ("t", "y", "u", "u_err")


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
            yield [_fmt(t), _fmt(y), _fmt(prof.u[i, j]), _fmt(prof.u_err[i, j])]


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
    """Read a series CSV in the reference format (``t`` and any of the value columns, each
    optionally with ``<column>_err``), line by line and strictly: every row as long as the
    header, every cell a finite plain decimal, 0 ≤ t ≤ 1e4.  InputError names the line."""
    with open(path, newline="", encoding="utf-8") as fh:
        records = csv_records(path, fh)
        header = next(records, (1, None))[1]
        if header is None or "t" not in header:
            raise InputError(f"{path}: no 't' column (the header must name t and any of "
                             f"{', '.join(SERIES_COLUMNS)})")
        present = tuple(c for c in SERIES_COLUMNS if c in header)
        if not present:
            raise InputError(f"{path}: none of the columns {', '.join(SERIES_COLUMNS)}")
        wanted = ["t"] + [c for c in present] + [c + "_err" for c in present
                                                 if c + "_err" in header]
        index = {c: header.index(c) for c in wanted}
        data = {c: [] for c in wanted}
        for line, row in records:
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
    return SeriesTable(t, present, values, errors)
