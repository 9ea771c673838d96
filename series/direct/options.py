"""Command-line options shared by ``slump reference``, ``slump compare`` and ``slump verify``."""

import math

from slump.eigen.errors import CheckFailed, InputError

from .solver import Controls, Resolution
from .summary import DEFAULT_BASE, DEFAULT_LEVELS, ladder, milestones, solve_levels


def add_solver_arguments(parser, levels=DEFAULT_LEVELS):
    """--sf, --n, --dsigma, --levels, --t-max, --no-progress."""
    parser.add_argument("--sf", type=float, required=True, help="failure slope S_f* (> 1)")
    parser.add_argument("--n", type=int, default=DEFAULT_BASE.n,
                        help=f"intervals in s=eta^(3/4) on the coarsest level "
                             f"(default {DEFAULT_BASE.n})")
    parser.add_argument("--dsigma", type=float, default=DEFAULT_BASE.dsigma,
                        help=f"stretched-time step on the coarsest level "
                             f"(default {DEFAULT_BASE.dsigma})")
    parser.add_argument("--levels", type=int, default=levels,
                        help=f"resolutions, each halving both spacings (default {levels})")
    parser.add_argument("--t-max", type=float, default=40.0,
                        help="give up on arrest after this time (default 40)")
    parser.add_argument("--no-progress", action="store_true", help="no progress line on stderr")


def resolutions_from(args):
    """The ladder of resolutions the options describe."""
    if not math.isfinite(args.sf) or args.sf <= 1:
        raise InputError(f"--sf must be a finite number > 1, got {args.sf}")
    return ladder(Resolution(args.n, args.dsigma), args.levels)


def controls_from(args):
    if not math.isfinite(args.t_max) or args.t_max <= 0:
        raise InputError(f"--t-max must be positive, got {args.t_max}")
    return Controls(t_max=args.t_max, progress=not args.no_progress)


def run_ladder(args):
    """Solve the ladder; an interrupt reports what was completed and raises CheckFailed."""
    resolutions, controls = resolutions_from(args), controls_from(args)
    trajs = solve_levels(args.sf, resolutions, controls, stop_on_interrupt=True)
    if _interrupted(trajs[-1]):
        raise CheckFailed(partial_report(trajs, len(resolutions)))
    return trajs, milestones(trajs)


def _interrupted(traj):
    return traj.message.startswith("interrupted")


def partial_report(trajs, total):
    """One line saying honestly what an interrupted ladder computed (no error bars)."""
    done = [t for t in trajs if not _interrupted(t)]
    parts = [f"interrupted: {len(done)} of {total} resolutions completed"]
    if trajs and _interrupted(trajs[-1]):
        parts.append(f"last run (n={trajs[-1].resolution.n}) {trajs[-1].message}")
    for t in done[-1:]:
        sw = [f"{s.before}->{s.after} at t={s.t:.6g}" for s in t.switches]
        ta = f"; arrest t={t.arrest.t:.6g}" if t.arrest else ""
        parts.append(f"finest completed (n={t.resolution.n}, unverified): {', '.join(sw)}{ta}")
    return "; ".join(parts)
