"""``slump analyse FILE [--window N] [--space tangent|angle] [--json] [--out DIR]``.

Processes an inclination history θ(t) (CSV with header ``t (s),theta (deg)``) as in
paper §5.1: events, arrest correlation (5.3) with neutral angle (5.4), erosion
correlation (5.5), master curve (5.1)-(5.2), θ_c = θ_n and S_f* = 1/Θ_e.
"""

import json
from pathlib import Path

from slump.series import history

NAME = "analyse"
HELP = "infer θ_c and S_f* from an inclination history θ(t) (paper §5.1)"


def add_arguments(parser):
    parser.add_argument("file", help="CSV with columns 't (s)' and 'theta (deg)'")
    parser.add_argument("--window", type=int, default=history.WINDOW,
                        help=f"smoothing window in samples (odd, default {history.WINDOW})")
    parser.add_argument("--space", choices=sorted(history.SPACES), default="tangent",
                        help="variable of the linear fits (default tangent; angle as printed)")
    parser.add_argument("--json", action="store_true", help="print the parameters as JSON")
    parser.add_argument("--out", metavar="DIR", help="write events and master-curve CSVs")


def run(args):
    t, theta = history.read_csv(args.file)
    result = history.analyse(t, theta, args.window, args.space)
    params = {k: q.as_dict() for k, q in result.parameters()}
    if args.out:
        out = Path(args.out)
        out.mkdir(parents=True, exist_ok=True)
        stem = Path(args.file).stem
        (out / f"{stem}_events.csv").write_text(history.events_table(result.events).csv())
        (out / f"{stem}_master.csv").write_text(result.master.csv())
    if args.json:
        print(json.dumps({"file": args.file, "events": len(result.events), "parameters": params}))
    else:
        print(f"{args.file}: {len(result.events)} avalanche events")
        for k, q in result.parameters():
            print(f"{k} = {q}")
    return 0
