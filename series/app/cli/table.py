"""``slump table --sf-from A --sf-to B --points M --out FILE``: λ_n, C_n, C'_n on a grid of
S_f* by continuation through critical damping (resumable, parallel, on a dask cluster
with ``--scheduler``); see :mod:`slump.series.app.table` for the file and its guarantees."""

import re

from slump.series.app import scheduler
from slump.series.app.cli import common
from slump.series.app.files import atomic_text, sibling
from slump.series.app.table import (
    POINTS_MAX,
    TableFile,
    TableSpec,
    is_table_file,
    iter_rows,
    sweep,
)
from slump.series.quantities import names, records

NAME = "table"
HELP = "root table λ_n, C_n, C'_n on a grid of S_f* (continuation; resumable, parallel)"
#: the start of a JSON table (the envelope's first members, as records.envelope orders them).
_JSON_HEAD = re.compile(r'\{\s*"format": "slump-output",[^{]*"command": "table"')


def add_arguments(parser):
    for flag, which in (("--sf-from", "first"), ("--sf-to", "last")):
        parser.add_argument(flag, type=common.slope(above_one=True), required=True,
                            metavar="X", help=f"{which} S_f* of the grid (1 < S_f* <= "
                                              f"{common.SF_MAX:.0e})")
    parser.add_argument("--points", type=common.count("--points", 1, POINTS_MAX), required=True,
                        metavar="M", help=f"number of grid points, 1..{POINTS_MAX}")
    parser.add_argument("--n", type=common.count("--n (number of roots)", 1, common.ROOTS_MAX),
                        default=3, metavar="N",
                        help=f"roots per point, 1..{common.ROOTS_MAX} (default 3)")
    common.add_precision(parser, rtol_note=common.RTOL_DIGITS_ONLY)
    parser.add_argument("--certify", action="store_true",
                        help="prove every row (Krawczyk discs, balls of C_n, C'_n, a proven "
                             "root count at each S_f*): errors become proven radii, column "
                             "'proven' is 1; --dps only, N <= 200")
    parser.add_argument("--format", choices=("csv", "json"), default="csv",
                        help="format of the FILE (default csv); json is written at the end "
                             "from the resume file FILE.partial.csv")
    parser.add_argument("--out", required=True, metavar="FILE",
                        help="output FILE (csv: also the resume file; rerun the same command "
                             "to finish an interrupted table); an existing FILE must be one "
                             "slump wrote")
    parser.add_argument("--chunk-size", type=common.count("--chunk-size", 1, POINTS_MAX),
                        default=None, metavar="K",
                        help="grid points per continuation run (default: a few runs per "
                             "worker, at most 64 points each)")
    parser.add_argument("--workers", type=common.count("--workers", 1, 1024), default=None,
                        metavar="W", help="local worker processes (default: one per core)")
    parser.add_argument("--scheduler", default=None, metavar="tcp://HOST:PORT",
                        help="run the chunks on this dask.distributed scheduler instead of "
                             "local processes (needs the 'distributed' extra)")
    common.add_json(parser, "a summary")
    common.add_quiet(parser)


def json_row(row):
    """A table row (dict of strings) as the JSON record of the schema; a proven row's
    errors are proven radii (``"proven": true``; λ's is its Krawczyk disc's)."""
    proven = row[names.PROVEN] == "1"

    def part(name):
        re_name, im_name = names.parts_of(name)
        out = {"re": row[re_name], "im": row[im_name], "error": row[names.error_of(name)]}
        return {**out, "proven": True} if proven else out

    return {names.SF: row[names.SF], names.N: int(row[names.N]),
            **{q: part(q) for q in names.MODE}, names.PROVEN: proven,
            names.ITERATIONS: int(row[names.ITERATIONS])}


def _write_json(args, block, summary, out, work):
    """Stream the rows of the resume file ``work`` into the JSON FILE ``out``
    (atomically)."""
    env = records.envelope(NAME, args.inputs, block, {**summary, "rows": []})
    head, tail = records.dumps(env).rsplit('"rows": []', 1)
    with atomic_text(out) as fh:
        fh.write(head + '"rows": [')
        for k, row in enumerate(iter_rows(work)):
            fh.write(("," if k else "") + "\n  " + records.dumps(json_row(row), indent=None))
        fh.write("\n ]" + tail + "\n")


def is_table_json(path):
    """Whether ``path`` is a JSON table slump wrote (the envelope of ``slump table``)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(4096).decode("utf-8", errors="replace")
    except OSError:
        return False
    return _JSON_HEAD.match(head) is not None


def _outputs(args):
    """The checked FILE and the resume file (the FILE itself for csv)."""
    if args.format == "csv":
        out = common.check_out_file(args.out, owned=is_table_file, what="a slump table file")
        return out, out
    out = common.check_out_file(args.out, owned=is_table_json,
                                what="a JSON table slump wrote")
    work = common.check_out_file(sibling(out, ".partial.csv", hidden=False),
                                 "--out (resume file)", owned=is_table_file,
                                 what="a slump table file")
    return out, work


def run(args):
    from slump.eigen.certify import check_certify

    acc = common.accuracy(args)
    if args.certify:
        check_certify(args.rtol, args.n, flags=True)
    spec = TableSpec(args.sf_from.text, args.sf_to.text, args.points, args.n, acc.dps,
                     args.certify, rtol=acc.rtol)
    spec.grid()  # bad grids fail here, before any file is touched
    out, work = _outputs(args)
    if args.scheduler is not None:
        scheduler.check_address(args.scheduler)
    client = executor = None
    try:
        if args.scheduler is not None:
            try:
                client = scheduler.connect(args.scheduler)
            except KeyboardInterrupt:
                raise common.Interrupted("table: stopped while connecting to the scheduler; "
                                         "nothing was computed") from None
            executor = client.get_executor()
        with TableFile(spec, work) as table:
            resumed = len(table.done)
            try:
                with common.progress(args, total=args.points, desc="slump table",
                                     unit="point") as bar:
                    bar.update(resumed)
                    sweep(spec, table, executor=executor, workers=args.workers,
                          chunk_size=args.chunk_size, progress=bar,
                          digits=records.asked_digits(acc))
            except KeyboardInterrupt:
                raise common.Interrupted(
                    f"table: the points finished so far are in {work}; run the same command "
                    "again to compute the rest") from None
            summary = {"out": str(out), "format": args.format,
                       "grid": {names.SF_FROM: args.sf_from.text,
                                names.SF_TO: args.sf_to.text, names.POINTS: args.points},
                       names.N: args.n, "points_computed": args.points - resumed,
                       "points_resumed": resumed}
            # continuation runs in mpmath, whatever backend an rtol suggests
            block = records.accuracy_block(acc, certified=args.certify, backend="mpmath")
            if args.format == "json":
                _write_json(args, block, summary, out, work)
                work.unlink()
    finally:
        if client is not None:
            client.close()
    if args.json:
        common.emit(args, NAME, block, summary)
    else:
        print(f"wrote {out}: {args.points} points x {args.n} roots "
              f"({args.points - resumed} computed now, {resumed} from the file)")
    return 0
