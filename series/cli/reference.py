"""``slump reference --sf X --out DIR``: direct-solver reference data (CSV + JSON sidecar)."""

from eigen.errors import InputError
from series.direct.options import add_solver_arguments, run_ladder
from series.direct.reference import build_reference, default_times, write_reference

NAME = "reference"
HELP = "write reference time series and velocity profiles from the direct solver"


def add_arguments(parser):
    add_solver_arguments(parser)
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--times", type=int, default=241,
                        help="number of uniform sample times up to 1.1 t_a (default 241)")
    parser.add_argument("--profile-times", type=float, nargs="+", default=None,
                        help="times of the velocity profiles (default: t_e/2, t_e, mid-bypass, "
                             "t_d, mid-detrainment)")


def run(args):
    if args.times < 2:
        raise InputError(f"--times must be at least 2, got {args.times}")
    trajs, m = run_ladder(args)
    ref = build_reference(args.sf, trajs, m, times=default_times(m, args.times),
                          profile_times=args.profile_times)
    for path in write_reference(ref, args.out):
        print(path)
    return 0
