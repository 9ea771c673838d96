"""Command-line options shared by ``slump reference``, ``slump compare`` and ``slump verify``.

``--grid`` is the number of intervals in s = η^{3/4} on the coarsest level, ``--dsigma`` its
step in stretched time, ``--levels`` the number of resolutions (each halves both), ``--t-max``
the time after which a run gives up on arrest.  Limits: see :data:`GRID_MAX`, ... below; the
direct solver works in IEEE double, so it needs S_f* − 1 ≥ :data:`SF_EXCESS_MIN`.
"""

from fractions import Fraction

from slump.eigen.errors import InputError
from slump.eigen.inputs import read_real
from slump.series.app.cli import common

#: coarsest-level intervals, levels and finest intervals accepted.
GRID_MIN, GRID_MAX = 4, 4096
LEVELS_MAX = 8
FINEST_MAX = 1 << 16
#: smallest S_f* − 1 the float64 direct solver is given (its time scale is (S_f* − 1)^{3/4}).
SF_EXCESS_MIN = 1e-6
#: largest t_max (dimensionless).
T_MAX = 1e4


def add_solver_arguments(parser, sf_required=True, levels=None):
    """--sf, --grid, --dsigma, --levels (default ``levels``, or the solver's), --t-max,
    --quiet.  The direct solver (NumPy, SciPy) is imported here and in the functions below,
    not with the module, so that ``slump --help`` starts fast."""
    from slump.series.direct.summary import DEFAULT_BASE, DEFAULT_LEVELS

    levels = DEFAULT_LEVELS if levels is None else levels
    common.add_sf(parser, above_one=True, required=sf_required,
                  help_extra="" if sf_required else "; optional with --scene")
    parser.add_argument("--grid", type=common.count("--grid (intervals)", GRID_MIN, GRID_MAX),
                        default=DEFAULT_BASE.n, metavar="N",
                        help=f"intervals in s = eta^(3/4) on the coarsest level, "
                             f"{GRID_MIN}..{GRID_MAX} (default {DEFAULT_BASE.n})")
    parser.add_argument("--dsigma", type=common.real("--dsigma", 0, 1, lo_open=True),
                        default=DEFAULT_BASE.dsigma, metavar="DS",
                        help=f"stretched-time step on the coarsest level, in (0, 1] "
                             f"(default {DEFAULT_BASE.dsigma})")
    parser.add_argument("--levels", type=common.count("--levels", 2, LEVELS_MAX),
                        default=levels, metavar="L",
                        help=f"resolutions, each halving both spacings, 2..{LEVELS_MAX} "
                             f"(default {levels})")
    parser.add_argument("--t-max", type=common.real("--t-max", 0, T_MAX, lo_open=True),
                        default=40.0, metavar="T",
                        help=f"give up on arrest after this time t*, in (0, {T_MAX:g}] "
                             "(default 40)")
    common.add_quiet(parser)


def check_sf(sf):
    """S_f* as a float for the direct solver; InputError when S_f* − 1 is too small
    (decided on the exact value: 1.000001 is accepted)."""
    if read_real(sf, "S_f*").fraction - 1 < Fraction(repr(SF_EXCESS_MIN)):
        raise InputError(f"--sf: the direct solver works in IEEE double and needs "
                         f"S_f* - 1 >= {SF_EXCESS_MIN:g}, got S_f* = {sf}")
    return float(sf)


def resolutions_from(args):
    """The ladder of resolutions the options describe (checked)."""
    from slump.series.direct.solver import Resolution
    from slump.series.direct.summary import ladder

    finest = args.grid * 2 ** (args.levels - 1)
    if finest > FINEST_MAX:
        raise InputError(f"--grid {args.grid} with --levels {args.levels} needs {finest} "
                         f"intervals on the finest level; at most {FINEST_MAX} are allowed")
    return ladder(Resolution(args.grid, args.dsigma), args.levels)


def controls_from(args):
    from slump.series.direct.solver import Controls

    return Controls(t_max=args.t_max, progress=False)


def run_ladder(args, sf=None):
    """:func:`solve_ladder` and the milestones: (trajectories, milestones)."""
    from slump.series.direct.summary import milestones

    trajs = solve_ladder(args, sf)
    return trajs, milestones(trajs)


def solve_ladder(args, sf=None):
    """Solve the ladder level by level (a progress bar on a terminal); returns the
    trajectories.  Ctrl-C raises :class:`~slump.series.app.cli.common.Interrupted` saying what
    was completed."""
    from slump.series.direct.summary import solve_levels

    sf = check_sf(args.sf if sf is None else sf)
    resolutions, controls = resolutions_from(args), controls_from(args)
    trajs = []
    with common.progress(args, total=len(resolutions), desc="slump direct",
                         unit="level") as bar:
        for res in resolutions:
            bar.describe(f"n={res.n} dsigma={res.dsigma:g}")
            (traj,) = solve_levels(sf, (res,), controls, stop_on_interrupt=True)
            trajs.append(traj)
            if _interrupted(traj):
                raise common.Interrupted(partial_report(trajs, len(resolutions)))
            bar.update()
    return tuple(trajs)


def _interrupted(traj):
    return traj.message.startswith("interrupted")


def partial_report(trajs, total):
    """One line saying honestly what an interrupted ladder computed (no error bars)."""
    done = [t for t in trajs if not _interrupted(t)]
    parts = [f"{len(done)} of {total} resolutions completed, nothing written"]
    if trajs and _interrupted(trajs[-1]):
        parts.append(f"last run (n={trajs[-1].resolution.n}) {trajs[-1].message}")
    for t in done[-1:]:
        sw = [f"{s.before}->{s.after} at t={s.t:.6g}" for s in t.switches]
        ta = f"; arrest t={t.arrest.t:.6g}" if t.arrest else ""
        parts.append(f"finest completed (n={t.resolution.n}, unverified): {', '.join(sw)}{ta}")
    return "; ".join(parts)
