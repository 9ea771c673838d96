"""``slump compare FILE --sf X``: error norms of a series file against the direct reference.

FILE (a CSV, or a netCDF file ``.nc`` as ``slump reference --format netcdf`` writes it) is
checked before anything is solved: a ``t`` column and any of S, h, q, gamma_b, u_s (each
optionally with ``<column>_error``; the earlier ``<column>_err`` is read too), every value a
finite plain number (CSV: UTF-8); a file written by ``slump reference`` must still match the
row count and SHA-256 of its sidecar.  Exit status 1 when any column differs beyond its
tolerance.
"""

import argparse
from pathlib import Path

from slump.series.app.cli import common
from slump.series.app.cli.direct_options import (
    add_solver_arguments,
    check_sf,
    resolutions_from,
    solve_ladder,
)
from slump.series.quantities import names, records

NAME = "compare"
HELP = "compare another solver's time series (reference CSV format) with the direct solution"


def series_file(text):
    """A series CSV checked by :func:`~slump.series.app.cli.common.input_file`, or a netCDF
    file (``.nc``: a regular file of at most FILE_MAX bytes, read by xarray)."""
    if not text.endswith(".nc"):
        return common.input_file("series FILE")(text)
    path = Path(text)
    if not path.is_file() or path.stat().st_size > common.FILE_MAX:
        raise argparse.ArgumentTypeError(f"series FILE {text!r}: not a regular file of at "
                                         f"most {common.FILE_MAX} bytes")
    return path


def add_arguments(parser):
    parser.add_argument("file", type=series_file, metavar="FILE",
                        help="series CSV (or netCDF .nc) with t and any of S, h, q, gamma_b, "
                             "u_s")
    add_solver_arguments(parser)
    parser.add_argument("--rel-tol", type=common.real("--rel-tol", 0, 1), default=0.0,
                        metavar="R", help="extra tolerance relative to each column's maximum, "
                                          "in [0, 1] (default 0)")
    common.add_json(parser)


def run(args):
    from slump.series.app.output.reference import read_series
    from slump.series.app.output.sidecar import sidecar_check
    from slump.series.direct.compare import compare_table

    sf = check_sf(args.sf)
    resolutions_from(args)  # checked before anything is read or solved
    sidecar = sidecar_check(args.file)
    table = read_series(args.file)
    report = compare_table(table, args.file, sf, solve_ladder(args, sf), args.rel_tol)
    if args.json:
        result = {"file": str(args.file), names.SF: args.sf.text, "count": report.count,
                  "sidecar": sidecar, "flagged": report.flagged,
                  "columns": [{"name": c.name, "max_abs": records.number(c.max_abs),
                               "rms": records.number(c.rms), "worst": records.number(c.worst),
                               "flagged": c.flagged} for c in report.columns]}
        common.emit(args, NAME, records.accuracy_block(backend="direct"), result)
    else:
        print(f"{report.path}: {report.count} times, S_f={args.sf.text} (sidecar: {sidecar})")
        print(f"{'column':8s} {'max|diff|':>12s} {'rms':>12s} {'max/tol':>10s}")
        for c in report.columns:
            mark = "  FLAGGED" if c.flagged else ""
            print(f"{c.name:8s} {c.max_abs:12.4e} {c.rms:12.4e} {c.worst:10.3g}{mark}")
    return 1 if report.flagged else 0
