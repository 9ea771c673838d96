"""``slump bench [--quick] --out DIR [--json]``: the cost-of-accuracy report (CSV and plots),
see :mod:`slump.papers.bench`.  Listed by the root ``slump.__main__`` (series must not
import papers)."""

import math
import sys

from slump.eigen.errors import InputError
from slump.series.app.cli import common
from slump.series.app.files import mark
from slump.series.quantities import records

NAME = "bench"
HELP = "benchmark suite: error against cost, side-by-side comparisons, targets (CSV + PNG)"


def add_arguments(parser):
    common.add_out_dir(parser, NAME, "the CSV files and plots", "the targets", required=True)
    parser.add_argument("--quick", action="store_true",
                        help="small grids (well under a minute) instead of the full run "
                             "(about 15 min)")


def _measured(value):
    if value is None or not math.isfinite(float(value)):
        return None
    return records.number(value)


def _verdict(target):
    """met, MISSED, or "not measured" for a target the run did not measure (a --quick run,
    an optional package missing)."""
    if target.measured is None:
        return "not measured"
    return "met" if target.met else "MISSED"


def run(args):
    out = common.check_out_dir(args.out, NAME)
    from slump.papers.bench import suite  # heavy (matplotlib): only for this command

    out.mkdir(exist_ok=True)
    mark(out, NAME)
    try:
        with common.progress(args, total=len(suite.STUDIES), desc="slump bench",
                             unit="study") as bar:
            def log(message):
                bar.describe(message)
                bar.update()
                if not args.quiet and not args.json:
                    print(message, file=sys.stderr)

            found = suite.run(out, quick=args.quick, log=log)
    except KeyboardInterrupt:
        raise common.Interrupted(f"bench: stopped; the studies finished so far are in {out}") \
            from None
    except ImportError as exc:
        raise InputError(f"bench needs {exc.name}: pip install 'slump[bench]'") from None
    if args.json:
        targets = [{"target": t.target, "measured": _measured(t.measured), "goal": t.goal,
                    "met": t.met, "note": t.note} for t in found]
        common.emit(args, NAME, records.accuracy_block(), {"out": str(out), "targets": targets})
        return 0
    width = max(len(t.target) for t in found)
    for t in found:
        measured = "-" if t.measured is None else f"{t.measured:.3g}"
        print(f"{t.target.ljust(width)}  {measured:>9}  {t.goal:>7}  {_verdict(t)}  {t.note}")
    print(f"wrote {out}/targets.csv")
    return 0
