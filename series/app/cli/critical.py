"""``slump critical [--dps D | --rtol R] [--certify] [--json]``: critical damping (§3.2),
the double root (λ_c, S_f,crit*), h_e*(S_c) and the Puiseux coefficients a, b, c of
λ_{1,2} ≈ λ_c ∓ a ε^{1/2} + b ε ∓ c ε^{3/2}, ε = S_c − S_f*; ``--certify`` proves a
box (Krawczyk, Arb) holding exactly one double root: S_c, λ_c and h_e*(S_c) then carry
proven radii (the Puiseux coefficients stay estimates); not with ``--rtol``."""

from slump.series.app import api
from slump.series.app.cli import common
from slump.series.quantities import names, records

NAME = "critical"
HELP = "critical damping: the double root (λ_c, S_f,crit*) and its Puiseux expansion"


def add_arguments(parser):
    common.add_precision(parser, rtol_note=common.RTOL_DIGITS_ONLY)
    common.add_certify(parser, "prove (Krawczyk test in Arb) a box about (λ_c, S_c) holding one "
                        "double root: S_c, λ_c, h_e*(S_c) with proven radii (--dps only)")


def result_record(cp):
    """The JSON result of a :class:`~slump.series.app.results.CriticalResult`, each number
    to the digits the result prints; certified, the errors of S_c, λ_c and h_e*(S_c) are
    proven radii (``"proven"``); the Puiseux coefficients are estimates."""
    quantities = dict(zip(names.CRITICAL, (cp.sf_crit, cp.lambda_crit, cp.he_crit)))
    out = {k: records.estimate(est, proven=cp.certified) for k, est in quantities.items()}
    out[names.PUISEUX] = {k: records.estimate(c)
                          for k, c in zip(names.PUISEUX_COEFFICIENTS, cp.puiseux)}
    return out


def run(args):
    from slump.eigen.certify import check_certify

    if args.certify:
        check_certify(args.rtol, flags=True)
    with common.progress(args, total=1, desc="slump critical") as bar:
        cp = api.critical(dps=args.dps, rtol=args.rtol, certify=args.certify)
        bar.update()
    # the critical point is always computed in mpmath, whatever backend an rtol suggests
    block = records.accuracy_block(cp.accuracy, certified=args.certify, backend="mpmath")
    return common.print_result(args, NAME, block, result_record, cp)
