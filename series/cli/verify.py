"""``slump verify --sf X [--json]``: the direct solver against the semi-analytic solution."""

import json

from slump.series.avalanche import Avalanche
from slump.series.direct.compare import against_semianalytic
from slump.series.direct.options import add_solver_arguments, run_ladder
from slump.series.direct.summary import MILESTONES

NAME = "verify"
HELP = "solve the full moving-boundary problem directly and compare with the semi-analytic one"
METHOD = "direct: eta=y/h, grid uniform in eta^(3/4), BDF2 in stretched time, active-set base"


def add_arguments(parser):
    add_solver_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--dps", type=int, default=15,
                        help="digits of the semi-analytic solution (default 15)")


def _semi_dict(av):
    out = {"regime": av.regime}
    for name in MILESTONES:
        est = getattr(av, name)
        out[name] = None if est is None else {"value": float(est.value),
                                              "error": float(est.error)}
    return out


def run(args):
    trajs, m = run_ladder(args)
    av = Avalanche(args.sf, dps=args.dps)
    agreement = against_semianalytic(m, av)
    record = {
        "sf": args.sf,
        "method": METHOD,
        "resolutions": [{"n": r.n, "dsigma": r.dsigma} for r in m.resolutions],
        **m.as_dict(),
        "errors": {a.name: {"difference": a.difference, "combined_error": a.combined_error,
                            "within_error": a.consistent} for a in agreement},
        "semi_analytic": _semi_dict(av),
    }
    if args.json:
        print(json.dumps(record))
        return 0
    for a in agreement:
        print(f"{a.name:3s} direct {a.direct:.8f}±{a.direct_error:.1e}  semi {a.semi:.8f}  "
              f"diff {a.difference:+.2e}  {'ok' if a.consistent else 'DIFFERS'}")
    return 0
