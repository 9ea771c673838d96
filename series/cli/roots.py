"""``slump roots``: the first N roots λ_n with C_n and C'_n."""

import mpmath
from slump.eigen import find_roots
from slump.eigen.certify import certify_roots
from slump.eigen.roots import roots_to_tolerance
from slump.series.projection import project

from .common import add_dps, add_sf, cnum, digits, emit, num, table

NAME = "roots"
HELP = "first N roots of K(λ) = 0 (3.25) with the coefficients C_n, C'_n"


def add_arguments(parser):
    add_sf(parser)
    parser.add_argument("--n", type=int, default=3, help="number of roots (default 3)")
    add_dps(parser, 20)
    parser.add_argument("--certify", action="store_true",
                        help="add a certified radius per root (Arb ball arithmetic)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    if args.rtol is not None:
        rs = roots_to_tolerance(args.sf, args.n, args.rtol)
    else:
        rs = find_roots(args.sf, args.n, dps=args.dps or args.default_dps)
    modes = project(rs)
    radii = certify_roots(rs) if args.certify else None
    d = digits(args, rs.dps)
    rows = []
    for k, (root, C, Cp, Ce) in enumerate(zip(rs.roots, modes.C, modes.Cprime, modes.C_error)):
        row = {"n": root.n, "lambda": cnum(root.value, d), "C": cnum(C, d),
               "Cprime": cnum(Cp, d), "error": mpmath.nstr(max(root.error, Ce), 3)}
        if radii is not None:
            row["radius"] = mpmath.nstr(radii[k], 3)
        rows.append(row)
    if args.json:
        emit({"sf": num(rs.sf, d), "dps": d, "he": num(rs.h, d), "roots": rows})
    else:
        print(f"S_f* = {num(rs.sf, d)}   h_e* = {num(rs.h, d)}   "
              f"({rs.count} roots counted inside |λ - {mpmath.nstr(rs.centre, 4)}| < "
              f"{mpmath.nstr(rs.radius, 4)})")
        extra = ["radius"] if radii is not None else []
        table([[r["n"], _c(r["lambda"]), _c(r["C"]), _c(r["Cprime"]), r["error"],
                *(r[k] for k in extra)] for r in rows], ["n", "lambda", "C", "C'", "error", *extra])
    return 0


def _c(z):
    if z["im"] in ("0.0", None):
        return z["re"]
    sign = "" if z["im"].startswith("-") else "+"
    return f"{z['re']} {sign}{z['im']}i"
