"""An inclination history file θ(t) (CSV with header ``t (s),theta (deg)``), read strictly
for :func:`slump.series.physical.history.analyse`."""

import numpy as np
from slump.eigen.errors import InputError
from slump.series.app.output.reference import csv_records, read_cell
from slump.series.physical import history

#: most samples read from a history file.
SAMPLES_MAX = 10_000_000


def read_csv(path):
    """(t in s, θ in deg) arrays from a CSV with header ``t (s),theta (deg)``, read line by
    line: every row two finite plain numbers, times strictly increasing, angles in (0, 90)
    deg.  InputError names the file and the line."""
    t, theta = [], []
    try:
        with open(path, newline="", encoding="utf-8") as fh:
            records = csv_records(path, fh)
            header = next(records, (1, []))[1]
            _check_header(path, header)
            for line, row in records:
                if not row:
                    continue
                if len(row) != 2:
                    raise InputError(f"{path}: line {line} has {len(row)} fields; expected 2 "
                                     "(t, theta)")
                t.append(read_cell(path, line, "t", row[0].strip()))
                theta.append(read_cell(path, line, "theta", row[1].strip()))
                if len(t) > SAMPLES_MAX:
                    raise InputError(f"{path}: more than {SAMPLES_MAX} samples")
    except OSError as exc:
        raise InputError(f"{path}: cannot read history ({exc.strerror})") from exc
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: not UTF-8 text (byte {exc.start} is invalid)") from None
    t, theta = np.array(t, dtype=float), np.array(theta, dtype=float)
    if t.size < 2 * history.WINDOW:
        raise InputError(f"{path}: {t.size} samples; a history needs at least "
                         f"{2 * history.WINDOW}")
    try:
        history.check_sampling(t)
    except InputError as exc:
        raise InputError(f"{path}: {exc}") from None
    if np.any(theta <= 0) or np.any(theta >= 90):
        raise InputError(f"{path}: inclinations theta must lie in (0, 90) deg")
    return t, theta


def _check_header(path, header):
    if len(header) < 2:
        raise InputError(f"{path}: expected a header 't (s),theta (deg)' and data rows")
    for col, (name, unit) in enumerate((("t", "s"), ("theta", "deg"))):
        head = header[col].strip()
        if head.split(" ")[0] != name or (len(head.split(" ")) > 1 and head.split(" ", 1)[1]
                                          != f"({unit})"):
            raise InputError(f"{path}: column {col + 1} must be '{name} ({unit})', got "
                             f"{head[:30]!r}")
