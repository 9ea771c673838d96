"""Command-line options shared by ``slump reference``, ``slump compare`` and ``slump verify``.

``--method`` picks the solver of the full problem: ``spectral`` (default; Chebyshev
collocation and Radau IIA from t_e*, :mod:`series.direct.spectral_run`, error bars from three
runs) or ``bdf2`` (the second-order finite-volume solver from rest, :mod:`series.direct.solver`,
Richardson error bars over a ladder: the independent check).  Spectral options: ``--nodes``
(Chebyshev intervals of the finest run), ``--tol`` (its time tolerance), ``--stages`` (Radau
IIA stages), ``--dps`` (digits: MPFR arithmetic beyond 16, doubles otherwise).  BDF2
options: ``--grid`` (intervals in s = η^{3/4} on the coarsest level), ``--dsigma`` (its step),
``--levels`` (resolutions, each halving both).  ``--t-max`` (give up on arrest) serves both.
Options of the other method are refused.  Limits: see :data:`GRID_MAX`, ... below; the
double-precision solvers need S_f* − 1 ≥ :data:`SF_EXCESS_MIN`.  The solvers (NumPy, SciPy)
are imported in the functions below, not with the module, so that ``slump --help`` starts
fast.
"""

from fractions import Fraction

from slump.eigen.errors import InputError
from slump.eigen.inputs import read_real
from slump.series.app.cli import common

METHODS = ("spectral", "bdf2")
#: coarsest-level intervals, levels and finest intervals accepted (BDF2).
GRID_MIN, GRID_MAX = 4, 4096
LEVELS_MAX = 8
FINEST_MAX = 1 << 16
#: smallest S_f* − 1 the double-precision solvers are given (time scale (S_f* − 1)^{3/4}).
SF_EXCESS_MIN = 1e-6
#: largest t_max (dimensionless).
T_MAX = 1e4
#: digits of the spectral solver's MPFR arithmetic (doubles at 16 and below).
SPECTRAL_DPS_MAX = 100
DOUBLE_DIGITS = 16
#: tolerances of the spectral solver's finest run.
TOL_MIN, TOL_MAX = 1e-30, 1e-4
#: Radau IIA stages unless --stages says otherwise.
DEFAULT_STAGES = 7
#: the options that belong to one method only, by method.
OWN = {"spectral": ("nodes", "tol", "stages"), "bdf2": ("grid", "dsigma", "levels")}


def add_solver_arguments(parser, sf_required=True, levels=None, dps=True):
    """--sf, --method, the spectral and the BDF2 options (BDF2 ladder of ``levels``, or the
    solver's default), --t-max, --quiet (and --dps)."""
    from slump.series.direct.summary import DEFAULT_LEVELS

    levels = DEFAULT_LEVELS if levels is None else levels
    common.add_sf(parser, above_one=True, required=sf_required,
                  help_extra="" if sf_required else "; optional with --scene")
    parser.add_argument("--method", choices=METHODS, default="spectral",
                        help="solver of the full problem: spectral (default; Chebyshev "
                             "collocation, Radau IIA, from t_e*) or bdf2 (finite volumes "
                             "from rest, the independent check)")
    _add_spectral(parser, dps)
    _add_bdf2(parser, levels)
    parser.add_argument("--t-max", type=common.real("--t-max", 0, T_MAX, lo_open=True),
                        default=40.0, metavar="T",
                        help=f"give up on arrest after this time t*, in (0, {T_MAX:g}] "
                             "(default 40)")
    common.add_quiet(parser)


def _add_spectral(parser, dps):
    from slump.series.direct import spectral_ladder
    from slump.series.direct.chebyshev import NODES_MAX, NODES_MIN
    from slump.series.direct.radau import STAGES

    parser.add_argument("--nodes", type=common.count("--nodes (Chebyshev intervals)",
                                                     NODES_MIN + spectral_ladder.NODES_STEP,
                                                     NODES_MAX),
                        default=None, metavar="N",
                        help="spectral: Chebyshev intervals of the finest run (default 48 in "
                             "doubles, 64 with --dps 25, more beyond)")
    parser.add_argument("--tol", type=common.real("--tol", TOL_MIN, TOL_MAX), default=None,
                        metavar="T", help=f"spectral: time tolerance of the finest run, in "
                                          f"[{TOL_MIN:g}, {TOL_MAX:g}] (default 1e-12 in "
                                          "doubles, 10^-(D/2+2) with --dps D)")
    parser.add_argument("--stages", type=int, choices=STAGES, default=None,
                        help=f"spectral: Radau IIA stages (order 2s-1; default "
                             f"{DEFAULT_STAGES})")
    if dps:
        parser.add_argument("--dps", type=common.count("--dps (significant digits)", 5,
                                                       SPECTRAL_DPS_MAX),
                            default=None, metavar="D",
                            help=f"spectral: digits of the arithmetic, up to "
                                 f"{SPECTRAL_DPS_MAX} (MPFR above {DOUBLE_DIGITS}; default "
                                 "IEEE double)")


def _add_bdf2(parser, levels):
    from slump.series.direct.summary import DEFAULT_BASE

    parser.add_argument("--grid", type=common.count("--grid (intervals)", GRID_MIN, GRID_MAX),
                        default=None, metavar="N",
                        help=f"bdf2: intervals in s = eta^(3/4) on the coarsest level, "
                             f"{GRID_MIN}..{GRID_MAX} (default {DEFAULT_BASE.n})")
    parser.add_argument("--dsigma", type=common.real("--dsigma", 0, 1, lo_open=True),
                        default=None, metavar="DS",
                        help=f"bdf2: stretched-time step on the coarsest level, in (0, 1] "
                             f"(default {DEFAULT_BASE.dsigma})")
    parser.add_argument("--levels", type=common.count("--levels", 2, LEVELS_MAX),
                        default=None, metavar="L",
                        help=f"bdf2: resolutions, each halving both spacings, 2..{LEVELS_MAX} "
                             f"(default {levels})")
    parser.set_defaults(default_levels=levels)


def check_method_options(args):
    """InputError when an option of the method not chosen was given."""
    other = "bdf2" if args.method == "spectral" else "spectral"
    given = [name for name in OWN[other] if getattr(args, name, None) is not None]
    if given:
        flags = ", ".join(f"--{g}" for g in given)
        raise InputError(f"{flags} belong(s) to --method {other}, not --method {args.method}")
    if args.method == "bdf2" and spectral_dps(args) is not None:
        raise InputError("--method bdf2 works in IEEE double; --dps asks for the spectral "
                         "solver's multiple precision")


def spectral_dps(args):
    """The digits of the spectral arithmetic: None (doubles) unless --dps > 16."""
    dps = getattr(args, "dps", None)
    return dps if dps is not None and dps > DOUBLE_DIGITS else None


def check_sf(sf):
    """S_f* as a float for the double-precision solvers; InputError when S_f* − 1 is too
    small (decided on the exact value: 1.000001 is accepted)."""
    if read_real(sf, "S_f*").fraction - 1 < Fraction(repr(SF_EXCESS_MIN)):
        raise InputError(f"--sf: the direct solvers need S_f* - 1 >= {SF_EXCESS_MIN:g}, "
                         f"got S_f* = {sf}")
    return float(sf)


# --- spectral ----------------------------------------------------------------------------
def spectral_ladder_from(args):
    """The :class:`~series.direct.spectral_ladder.SpectralLadder` the options describe."""
    from slump.series.direct import spectral_ladder

    stages = DEFAULT_STAGES if args.stages is None else args.stages
    return spectral_ladder.ladder_of(args.nodes, args.tol, stages, spectral_dps(args))


def spectral_controls_from(args):
    from slump.series.direct.spectral_run import SpectralControls

    return SpectralControls(dps=spectral_dps(args), t_max=args.t_max)


def run_spectral(args, sf, build):
    """``build(ladder, controls, progress)`` under a progress bar over the ladder's runs;
    Ctrl-C raises :class:`~slump.series.app.cli.common.Interrupted` (nothing is kept)."""
    lad, controls = spectral_ladder_from(args), spectral_controls_from(args)
    with common.progress(args, total=len(lad.resolutions), desc="slump spectral",
                         unit="run") as bar:
        started = []

        def progress(res):
            if started:
                bar.update()
            started.append(res)
            bar.describe(str(res))

        try:
            return build(lad, controls, progress)
        except KeyboardInterrupt:
            done = max(len(started) - 1, 0)
            raise common.Interrupted(f"{done} of {len(lad.resolutions)} spectral runs "
                                     "completed, nothing kept") from None


def spectral_milestones_of(args, sf):
    """The spectral ladder's milestones: (runs, milestones)."""
    from slump.series.direct import spectral_ladder

    def build(lad, controls, progress):
        runs = spectral_ladder.solve_ladder(sf, lad, (), controls, progress)
        return runs, spectral_ladder.spectral_milestones(runs)

    return run_spectral(args, sf, build)


# --- bdf2 --------------------------------------------------------------------------------
def resolutions_from(args):
    """The BDF2 ladder of resolutions the options describe (checked)."""
    from slump.series.direct.solver import Resolution
    from slump.series.direct.summary import DEFAULT_BASE, ladder

    grid = DEFAULT_BASE.n if args.grid is None else args.grid
    dsigma = DEFAULT_BASE.dsigma if args.dsigma is None else args.dsigma
    levels = args.default_levels if args.levels is None else args.levels
    finest = grid * 2 ** (levels - 1)
    if finest > FINEST_MAX:
        raise InputError(f"--grid {grid} with --levels {levels} needs {finest} "
                         f"intervals on the finest level; at most {FINEST_MAX} are allowed")
    return ladder(Resolution(grid, dsigma), levels)


def controls_from(args):
    from slump.series.direct.solver import Controls

    return Controls(t_max=args.t_max, progress=False)


def run_ladder(args, sf=None):
    """:func:`solve_ladder` and the milestones: (trajectories, milestones)."""
    from slump.series.direct.summary import milestones

    trajs = solve_ladder(args, sf)
    return trajs, milestones(trajs)


def solve_ladder(args, sf=None):
    """Solve the BDF2 ladder level by level (a progress bar on a terminal); returns the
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
