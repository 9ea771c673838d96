"""``slump roots --sf X [--n N] [--dps D | --rtol R] [--certify] [--json]``: the first N
roots λ_n of (3.25) with the coefficients C_n (3.22) and C'_n (3.28), each with its
absolute error; ``--certify`` proves them (:func:`slump.eigen.certify.certify_first`):
Krawczyk discs, balls of C_n, C'_n, h_e*, and a proven count of a circle holding them,
each error then a proven radius (``"proven": true``); not with ``--rtol``, at most 200
roots.  The text output is the Python repr of the result, digit for digit."""

from slump.series.app import api
from slump.series.app.cli.common import (
    ROOTS_MAX,
    add_certify,
    add_precision,
    add_sf,
    count,
    print_result,
    progress,
)
from slump.series.quantities import names, records

NAME = "roots"
HELP = "first N roots of K(λ) = 0 (3.25) with the coefficients C_n, C'_n (3.28)"


def add_arguments(parser):
    add_sf(parser, above_one=True)
    parser.add_argument("--n", type=count("--n (number of roots)", 1, ROOTS_MAX), default=3,
                        metavar="N", help=f"number of roots, 1..{ROOTS_MAX} (default 3)")
    add_precision(parser)
    add_certify(parser, "prove the roots (Krawczyk discs in Arb), C_n, C'_n and the root "
                        "count (argument principle in ball arithmetic); with --dps only, "
                        "N <= 200")


def result_record(rs):
    """The JSON result of a :class:`~slump.series.app.results.RootsResult`, each number to
    the digits the result prints; certified, every error is a proven radius (``"proven"``:
    for λ the Krawczyk disc's, for C, C' and h_e* that of their balls)."""
    proven = rs.certified
    modes = [{names.N: m.n,
              names.LAMBDA: records.estimate(m.lam, proven=proven, complex_=True),
              names.C: records.estimate(m.C, proven=proven, complex_=True),
              names.CPRIME: records.estimate(m.Cprime, proven=proven, complex_=True)}
             for m in rs.modes]
    return {names.SF: rs.sf.text, names.HE: records.estimate(rs.he, proven=proven),
            names.COUNT: rs.count, names.COUNT_PROVEN: bool(rs.count_proven),
            names.CONTOUR: {names.CENTRE: records.number(rs.centre),
                            names.RADIUS: records.number(rs.contour_radius)},
            names.MODES: modes}


def run(args):
    from slump.eigen.certify import check_certify

    if args.certify:
        check_certify(args.rtol, args.n, flags=True)
    with progress(args, total=1, desc="slump roots") as bar:
        rs = api.roots(args.sf, args.n, dps=args.dps, rtol=args.rtol, certify=args.certify)
        bar.update()
    return print_result(args, NAME, records.accuracy_block(rs.accuracy, certified=args.certify),
                        result_record, rs)
