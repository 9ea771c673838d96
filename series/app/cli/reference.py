"""``slump reference (--sf X | --scene FILE [--variant NAME]) --out DIR``: direct-solver
reference data (CSV + JSON sidecar).

With ``--scene`` S_f* comes from the scene's brittleness (an ``--sf`` that disagrees is an
error) and the series and profiles are also written in physical units
(``<stem>_dimensional.csv``, ``<stem>_profiles_dimensional.csv``, a "dimensional" block in the
sidecar); see :mod:`slump.series.app.output.reference_units`.  Everything is checked before
anything is solved; the set is written into a temporary directory renamed onto DIR at the end,
so DIR holds a complete set or its previous content.  The sidecar records each file's row count and
SHA-256, which ``slump compare`` verifies.
"""

import json
import math

import numpy as np
from slump.eigen.errors import InputError
from slump.series.app.cli import common
from slump.series.app.cli.direct_options import add_solver_arguments, check_sf, run_ladder
from slump.series.app.files import atomic_directory, directory_lock
from slump.series.app.output.reference import write_reference
from slump.series.app.output.reference_units import write_dimensional
from slump.series.app.output.sidecar import SIDECAR_MAX
from slump.series.direct.reference import build_reference, default_times
from slump.series.physical import scenes
from slump.series.physical.reference_units import scene_scales
from slump.series.quantities import records

NAME = "reference"
HELP = "write reference time series and velocity profiles from the direct solver"

#: relative difference below which --sf and the scene's S_f* count as the same number.
SF_AGREEMENT = 1e-12
#: most uniform sample times, and most profile times.
SAMPLES_MAX = 100_000
PROFILES_MAX = 100


def add_arguments(parser):
    add_solver_arguments(parser, sf_required=False)
    parser.add_argument("--scene", type=common.input_file("--scene FILE", scenes.SCENE_MAX),
                        metavar="FILE",
                        default=None, help="scene (TOML) giving S_f* and the physical "
                                           "parameters: also write the data in physical units")
    parser.add_argument("--variant", metavar="NAME", default=None,
                        help="use [variants.NAME] of the scene file")
    parser.add_argument("--out", required=True, metavar="DIR",
                        help="output DIRECTORY (created, or replaced whole if it holds a "
                             "previous slump reference set and nothing else)")
    parser.add_argument("--samples", type=common.count("--samples", 2, SAMPLES_MAX), default=241,
                        metavar="N", help=f"number of uniform sample times up to 1.1 t_a, "
                                          f"2..{SAMPLES_MAX} (default 241)")
    parser.add_argument("--at", type=common.times("profile times"), default=None,
                        metavar="T,T,...",
                        help=f"times t* of the velocity profiles (at most {PROFILES_MAX}; "
                             "default: t_e/2, t_e, mid-bypass, t_d, mid-detrainment)")
    common.add_json(parser, "a summary")


def scene_of(args):
    """The :class:`SceneScales` of ``--scene`` (None without one) and the S_f* to solve for."""
    if args.scene is None:
        if args.variant is not None:
            raise InputError("--variant needs --scene")
        if args.sf is None:
            raise InputError("give --sf X or --scene FILE")
        return None, check_sf(args.sf)
    ss = scene_scales(scenes.load(args.scene, args.variant), args.variant)
    sf = float(ss.sf)
    if args.sf is not None and not math.isclose(float(args.sf), sf, rel_tol=SF_AGREEMENT):
        raise InputError(f"--sf {args.sf.text} differs from S_f* = {sf!r} of scene "
                         f"{args.scene}; give only one of them")
    return ss, check_sf(sf)


def _check_target(out):
    """DIR must be new, empty, or a previous reference set (it will be replaced whole):
    its sidecar is slump's mark, and it holds nothing but the files of its set."""
    out = common.check_out_dir(out, NAME, owned=lambda d: bool(_sidecars(d)))
    if out.exists():
        extra = sorted(p.name for p in out.iterdir() if p.name not in _set_files(out))
        if extra:
            raise InputError(f"--out {str(out)!r} holds files that are not of its slump "
                             f"reference set ({', '.join(extra[:3])}); the set is replaced "
                             "whole, so move them or choose another directory")
    return out


def _sidecars(directory):
    """{sidecar name: its JSON} of the reference sidecars in ``directory``."""
    found = {}
    for path in directory.glob("*.json"):
        try:
            meta = json.loads(path.read_bytes()[:SIDECAR_MAX].decode("utf-8"))
        except (OSError, UnicodeDecodeError, ValueError):
            continue
        if isinstance(meta, dict) and meta.get("format") == "slump-reference":
            found[path.name] = meta
    return found


def _set_files(directory):
    """The names of the files of the reference set(s) in ``directory``: the sidecars and
    the files they list."""
    names = set()
    for name, meta in _sidecars(directory).items():
        names.add(name)
        for block in (meta, meta.get("dimensional")):
            listed = block.get("files") if isinstance(block, dict) else None
            if isinstance(listed, dict):
                names |= {v for v in listed.values() if isinstance(v, str)}
    return names


def run(args):
    ss, sf = scene_of(args)
    out = _check_target(args.out)
    if args.at is not None and len(args.at) > PROFILES_MAX:
        raise InputError(f"--at: at most {PROFILES_MAX} profile times, got {len(args.at)}")
    profile_times = None if args.at is None else np.array([float(t) for t in args.at])
    with directory_lock(out):
        try:
            trajs, m = run_ladder(args, sf)
            ref = build_reference(sf, trajs, m, times=default_times(m, args.samples),
                                  profile_times=profile_times)
            with atomic_directory(out) as tmp:
                extra_paths, extra = (), None
                if ss is not None:
                    extra_paths, block = write_dimensional(ref, ss, tmp)
                    extra = {"dimensional": block}
                paths = (*write_reference(ref, tmp, extra), *extra_paths)
        except KeyboardInterrupt:
            raise common.Interrupted(f"reference: nothing written, {out} is as it was") \
                from None
    if args.json:
        meta = json.loads((out / paths[2].name).read_text(encoding="utf-8"))
        result = {"out": str(out), "sf": repr(sf),
                  "scene": None if ss is None else str(args.scene),
                  "files": _files(meta), "milestones": _milestones(m)}
        common.emit(args, NAME, records.accuracy_block(backend="direct"), result)
    else:
        for path in paths:
            print(out / path.name)
    return 0


def _files(meta):
    """[{name, rows, sha256}] of every CSV a sidecar records."""
    blocks = [meta] + ([meta["dimensional"]] if "dimensional" in meta else [])
    return [{"name": name, "rows": block["rows"][kind], "sha256": block["sha256"][kind]}
            for block in blocks for kind, name in block["files"].items()]


def _milestones(m):
    """The Richardson-estimated milestones as quantity records (the doubles exactly)."""
    out = {}
    for name in ("he", "te", "qe", "td", "Sd", "qd", "ta", "Sa"):
        est = getattr(m, name)
        out[name] = None if est is None else records.quantity(est.value, est.error, 17)
    return out
