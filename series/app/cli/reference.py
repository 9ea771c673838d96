"""``slump reference (--sf X | --scene FILE [--scene-variant NAME]) --out DIR [--method M]
[--dps D]``: reference data of the full problem (CSV, or ``--format netcdf``: the same data as
netCDF files in the CF conventions, or ``both``; and a JSON sidecar).

``--method spectral`` (default) solves three spectral runs landing on every sample and
profile time, error bars from their spread (doubles, or ``--dps`` digits: then the CSV values
are printed by the enclosure rule); ``--method bdf2`` the BDF2 ladder with Richardson bars.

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

from slump.eigen.errors import InputError
from slump.series.app.cli import common
from slump.series.app.cli.direct_options import (
    add_solver_arguments,
    check_method_options,
    check_sf,
    run_ladder,
    run_spectral,
    spectral_dps,
)
from slump.series.app.files import atomic_directory, directory_lock
from slump.series.app.output.sidecar import SIDECAR_MAX
from slump.series.quantities import names, records

NAME = "reference"
HELP = "write reference time series and velocity profiles of the full problem"

#: relative difference below which --sf and the scene's S_f* count as the same number.
SF_AGREEMENT = 1e-12
#: most uniform sample times, and most profile times.
SAMPLES_MAX = 100_000
PROFILES_MAX = 100


def add_arguments(parser):
    add_solver_arguments(parser, sf_required=False)
    from slump.series.app.cli.scene import scene_file

    parser.add_argument("--scene", type=scene_file, metavar="NAME|FILE",
                        default=None, help="scene (a shipped one by name, or a TOML file) "
                                           "giving S_f* and the physical parameters: also "
                                           "write the data in physical units")
    parser.add_argument("--scene-variant", metavar="NAME", default=None,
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
    parser.add_argument("--format", choices=("csv", "netcdf", "both"), default="csv",
                        help="csv (default), netcdf (the same data as <stem>_series.nc and "
                             "<stem>_profiles.nc, CF conventions; needs the 'netcdf' extra) "
                             "or both")
    common.add_json(parser, "a summary")


def scene_of(args):
    """The :class:`SceneScales` of ``--scene`` (None without one) and the S_f* to solve for."""
    if args.scene is None:
        if args.scene_variant is not None:
            raise InputError("--scene-variant needs --scene")
        if args.sf is None:
            raise InputError("give --sf X or --scene FILE")
        return None, check_sf(args.sf)
    from slump.series.physical import scenes
    from slump.series.physical.reference_units import scene_scales

    ss = scene_scales(scenes.load(args.scene, args.scene_variant), args.scene_variant)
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
    found = set()
    for name, meta in _sidecars(directory).items():
        found.add(name)
        for block in (meta, meta.get("dimensional")):
            listed = block.get("files") if isinstance(block, dict) else None
            if isinstance(listed, dict):
                found |= {v for v in listed.values() if isinstance(v, str)}
    return found


def _reference(args, ss, sf, profile_times):
    """The :class:`~slump.series.direct.reference.Reference` of the chosen method (the
    spectral solver takes S_f* exactly: from --sf, or the scene's own number)."""
    if args.method == "bdf2":
        from slump.series.direct.reference import build_reference, default_times

        trajs, m = run_ladder(args, sf)
        return build_reference(sf, trajs, m, times=default_times(m, args.samples),
                               profile_times=profile_times)
    from slump.series.direct.spectral_reference import spectral_reference

    exact = args.sf if args.sf is not None else (ss.sf if ss is not None else sf)
    return run_spectral(args, sf, lambda lad, controls, progress: spectral_reference(
        exact, lad, controls, profile_times=profile_times, samples=args.samples,
        progress=progress))


def run(args):
    import numpy as np
    from slump.series.app.output.reference import write_reference
    from slump.series.app.output.reference_units import write_dimensional

    check_method_options(args)
    ss, sf = scene_of(args)
    formats = ("csv", "netcdf") if args.format == "both" else (args.format,)
    if "netcdf" in formats:
        _check_netcdf()
    out = _check_target(args.out)
    if args.at is not None and len(args.at) > PROFILES_MAX:
        raise InputError(f"--at: at most {PROFILES_MAX} profile times, got {len(args.at)}")
    profile_times = None if args.at is None else np.array([float(t) for t in args.at])
    with directory_lock(out):
        try:
            ref = _reference(args, ss, sf, profile_times)
            m = ref.milestones
            with atomic_directory(out) as tmp:
                extra_paths, extra = (), None
                if ss is not None:
                    extra_paths, block = write_dimensional(ref, ss, tmp)
                    extra = {"dimensional": block}
                paths = (*write_reference(ref, tmp, extra, formats), *extra_paths)
        except KeyboardInterrupt:
            raise common.Interrupted(f"reference: nothing written, {out} is as it was") \
                from None
    if args.json:
        sidecar = next(p for p in paths if p.suffix == ".json")
        meta = json.loads((out / sidecar.name).read_text(encoding="utf-8"))
        result = {"out": str(out), names.SF: repr(sf),
                  "scene": None if ss is None else str(args.scene),
                  "files": _files(meta),
                  "milestones": _milestones(m, spectral_dps(args) or 17)}
        common.emit(args, NAME, records.accuracy_block(backend="direct"), result)
    else:
        for path in paths:
            print(out / path.name)
    return 0


def _check_netcdf():
    """InputError (before any work) when xarray, which writes the netCDF files, is missing."""
    from slump.series.app.output.reference import netcdf_engine

    try:
        netcdf_engine()
    except ImportError:
        raise InputError("--format netcdf needs xarray (and netCDF4): pip install "
                         "'slump[netcdf]'") from None


def _files(meta):
    """[{name, rows, sha256}] of every file a sidecar records."""
    blocks = [meta] + ([meta["dimensional"]] if "dimensional" in meta else [])
    return [{"name": name, "rows": block["rows"][kind], "sha256": block["sha256"][kind]}
            for block in blocks for kind, name in block["files"].items()]


def _milestones(m, digits):
    """The milestones with their error bars as quantity records (doubles exactly)."""
    out = {}
    for name in (n for n in names.MILESTONES if n not in (names.PHI, names.PSI)):
        est = getattr(m, name)
        out[name] = None if est is None else records.quantity(est.value, est.error, digits)
    return out
