"""``slump roots --sf X [--n N] [--dps D | --rtol R] [--certify] [--json]``: the first N
roots λ_n of (3.25) with the coefficients C_n (3.22) and C'_n (3.28), each with its
absolute error; ``--certify`` proves them (:func:`slump.eigen.certify.certify_first`):
Krawczyk discs, balls of C_n, C'_n, h_e*, and a proven count of a circle holding them,
each error then a proven radius (``"radius"``); not with ``--rtol``, at most 200 roots."""

from slump.series.app import api
from slump.series.app.cli import common
from slump.series.app.cli.common import (
    ROOTS_MAX,
    accuracy,
    add_json,
    add_precision,
    add_quiet,
    add_sf,
    count,
    emit,
    progress,
)
from slump.series.quantities import records

NAME = "roots"
HELP = "first N roots of K(λ) = 0 (3.25) with the coefficients C_n, C'_n (3.28)"


def add_arguments(parser):
    add_sf(parser, above_one=True)
    parser.add_argument("--n", type=count("--n (number of roots)", 1, ROOTS_MAX), default=3,
                        metavar="N", help=f"number of roots, 1..{ROOTS_MAX} (default 3)")
    add_precision(parser)
    parser.add_argument("--certify", action="store_true",
                        help="prove the roots (Krawczyk discs in Arb), C_n, C'_n and the root "
                             "count (argument principle in ball arithmetic); with --dps only, "
                             "N <= 200")
    add_json(parser)
    add_quiet(parser)


def result_record(rs, digits):
    """The JSON result of a :class:`~slump.series.app.api.RootsResult`; certified, every
    quantity carries its proven ``radius`` (for λ the Krawczyk disc's, for C, C' and
    h_e* that of their balls, equal to the error)."""
    def proven(est):
        return est.error if rs.count_proven else None

    modes = []
    for m in rs.modes:
        modes.append({"n": m.n,
                      "lambda": records.estimate(m.lam, digits, radius=m.radius, complex_=True),
                      "C": records.estimate(m.C, digits, radius=proven(m.C), complex_=True),
                      "Cprime": records.estimate(m.Cprime, digits, radius=proven(m.Cprime),
                                                 complex_=True)})
    return {"sf": rs.sf.text, "he": records.estimate(rs.he, digits, radius=proven(rs.he)),
            "count": rs.count, "count_proven": bool(rs.count_proven),
            "contour": {"centre": records.number(rs.centre),
                        "radius": records.number(rs.contour_radius)},
            "modes": modes}


def run(args):
    acc = accuracy(args)
    with progress(args, total=1, desc="slump roots") as bar:
        rs = api.roots(args.sf, args.n, dps=args.dps, rtol=args.rtol, certify=args.certify)
        bar.update()
    result = result_record(rs, records.asked_digits(acc))
    if args.json:
        emit(args, NAME, records.accuracy_block(rs.accuracy, certified=args.certify), result)
        return 0
    show = common.shown_proven if rs.count_proven else records.shown
    print(f"S_f* = {rs.sf.text}   h_e* = {show(result['he'])}   ({rs.count} roots "
          f"counted inside |λ - {float(rs.centre):.4g}| < {float(rs.contour_radius):.4g}, "
          f"{'proven' if rs.count_proven else 'numerical evidence'})")
    common.table([[m["n"], show(m["lambda"]), show(m["C"]), show(m["Cprime"])]
                  for m in result["modes"]], ["n", "lambda", "C", "C'"])
    if rs.count_proven:
        print(common.PROVEN_NOTE)
    return 0
