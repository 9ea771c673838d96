"""``slump verify --sf X [--method spectral|bdf2] [--dps D] [--json]``: the full problem solved
directly against the semi-analytic solution, milestone by milestone (t_e, q_e, h_e, t_d, S_d,
q_d, t_a, S_a).

The direct values carry their error bars by convergence (spectral: the spread of the last
refinements of three runs, doubles or ``--dps`` digits; bdf2: Richardson over a ladder); the
semi-analytic ones their own errors at ``--dps`` digits (field names:
:data:`slump.series.quantities.names.AGREEMENT`).  ``within_error`` is expected for the
entrainment and bypass milestones; for t_a, S_a the difference is the error of the closure
(3.31).
"""

from slump.series.app import api
from slump.series.app.cli import common
from slump.series.app.cli.direct_options import (
    add_solver_arguments,
    check_method_options,
    check_sf,
    run_ladder,
    spectral_dps,
    spectral_milestones_of,
)
from slump.series.quantities import names, records

NAME = "verify"
HELP = "solve the full moving-boundary problem directly and compare with the semi-analytic one"
METHODS = {
    "spectral": "spectral: eta=y/h, Chebyshev collocation in eta^(3/2), Radau IIA in "
                "stretched time from t_e*, basal rule as the algebraic constraint",
    "bdf2": "bdf2: eta=y/h, grid uniform in eta^(3/4), BDF2 in stretched time from rest, "
            "active-set base",
}
#: significant digits printed for direct values computed in doubles.
DIRECT_DIGITS = 17


def add_arguments(parser):
    add_solver_arguments(parser, dps=False)
    common.add_precision(parser, rtol=False)
    common.add_json(parser)


def _direct(args):
    """(milestones, resolution records) of the chosen method."""
    check_method_options(args)
    check_sf(args.sf)
    if args.method == "spectral":
        _, m = spectral_milestones_of(args, args.sf)
        res = [{"nodes": r.nodes, "tol": records.number(r.tol), "stages": r.stages}
               for r in m.resolutions]
    else:
        _, m = run_ladder(args)
        res = [{"grid": r.n, "dsigma": records.number(r.dsigma)} for r in m.resolutions]
    return m, res


def run(args):
    from slump.series.direct.compare import against_semianalytic

    acc = common.accuracy(args)
    m, resolutions = _direct(args)
    with common.progress(args, total=1, desc="slump verify (semi-analytic)") as bar:
        av = api.avalanche(args.sf, dps=acc.dps)
        agreement = against_semianalytic(m, av)
        bar.update()
    direct_digits = spectral_dps(args) or DIRECT_DIGITS
    rows = []
    for a in agreement:
        rows.append({names.NAME: a.name,
                     names.DIRECT: records.quantity(a.direct, a.direct_error, direct_digits),
                     names.SEMI_ANALYTIC: records.estimate(getattr(av, a.name)),
                     names.DIFFERENCE: records.number(a.difference),
                     names.WITHIN_ERROR: a.within_error})
    if args.json:
        result = {names.SF: args.sf.text, names.REGIME: av.regime,
                  "method": METHODS[args.method], "resolutions": resolutions, "milestones": rows}
        common.emit(args, NAME, {**records.accuracy_block(acc), "backend": "direct+mpmath"},
                    result)
        return 0
    for r in rows:
        print(f"{r[names.NAME]:3s} direct {records.shown(r[names.DIRECT])}  semi-analytic "
              f"{records.shown(r[names.SEMI_ANALYTIC])}  difference "
              f"{float(r[names.DIFFERENCE]):+.2e}  "
              f"{'within error' if r[names.WITHIN_ERROR] else 'DIFFERS'}")
    return 0
