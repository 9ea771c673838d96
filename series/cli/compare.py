"""``slump compare FILE --sf X``: error norms of a series CSV against the direct reference."""

from slump.series.direct.compare import compare_series
from slump.series.direct.options import add_solver_arguments, controls_from, resolutions_from

NAME = "compare"
HELP = "compare another solver's time series (reference CSV format) with the direct solution"


def add_arguments(parser):
    parser.add_argument("file", help="series CSV with columns t and any of S, h, q, gamma_b, u_s")
    add_solver_arguments(parser)
    parser.add_argument("--rel-tol", type=float, default=0.0,
                        help="extra tolerance, relative to each column's maximum (default 0)")


def run(args):
    report = compare_series(args.file, args.sf, resolutions_from(args), args.rel_tol,
                            controls_from(args))
    print(f"{report.path}: {report.count} times, S_f={report.sf:g}")
    print(f"{'column':8s} {'max|diff|':>12s} {'rms':>12s} {'max/tol':>10s}")
    for c in report.columns:
        mark = "  FLAGGED" if c.flagged else ""
        print(f"{c.name:8s} {c.max_abs:12.4e} {c.rms:12.4e} {c.worst:10.3g}{mark}")
    return 1 if report.flagged else 0
