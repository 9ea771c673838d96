"""``slump critical``: S_f,crit*, λ_c, h_e*(S_c) and the Puiseux coefficients (§3.2)."""

import mpmath
from slump.eigen.certify import certify_critical
from slump.eigen.critical import find_critical

from .common import add_dps, emit, num

NAME = "critical"
HELP = "critical damping: the double root (λ_c, S_f,crit*) and its Puiseux expansion"


def add_arguments(parser):
    add_dps(parser, 30)
    parser.add_argument("--certify", action="store_true",
                        help="certify a box about (λ_c, S_c) with Arb (Krawczyk)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    cp = find_critical(args.dps)
    d = args.dps
    radius = mpmath.nstr(certify_critical(cp).radius, 3) if args.certify else None
    obj = {"dps": d, "sf_crit": num(cp.sf_crit, d), "lambda_crit": num(cp.lambda_crit, d),
           "he_crit": num(cp.he_crit, d), "puiseux": [num(c, d) for c in cp.puiseux],
           "radius": radius}
    if args.json:
        emit(obj)
    else:
        for key in ("sf_crit", "lambda_crit", "he_crit"):
            print(f"{key:12s} {obj[key]}")
        for name, value in zip("abc", obj["puiseux"], strict=True):
            print(f"puiseux {name}    {value}")
        if radius is not None:
            print(f"radius       {radius}  (certified half-width of the box)")
    return 0
