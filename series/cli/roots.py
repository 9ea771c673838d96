"""``slump roots --sf X [--n N] [--dps D | --rtol R] [--certify] [--json]``: the first N
roots λ_n of (3.25) with the coefficients C_n (3.22) and C'_n (3.28), each with its
absolute error; ``--certify`` adds the proven radius of a disc about each λ_n."""

from slump.series import api

from ..output import records
from .common import (
    ROOTS_MAX,
    accuracy,
    add_json,
    add_precision,
    add_quiet,
    add_sf,
    count,
    emit,
    progress,
    table,
)

NAME = "roots"
HELP = "first N roots of K(λ) = 0 (3.25) with the coefficients C_n, C'_n (3.28)"


def add_arguments(parser):
    add_sf(parser, above_one=True)
    parser.add_argument("--n", type=count("--n (number of roots)", 1, ROOTS_MAX), default=3,
                        metavar="N", help=f"number of roots, 1..{ROOTS_MAX} (default 3)")
    add_precision(parser)
    parser.add_argument("--certify", action="store_true",
                        help="add the radius of a disc proven (Arb) to hold exactly each root")
    add_json(parser)
    add_quiet(parser)


def result_record(rs, digits):
    """The JSON result of a :class:`~slump.series.api.RootsResult`."""
    modes = []
    for m in rs.modes:
        modes.append({"n": m.n,
                      "lambda": records.estimate(m.lam, digits, radius=m.radius, complex_=True),
                      "C": records.estimate(m.C, digits, complex_=True),
                      "Cprime": records.estimate(m.Cprime, digits, complex_=True)})
    return {"sf": rs.sf.text, "he": records.estimate(rs.he, digits), "count": rs.count,
            "count_proven": bool(rs.count_proven),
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
    print(f"S_f* = {rs.sf.text}   h_e* = {records.shown(result['he'])}   ({rs.count} roots "
          f"counted inside |λ - {float(rs.centre):.4g}| < {float(rs.contour_radius):.4g}, "
          f"{'proven' if rs.count_proven else 'numerical evidence'})")
    table([[m["n"], records.shown(m["lambda"]), records.shown(m["C"]), records.shown(m["Cprime"])]
           for m in result["modes"]], ["n", "lambda", "C", "C'"])
    return 0
