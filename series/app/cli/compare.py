"""``slump compare FILE [FILE ...] --sf X``: another solver's time series against a reference of
the full problem (spectral by default, ``--method bdf2`` for the BDF2 ladder).

Every FILE (a CSV, or a netCDF file ``.nc`` as ``slump reference --format netcdf`` writes it)
is checked before anything is solved: a ``t`` column and any of S, h, q, gamma_b, u_s (each
optionally with ``<column>_error``; the earlier ``<column>_err`` is read too), every value a
finite plain number (CSV: UTF-8); a file written by ``slump reference`` must still match the
row count and SHA-256 of its sidecar.

One FILE: error norms per column; exit status 1 when any column differs beyond the reference
error + the file's own ``*_err`` + ``--rel-tol`` × the column's maximum.

Several FILEs, one per resolution of the same solver: the convergence study of
:mod:`series.direct.verification` (error norms, observed orders, Richardson extrapolation,
Roache's GCI, whether the data look asymptotic).  Each file's resolution — a representative
spacing (Δt, 1/N, ...; smaller is finer) — is its ``resolution`` column (one value on every
row) or the matching entry of ``--resolutions H1,H2,...`` (in the order of the files).
``--plot PNG`` draws error against resolution.  Exit status 0.
"""

import argparse
from pathlib import Path

from slump.eigen.errors import InputError
from slump.series.app.cli import common
from slump.series.app.cli.direct_options import (
    add_solver_arguments,
    check_method_options,
    check_sf,
    resolutions_from,
    run_spectral,
    solve_ladder,
    spectral_ladder_from,
)
from slump.series.quantities import names, records

NAME = "compare"
HELP = "compare another solver's time series (one file, or one per resolution) with the reference"
#: most files of one study.
FILES_MAX = 16


def series_file(text):
    """A series CSV checked by :func:`~slump.series.app.cli.common.input_file`, or a netCDF
    file (``.nc``: a regular file of at most FILE_MAX bytes, read by xarray)."""
    if not text.endswith(".nc"):
        return common.input_file("series FILE")(text)
    path = Path(text)
    if not path.is_file() or path.stat().st_size > common.FILE_MAX:
        raise argparse.ArgumentTypeError(f"series FILE {text!r}: not a regular file of at "
                                         f"most {common.FILE_MAX} bytes")
    return path


def add_arguments(parser):
    parser.add_argument("file", type=series_file, metavar="FILE", nargs="+",
                        help="series CSV (or netCDF .nc) with t and any of S, h, q, gamma_b, "
                             "u_s (and a resolution column when several files are given)")
    add_solver_arguments(parser)
    parser.add_argument("--rel-tol", type=common.real("--rel-tol", 0, 1), default=None,
                        metavar="R", help="one file: extra tolerance relative to each column's "
                                          "maximum, in [0, 1] (default 0)")
    parser.add_argument("--resolutions", type=common.times("--resolutions"), default=None,
                        metavar="H,H,...", help="several files: the resolution (spacing) of "
                                                "each file, in the order given")
    parser.add_argument("--plot", metavar="PNG", default=None,
                        help="several files: write the error-versus-resolution plot here")
    common.add_json(parser)


def _check(args):
    """Everything about the arguments and files, before anything is solved."""
    check_method_options(args)
    sf = check_sf(args.sf)
    if args.method == "bdf2":
        resolutions_from(args)
    else:
        spectral_ladder_from(args)
    several = len(args.file) > 1
    if len(args.file) > FILES_MAX:
        raise InputError(f"at most {FILES_MAX} files, got {len(args.file)}")
    if not several and (args.resolutions is not None or args.plot is not None):
        raise InputError("--resolutions and --plot need several files (one per resolution)")
    if several and args.rel_tol is not None:
        raise InputError("--rel-tol applies to one file; several files get a convergence study")
    if args.plot is not None:
        common.check_out_file(args.plot, "--plot")
    from slump.series.app.output.reference import read_series
    from slump.series.app.output.sidecar import sidecar_check

    sidecars = [sidecar_check(f) for f in args.file]
    tables = [read_series(f) for f in args.file]
    if several:
        _resolutions(args, tables)
    return sf, sidecars, tables


def _resolutions(args, tables):
    """Each file's resolution: --resolutions (exactly one per file) or its column."""
    from slump.series.direct import verification

    given = args.resolutions
    if given is not None and len(given) != len(tables):
        raise InputError(f"--resolutions gives {len(given)} values for {len(tables)} files")
    out = []
    for k, (path, table) in enumerate(zip(args.file, tables, strict=True)):
        h = float(given[k]) if given is not None else table.resolution
        if h is None:
            raise InputError(f"{path}: no resolution column; give --resolutions H1,H2,...")
        if not h > 0:
            raise InputError(f"{path}: resolution must be positive, got {h!r}")
        out.append(verification.RunFile(str(path), h, table))
    return verification.order_files(out)


def _reference(args, sf, times):
    """(SeriesEstimate at ``times``, milestones) of the chosen method."""
    from slump.series.direct import spectral_reference as spectral
    from slump.series.direct.reference import sample_levels
    from slump.series.direct.summary import milestones

    if args.method == "bdf2":
        trajs = solve_ladder(args, sf)
        return sample_levels(trajs, times), milestones(trajs)
    ref = run_spectral(args, sf, lambda lad, controls, progress: spectral.spectral_reference(
        args.sf, lad, controls, times=times, profile_times=[], progress=progress))
    return ref.series, ref.milestones


def run(args):
    import numpy as np
    from slump.series.direct import verification
    from slump.series.direct.verification_plot import plot_study

    sf, sidecars, tables = _check(args)
    if len(tables) == 1:
        return _one(args, sf, sidecars[0], tables[0])
    files = _resolutions(args, tables)
    times = np.array(sorted({float(t) for tb in tables for t in tb.t}))
    ref, m = _reference(args, sf, times)
    result = verification.study(files, ref, times, m, sf)
    if args.plot is not None:
        plot_study(result, args.plot)
    if args.json:
        common.emit(args, NAME, records.accuracy_block(backend="direct"),
                    _study_record(args, result, sidecars))
    else:
        _print_study(result)
    return 0


def _one(args, sf, sidecar, table):
    import numpy as np
    from slump.series.direct.compare import compare_table

    ref, _ = _reference(args, sf, np.asarray(table.t, float))
    report = compare_table(table, args.file[0], sf, ref, args.rel_tol or 0.0)
    if args.json:
        result = {"file": str(args.file[0]), names.SF: args.sf.text, "count": report.count,
                  "sidecar": sidecar, "flagged": report.flagged,
                  "columns": [{"name": c.name, "max_abs": records.number(c.max_abs),
                               "rms": records.number(c.rms), "worst": records.number(c.worst),
                               "flagged": c.flagged} for c in report.columns]}
        common.emit(args, NAME, records.accuracy_block(backend="direct"), result)
    else:
        print(f"{report.path}: {report.count} times, S_f={args.sf.text} (sidecar: {sidecar})")
        print(f"{'column':8s} {'max|diff|':>12s} {'rms':>12s} {'max/tol':>10s}")
        for c in report.columns:
            mark = "  FLAGGED" if c.flagged else ""
            print(f"{c.name:8s} {c.max_abs:12.4e} {c.rms:12.4e} {c.worst:10.3g}{mark}")
    return 1 if report.flagged else 0


def _num(x):
    return None if x is None else records.number(x)


def _study_record(args, result, sidecars):
    """The JSON result of a convergence study (measured numbers as decimal strings)."""
    from slump.series.direct import verification

    by_path = dict(zip(map(str, args.file), sidecars, strict=True))
    return {
        names.SF: args.sf.text, "asymptotic": result.asymptotic, "plot": args.plot,
        "files": [{"file": f.path, "resolution": _num(f.resolution),
                   "count": len(f.table.t), "sidecar": by_path[f.path]} for f in result.files],
        "variables": [{
            "name": v.name,
            "norms": [{k: _num(n[k]) for k in verification.NORMS} for n in v.norms],
            "at_milestones": [{k: {"t": _num(e["t"]), "error": _num(e["error"])}
                               for k, e in row.items()} for row in v.at_milestones],
            "orders": [{k: _num(o[k]) for k in verification.NORMS} for o in v.orders],
            "reference_bar": _num(v.reference_bar),
            "richardson_order": _num(v.richardson_order),
            "richardson_norms": None if v.richardson_norms is None else
            {k: _num(v.richardson_norms[k]) for k in verification.NORMS},
            "gci": _num(v.gci), "finest_error": _num(v.finest_error),
            "asymptotic": v.asymptotic, "reasons": list(v.reasons),
        } for v in result.variables],
    }


def _print_study(result):
    h = ", ".join(f"{f.resolution:g}" for f in result.files)
    print(f"{len(result.files)} files, resolutions {h} (coarsest first), S_f={result.sf:g}")
    for v in result.variables:
        orders = " ".join("-" if o["L2"] is None else f"{o['L2']:.3f}" for o in v.orders)
        linf = " ".join(f"{n['Linf']:.3e}" for n in v.norms)
        print(f"{v.name:8s} Linf {linf}  order(L2) {orders}")
        rich = "-" if v.richardson_order is None else f"{v.richardson_order:.3f}"
        ext = "-" if v.richardson_norms is None else f"{v.richardson_norms['Linf']:.3e}"
        gci = "-" if v.gci is None else f"{v.gci:.3e}"
        print(f"{'':8s} reference-free order {rich}, Richardson Linf error {ext}, GCI {gci} "
              f"(finest error {v.finest_error:.3e}, reference bar {v.reference_bar:.1e})")
        print(f"{'':8s} {'asymptotic' if v.asymptotic else 'NOT asymptotic: '}"
              f"{'; '.join(v.reasons)}")
