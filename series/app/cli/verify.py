"""``slump verify --sf X [--dps D] [--json]``: the direct solver against the semi-analytic
solution, milestone by milestone (t_e, q_e, h_e, t_d, S_d, q_d, t_a, S_a).

The direct values carry their Richardson error estimates; the semi-analytic ones their own
errors at ``--dps`` digits (field names: :data:`slump.series.quantities.names.AGREEMENT`).
``within_error`` is expected for the entrainment and bypass
milestones; for t_a, S_a the difference is the error of the closure (3.31).
"""

from slump.series.app import api
from slump.series.app.cli import common
from slump.series.app.cli.direct_options import add_solver_arguments, run_ladder
from slump.series.quantities import names, records

NAME = "verify"
HELP = "solve the full moving-boundary problem directly and compare with the semi-analytic one"
METHOD = "direct: eta=y/h, grid uniform in eta^(3/4), BDF2 in stretched time, active-set base"
#: significant digits printed for the direct (double precision) values.
DIRECT_DIGITS = 17


def add_arguments(parser):
    add_solver_arguments(parser)
    common.add_precision(parser, rtol=False)
    common.add_json(parser)


def run(args):
    from slump.series.direct.compare import against_semianalytic

    acc = common.accuracy(args)
    trajs, m = run_ladder(args)
    with common.progress(args, total=1, desc="slump verify (semi-analytic)") as bar:
        av = api.avalanche(args.sf, dps=acc.dps)
        agreement = against_semianalytic(m, av)
        bar.update()
    rows = []
    for a in agreement:
        rows.append({names.NAME: a.name,
                     names.DIRECT: records.quantity(a.direct, a.direct_error, DIRECT_DIGITS),
                     names.SEMI_ANALYTIC: records.estimate(getattr(av, a.name)),
                     names.DIFFERENCE: records.number(a.difference),
                     names.WITHIN_ERROR: a.within_error})
    if args.json:
        result = {names.SF: args.sf.text, names.REGIME: av.regime, "method": METHOD,
                  "resolutions": [{"grid": r.n, "dsigma": records.number(r.dsigma)}
                                  for r in m.resolutions],
                  "milestones": rows}
        common.emit(args, NAME, {**records.accuracy_block(acc), "backend": "direct+mpmath"},
                    result)
        return 0
    for r in rows:
        print(f"{r[names.NAME]:3s} direct {records.shown(r[names.DIRECT])}  semi-analytic "
              f"{records.shown(r[names.SEMI_ANALYTIC])}  difference "
              f"{float(r[names.DIFFERENCE]):+.2e}  "
              f"{'within error' if r[names.WITHIN_ERROR] else 'DIFFERS'}")
    return 0
