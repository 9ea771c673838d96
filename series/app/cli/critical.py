"""``slump critical [--dps D | --rtol R] [--certify] [--json]``: critical damping (§3.2),
the double root (λ_c, S_f,crit*), h_e*(S_c) and the Puiseux coefficients a, b, c of
λ_{1,2} ≈ λ_c ∓ a ε^{1/2} + b ε ∓ c ε^{3/2}, ε = S_c − S_f*; ``--certify`` proves a
box (Krawczyk, Arb) holding exactly one double root: S_c, λ_c and h_e*(S_c) then carry
proven radii (the Puiseux coefficients stay estimates); not with ``--rtol``."""

from slump.series.app import api
from slump.series.app.cli import common
from slump.series.app.cli.common import (
    RTOL_DIGITS_ONLY,
    accuracy,
    add_json,
    add_precision,
    add_quiet,
    emit,
    progress,
    table,
)
from slump.series.quantities import records

NAME = "critical"
HELP = "critical damping: the double root (λ_c, S_f,crit*) and its Puiseux expansion"


def add_arguments(parser):
    add_precision(parser, rtol_note=RTOL_DIGITS_ONLY)
    parser.add_argument("--certify", action="store_true",
                        help="prove (Krawczyk test in Arb) a box about (λ_c, S_c) holding one "
                             "double root: S_c, λ_c, h_e*(S_c) with proven radii (--dps only)")
    add_json(parser)
    add_quiet(parser)


def result_record(cp, digits):
    """The JSON result of a :class:`~slump.series.app.api.CriticalResult`; certified, S_c,
    λ_c and h_e*(S_c) carry their proven ``radius`` (equal to the error); the Puiseux
    coefficients are estimates."""
    def proven(est):
        return est.error if cp.proven else None

    return {"sf_crit": records.estimate(cp.sf_crit, digits, radius=proven(cp.sf_crit)),
            "lambda_crit": records.estimate(cp.lambda_crit, digits,
                                            radius=proven(cp.lambda_crit)),
            "he_crit": records.estimate(cp.he_crit, digits, radius=proven(cp.he_crit)),
            "puiseux": {k: records.estimate(c, digits) for k, c in zip("abc", cp.puiseux)}}


def run(args):
    acc = accuracy(args)
    with progress(args, total=1, desc="slump critical") as bar:
        cp = api.critical(dps=args.dps, rtol=args.rtol, certify=args.certify)
        bar.update()
    result = result_record(cp, records.asked_digits(acc))
    if args.json:
        # the critical point is always computed in mpmath, whatever backend an rtol suggests
        block = records.accuracy_block(cp.accuracy, certified=args.certify, backend="mpmath")
        emit(args, NAME, block, result)
        return 0
    rows = [["S_c", result["sf_crit"]], ["lambda_c", result["lambda_crit"]],
            ["h_e*(S_c)", result["he_crit"]]]
    show = common.shown_proven if cp.proven else records.shown
    table([[k, show(v)] for k, v in rows]
          + [[f"puiseux {k}", records.shown(v)] for k, v in result["puiseux"].items()],
          ["quantity", "value ± error"])
    if cp.proven:
        print(common.PROVEN_NOTE + "; the Puiseux coefficients are estimates")
    return 0
