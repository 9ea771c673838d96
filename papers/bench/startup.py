"""Start-up study: ``slump solve``, ``slump --help`` and ``import slump`` from process start
to exit, against a bare interpreter.

Commands (each run :data:`REPEAT` times, quick: once; the smallest wall-clock time is kept):

* ``bare``:  ``python -c "import numpy, scipy.special, mpmath"``;
* ``solve``: ``python -m slump solve --sf 3 --rtol 1e-10`` (what the ``slump``
  script runs; the console-script wrapper adds nothing measurable);
* ``help``: ``python -m slump --help`` (goal :data:`HELP_GOAL` seconds);
* ``import``: ``python -c "import slump"`` (goal :data:`IMPORT_GOAL` seconds).

``startup.csv`` has one row per command (``ratio`` = seconds / bare seconds).
``imports.csv`` lists the costliest imports of the solve command (``python -X
importtime``, one run): the :data:`TOP` modules with at most two dotted components,
by cumulative microseconds, and whether the bare command imports them too (what
``slump solve`` pays beyond the bare start-up is the rows with ``in_bare`` False).
Runtime: about 10 s (quick: about 3 s).
"""

import subprocess
import sys
import time

from .common import write_csv

REPEAT = 5
GOAL = 3.0
BARE = ("-c", "import numpy, scipy.special, mpmath")
SOLVE = ("-m", "slump", "solve", "--sf", "3", "--rtol", "1e-10")
HELP = ("-m", "slump", "--help")
IMPORT = ("-c", "import slump")
#: wall-clock goals (seconds) of ``slump --help`` and ``import slump``.
HELP_GOAL, IMPORT_GOAL = 0.5, 0.6
TOP = 12

COLUMNS = ("command", "seconds", "runs", "ratio")
IMPORT_COLUMNS = ("module", "cumulative_us", "in_bare")


def _run(args):
    """Run ``python ARGS``; returns its stderr.  The child is reaped whatever happens (on
    Ctrl-C ``subprocess.run`` kills it but may return before it is waited for, leaving a
    zombie while the suite winds down)."""
    proc = subprocess.Popen([sys.executable, *args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)
    try:
        _, err = proc.communicate()
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    if proc.returncode:
        raise subprocess.CalledProcessError(proc.returncode, proc.args, stderr=err)
    return err


def _seconds(args, repeat):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        _run(args)
        times.append(time.perf_counter() - t0)
    return min(times)


def import_times(args):
    """{module: cumulative µs} from -X importtime, for modules of ≤ 2 dotted parts."""
    totals = {}
    for line in _run(["-X", "importtime", *args]).splitlines():
        if not line.startswith("import time:") or "|" not in line:
            continue
        _, cumulative, name = line.split("|")
        name = name.strip()
        if cumulative.strip().isdigit() and name.count(".") <= 1:
            totals[name] = int(cumulative)
    return totals


def rows(quick=False):
    repeat = 1 if quick else REPEAT
    bare = _seconds(BARE, repeat)
    out = [{"command": " ".join(("python",) + BARE), "seconds": bare, "runs": repeat,
            "ratio": 1.0}]
    for command, args in ((command_name(SOLVE), SOLVE), (command_name(HELP), HELP),
                          (command_name(IMPORT), IMPORT)):
        seconds = _seconds(args, repeat)
        out.append({"command": command, "seconds": seconds, "runs": repeat,
                    "ratio": seconds / bare})
    return out


def command_name(args):
    """How a row names the command ``args``: ``slump ...`` or ``python -c ...``."""
    if args[:2] == ("-m", "slump"):
        return "slump " + " ".join(args[2:])
    return " ".join(("python",) + args)


def seconds_of(table, args):
    """The seconds of the row of ``args`` (None when the row is absent)."""
    found = [r["seconds"] for r in table if r["command"] == command_name(args)]
    return float(found[0]) if found else None


def import_rows():
    bare, solve = import_times(BARE), import_times(SOLVE)
    ranked = sorted(solve.items(), key=lambda kv: -kv[1])[:TOP]
    return [{"module": name, "cumulative_us": us, "in_bare": name in bare}
            for name, us in ranked]


def write(out_dir, quick=False):
    table = rows(quick)
    write_csv(out_dir / "startup.csv", COLUMNS, table)
    write_csv(out_dir / "imports.csv", IMPORT_COLUMNS, import_rows())
    return table
