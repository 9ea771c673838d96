"""``slump solve --sf X [--dps D | --rtol R] [--variant exact|paper] [--at T,T,...] [--certify]
[--json]``: one avalanche from failure to arrest (paper §3), each quantity with its
absolute error, and the states S*, q*, h*, γ*, surface velocity at the times given.

``--certify`` proves every quantity (:func:`slump.series.proof.avalanche.certify_avalanche`):
each error is then a proven radius (``"radius"`` in the JSON) and the result adds a
``"certificate"`` (the proven root count and circle, what each ball rests on).  It needs
S_f* > S_c, ``--dps`` (not ``--rtol``), the exact variant and no ``--at`` (states at
given times are not certified); these are refused before any work (exit 2)."""

from slump.eigen.errors import InputError
from slump.series.app import api
from slump.series.app.cli.common import (
    add_certify,
    add_precision,
    add_sf,
    emit,
    progress,
    table,
    times,
)
from slump.series.quantities import names, records

NAME = "solve"
HELP = "one avalanche from failure to arrest: t_e, t_d, t_a, S_a and states at given times"

#: the avalanche's scalar quantities, in the order of the paper (Table 2).
QUANTITIES = names.MILESTONES
STATE_FIELDS = names.STATE


def add_arguments(parser):
    add_sf(parser, help_extra="; S_f* <= 1 is the regime 'none'")
    add_precision(parser)
    parser.add_argument("--variant", choices=("exact", "paper"), default="exact",
                        help="exact (default): t_d* from the full series; paper: the "
                             "two-term shortcuts behind the paper's Table 2")
    parser.add_argument("--at", type=times(), default=[], metavar="T,T,...",
                        help="comma-separated times t* (from failure, >= 0) for the states")
    add_certify(parser, "prove every quantity (Arb balls: Krawczyk roots with a proven "
                        "count, interval Newton for t_d*, validated Taylor integration to "
                        "arrest); S_f* > S_c, --dps only, no --at")


def result_record(av, times_given, bar):
    """The JSON result of an avalanche: quantities (each to the digits the avalanche
    prints; certified, ``"proven"``), then the states at ``times_given``."""
    quantities = {}
    for name in QUANTITIES:
        bar.describe(name)
        quantities[name] = records.estimate(getattr(av, name), proven=av.certified)
        bar.update()
    states = []
    for t in times_given:
        s = av.state_at(t)
        states.append({names.T: t.text, names.STAGE: s.stage,
                       **{f: records.estimate(getattr(s, f)) for f in STATE_FIELDS}})
        bar.update()
    return {names.SF: av.exact.text, names.REGIME: av.regime, names.VARIANT: av.variant,
            "quantities": quantities, "states": states}


def _check_certify(args):
    """InputError (exit 2) for what a certified solve cannot do, before any work."""
    from slump.eigen.certify import check_certify
    from slump.series.proof.avalanche import check_underdamped

    check_certify(args.rtol, flags=True)
    if args.variant != "exact":
        raise InputError("--certify proves the full-series solution: --variant paper (the "
                         "two-term shortcuts) cannot be certified")
    if args.at:
        raise InputError("--certify proves the milestones only: states at --at times are "
                         "not certified (drop --at, or drop --certify)")
    check_underdamped(args.sf)


def certificate_record(av):
    """What a certified avalanche's balls rest on: the proven count of its root set and
    the proof behind each quantity."""
    c = av.certificate.roots.count
    return {names.COUNT: c.count, names.COUNT_PROVEN: bool(c.proven),
            names.CONTOUR: {names.CENTRE: records.number(c.centre),
                            names.RADIUS: records.number(c.radius)},
            "basis": av.basis}


def run(args):
    if args.certify:
        _check_certify(args)
    total = len(QUANTITIES) + len(args.at)
    with progress(args, total=total, desc="slump solve") as bar:
        av = api.avalanche(args.sf, dps=args.dps, rtol=args.rtol, variant=args.variant,
                           certify=args.certify)
        result = result_record(av, args.at, bar)
    if args.certify:
        result["certificate"] = certificate_record(av)
        block = records.accuracy_block(av.accuracy, certified=True, backend="mpmath")
    else:
        block = records.accuracy_block(av.accuracy)
        block["rtol"] = None if args.rtol is None else repr(args.rtol)
    if args.json:
        emit(args, NAME, block, result)
        return 0
    print(repr(av))  # the lines the Python repr prints, digit for digit
    if args.certify:
        c = result["certificate"]
        print(f"{c[names.COUNT]} roots, count proven in |λ| < "
              f"{float(c[names.CONTOUR][names.RADIUS]):.6g}")
    if result["states"]:
        print()
        table([[s[names.T], s[names.STAGE], *(records.shown(s[f]) for f in STATE_FIELDS)]
               for s in result["states"]], [names.T, names.STAGE, *STATE_FIELDS])
    return 0
