"""``slump analyse FILE [--window N] [--space angle|tangent] [--json] [--out DIR]``.

Processes an inclination history θ(t) (CSV with header ``t (s),theta (deg)``) as in
paper §5.1: events, arrest correlation (5.3) with neutral angle (5.4), erosion
correlation (5.5), master curve (5.1)-(5.2), θ_c = θ_n and S_f* = 1/Θ_e.  The fits are
linear in the angle as in the paper (``--space tangent`` fits tan θ instead).
"""

from pathlib import Path

from slump.series.app.cli import common
from slump.series.app.files import mark, write_csv
from slump.series.quantities import records

NAME = "analyse"
HELP = "infer θ_c and S_f* from an inclination history θ(t) (paper §5.1)"
#: digits printed for the fitted parameters (standard errors of float64 fits).
DIGITS = 10


def add_arguments(parser):
    from slump.series.physical import history  # NumPy, SciPy: not for ``slump --help``

    parser.add_argument("file", type=common.input_file("history FILE"), metavar="FILE",
                        help="CSV with columns 't (s)' and 'theta (deg)'")
    parser.add_argument("--window", type=common.count("--window", history.ORDER + 2, 1001),
                        default=history.WINDOW, metavar="N",
                        help=f"smoothing window in samples (odd, {history.ORDER + 2}..1001, "
                             f"default {history.WINDOW})")
    parser.add_argument("--space", choices=sorted(history.SPACES), default=history.DEFAULT_SPACE,
                        help="variable of the linear fits (default angle, as the paper's "
                             "(5.3), (5.5); tangent: tan θ)")
    common.add_out_dir(parser, NAME, "the events and master-curve CSVs", "the parameters")


def run(args):
    from slump.series.app.output.history import read_csv
    from slump.series.physical import history

    if args.window % 2 == 0:
        raise common.UsageError(f"argument --window: must be odd, got {args.window}")
    out = common.check_out_dir(args.out, NAME) if args.out else None
    t, theta = read_csv(args.file)
    if args.window > t.size:
        raise common.UsageError(f"argument --window: must not exceed the {t.size} samples "
                                f"of {args.file}, got {args.window}")
    with common.progress(args, total=1, desc="slump analyse") as bar:
        result = history.analyse(t, theta, args.window, args.space)
        bar.update()
    params = {k: records.estimate(q, DIGITS) for k, q in result.parameters()}
    record = {"file": str(args.file), "space": args.space, "events": len(result.events),
              "parameters": params}
    if out is not None:
        out.mkdir(exist_ok=True)
        mark(out, NAME)
        stem = Path(args.file).stem
        written = []
        for suffix, table in (("events", history.events_table(result.events)),
                              ("master", result.master)):
            path = out / f"{stem}_{suffix}.csv"
            write_csv(path, table.header(), table.rows())
            written.append(str(path))
        record["written"] = written
    if args.json:
        common.emit(args, NAME, records.accuracy_block(backend="least-squares"), record)
    else:
        print(f"{args.file}: {len(result.events)} avalanche events (fits linear in "
              f"{args.space})")
        for k, q in params.items():
            print(f"{k} = {records.shown(q)}")
    return 0
