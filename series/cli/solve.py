"""``slump solve --sf X [--dps D | --rtol R] [--variant exact|paper] [--at T,T,...] [--json]``:
one avalanche from failure to arrest (paper §3), each quantity with its absolute error,
and the states S*, q*, h*, γ*, surface velocity at the times given."""

from slump.series import api

from ..output import records
from .common import (
    accuracy,
    add_json,
    add_precision,
    add_quiet,
    add_sf,
    emit,
    progress,
    table,
    times,
)

NAME = "solve"
HELP = "one avalanche from failure to arrest: t_e, t_d, t_a, S_a and states at given times"

#: the avalanche's scalar quantities, in the order of the paper (Table 2).
QUANTITIES = ("he", "te", "qe", "td", "Sd", "qd", "phi", "psi", "ta", "Sa")
STATE_FIELDS = ("S", "q", "h", "gamma", "u_surface")


def add_arguments(parser):
    add_sf(parser, help_extra="; S_f* <= 1 is the regime 'none'")
    add_precision(parser)
    parser.add_argument("--variant", choices=("exact", "paper"), default="exact",
                        help="exact (default): t_d* from the full series; paper: the "
                             "two-term shortcuts behind the paper's Table 2")
    parser.add_argument("--at", type=times(), default=[], metavar="T,T,...",
                        help="comma-separated times t* (from failure, >= 0) for the states")
    add_json(parser)
    add_quiet(parser)


def result_record(av, sf, times_given, digits, bar, radii=None):
    """The JSON result of an avalanche: quantities, then the states at ``times_given``.

    ``radii`` maps quantity names to proven radii about the computed values (a certified
    avalanche's); each is printed by the same enclosure rule beside the error."""
    radii = radii or {}
    quantities = {}
    for name in QUANTITIES:
        bar.describe(name)
        quantities[name] = records.estimate(getattr(av, name), digits, radius=radii.get(name))
        bar.update()
    states = []
    for t in times_given:
        s = av.state_at(t.text)
        states.append({"t": t.text, "stage": s.stage,
                       **{f: records.estimate(getattr(s, f), digits) for f in STATE_FIELDS}})
        bar.update()
    return {"sf": sf.text, "regime": av.regime, "variant": av.variant,
            "quantities": quantities, "states": states}


def run(args):
    acc = accuracy(args)
    total = len(QUANTITIES) + len(args.at)
    with progress(args, total=total, desc="slump solve") as bar:
        av = api.avalanche(args.sf, dps=args.dps, rtol=args.rtol, variant=args.variant)
        result = result_record(av, args.sf, args.at, records.asked_digits(acc), bar)
    block = records.accuracy_block(av.accuracy)
    block["rtol"] = None if args.rtol is None else repr(args.rtol)
    if args.json:
        emit(args, NAME, block, result)
        return 0
    print(f"S_f* = {args.sf.text}  regime: {av.regime}  variant: {av.variant}  "
          f"backend: {av.backend} ({av.accuracy.dps} digits)")
    table([[k, records.shown(v)] for k, v in result["quantities"].items()],
          ["quantity", "value ± error"])
    if result["states"]:
        print()
        table([[s["t"], s["stage"], *(records.shown(s[f]) for f in STATE_FIELDS)]
               for s in result["states"]], ["t", "stage", *STATE_FIELDS])
    return 0
