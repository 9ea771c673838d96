"""``slump solve``: one avalanche from failure to arrest."""

from slump.series.avalanche import QUANTITIES, Avalanche, solve

from .common import add_dps, add_sf, digits, emit, err, num, parse_times, table

NAME = "solve"
HELP = "one avalanche from failure to arrest: t_e, t_d, t_a, S_a and states at given times"

STATE_FIELDS = ("S", "q", "h", "gamma", "u_surface")


def add_arguments(parser):
    add_sf(parser)
    add_dps(parser, 15)
    parser.add_argument("--mode", default="exact", help="exact (default) or paper")
    parser.add_argument("--at", default=None, help="comma-separated times t* for the states")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args):
    times = parse_times(args.at) if args.at is not None else []
    if args.rtol is not None:
        av = solve(args.sf, args.rtol, mode=args.mode)
    else:
        av = Avalanche(args.sf, dps=args.dps or args.default_dps, mode=args.mode)
    d = digits(args, av.dps)
    values = {k: getattr(av, k) for k in QUANTITIES}
    states = [av.state_at(t) for t in times]
    out = {"sf": num(av.sf, d), "dps": d, "mode": av.mode, "regime": av.regime, "path": av.path}
    out.update({k: (None if v is None else num(v.value, d)) for k, v in values.items()})
    out["at"] = [dict({"t": num(s.t, d), "stage": s.stage},
                      **{f: num(getattr(s, f).value, d) for f in STATE_FIELDS}) for s in states]
    out["error"] = {k: err(v) for k, v in values.items()}
    if args.json:
        emit(out)
        return 0
    print(f"S_f* = {out['sf']}  regime: {out['regime']}  mode: {out['mode']}  path: {out['path']}")
    table([[k, out[k], out["error"][k]] for k in QUANTITIES], ["quantity", "value", "error"])
    if states:
        print()
        table([[r["t"], r["stage"], *(r[f] for f in STATE_FIELDS)] for r in out["at"]],
              ["t", "stage", *STATE_FIELDS])
    return 0
