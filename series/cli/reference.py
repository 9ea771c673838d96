"""``slump reference (--sf X | --scene FILE [--variant NAME]) --out DIR``: direct-solver
reference data (CSV + JSON sidecar).

With ``--scene`` S_f* comes from the scene's brittleness (an ``--sf`` that disagrees is an
error) and the series and profiles are also written in physical units
(``<stem>_dimensional.csv``, ``<stem>_profiles_dimensional.csv``, a "dimensional" block in the
sidecar); see :mod:`series.direct.dimensional_output`.  The scene is read and checked before
anything is solved or written.
"""

import argparse
import math

from slump.eigen.errors import InputError
from slump.series import scenes
from slump.series.direct.dimensional_output import scene_scales, write_dimensional
from slump.series.direct.options import add_solver_arguments, run_ladder
from slump.series.direct.reference import build_reference, default_times, write_reference

NAME = "reference"
HELP = "write reference time series and velocity profiles from the direct solver"

#: relative difference below which --sf and the scene's S_f* count as the same number.
SF_AGREEMENT = 1e-12


class _OptionalSf:
    """The parser, with the shared ``--sf`` made optional (a scene can give S_f*)."""

    def __init__(self, parser):
        self._parser = parser

    def add_argument(self, *names, **kwargs):
        if "--sf" in names:
            kwargs.update(required=False, default=None,
                          help="failure slope S_f* (> 1); optional with --scene")
        return self._parser.add_argument(*names, **kwargs)


def add_arguments(parser):
    add_solver_arguments(_OptionalSf(parser))
    parser.add_argument("--scene", metavar="FILE", default=None,
                        help="scene (TOML) giving S_f* and the physical parameters: also write "
                             "the data in physical units")
    parser.add_argument("--variant", metavar="NAME", default=None,
                        help="use [variants.NAME] of the scene file")
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--times", type=int, default=241,
                        help="number of uniform sample times up to 1.1 t_a (default 241)")
    parser.add_argument("--profile-times", type=float, nargs="+", default=None,
                        help="times of the velocity profiles (default: t_e/2, t_e, mid-bypass, "
                             "t_d, mid-detrainment)")


def scene_of(args):
    """The :class:`SceneScales` of ``--scene`` (None without one) and the S_f* to solve for."""
    if args.scene is None:
        if args.variant is not None:
            raise InputError("--variant needs --scene")
        if args.sf is None:
            raise InputError("give --sf X or --scene FILE")
        return None, args.sf
    ss = scene_scales(scenes.load(args.scene, args.variant), args.variant)
    sf = float(ss.sf)
    if args.sf is not None and not math.isclose(args.sf, sf, rel_tol=SF_AGREEMENT):
        raise InputError(f"--sf {args.sf!r} differs from S_f* = {sf!r} of scene {args.scene}; "
                         "give only one of them")
    return ss, sf


def run(args):
    if args.times < 2:
        raise InputError(f"--times must be at least 2, got {args.times}")
    ss, sf = scene_of(args)
    trajs, m = run_ladder(argparse.Namespace(**{**vars(args), "sf": sf}))
    ref = build_reference(sf, trajs, m, times=default_times(m, args.times),
                          profile_times=args.profile_times)
    extra_paths, extra = (), None
    if ss is not None:
        extra_paths, block = write_dimensional(ref, ss, args.out)
        extra = {"dimensional": block}
    for path in (*write_reference(ref, args.out, extra), *extra_paths):
        print(path)
    return 0
