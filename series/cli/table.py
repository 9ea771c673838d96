"""``slump table``: λ_n, C_n, C'_n on a grid of S_f* by continuation (resumable)."""

import json
import sys
from pathlib import Path

from slump.eigen.errors import InputError
from slump.eigen.table import TableSpec, build_table, write_csv

from .common import add_dps

NAME = "table"
HELP = "root table λ_n, C_n, C'_n on a grid of S_f* (continuation; resumable, parallel)"


def add_arguments(parser):
    parser.add_argument("--sf-from", required=True, help="first S_f* of the grid")
    parser.add_argument("--sf-to", required=True, help="last S_f* of the grid")
    parser.add_argument("--points", type=int, required=True, help="number of grid points")
    parser.add_argument("--n", type=int, default=3, help="number of roots (default 3)")
    add_dps(parser, 20)
    parser.add_argument("--certify", action="store_true",
                        help="add the certified (Arb/Krawczyk) radius of every root")
    parser.add_argument("--format", choices=("csv", "json"), default="csv")
    parser.add_argument("--out", required=True, help="output file (CSV is also the "
                        "resume file; for JSON the partial CSV is OUT.partial.csv)")
    parser.add_argument("--chunk-size", type=int, default=None,
                        help="grid points per continuation chunk (default: points/cores)")
    parser.add_argument("--quiet", action="store_true", help="no progress line")


def run(args):
    if args.chunk_size is not None and args.chunk_size < 1:
        raise InputError(f"--chunk-size must be positive, got {args.chunk_size}")
    spec = TableSpec(args.sf_from, args.sf_to, args.points, args.n, args.dps, args.certify)
    out = Path(args.out)
    work = out if args.format == "csv" else out.with_name(out.name + ".partial.csv")
    rows, _ = build_table(spec, work, chunk_size=args.chunk_size,
                          progress=None if args.quiet else sys.stderr)
    if args.format == "csv":
        write_csv(out, rows)
    else:
        meta = {"sf_from": args.sf_from, "sf_to": args.sf_to, "points": args.points,
                "n": args.n, "dps": args.dps, "certify": args.certify}
        out.write_text(json.dumps({**meta, "rows": rows}, indent=1) + "\n", encoding="utf-8")
        work.unlink()
    return 0
