"""``slump bench``: the cost-of-accuracy report (CSV and plots), see :mod:`papers.bench`."""

import sys

NAME = "bench"
HELP = "benchmark suite: error against cost, side-by-side comparisons, targets (CSV + PNG)"


def add_arguments(parser):
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--quick", action="store_true",
                        help="small grids (about 30 s) instead of the full run (about 15 min)")


def run(args):
    from slump.papers.bench import suite  # heavy (cxroots, matplotlib): only for this command

    found = suite.run(args.out, quick=args.quick, log=lambda m: print(m, file=sys.stderr))
    width = max(len(t.target) for t in found)
    for t in found:
        measured = "-" if t.measured is None else f"{t.measured:.3g}"
        print(f"{t.target.ljust(width)}  {measured:>9}  {t.goal:>7}  "
              f"{'met' if t.met else 'MISSED'}  {t.note}")
    print(f"wrote {args.out}/targets.csv")
    return 0
