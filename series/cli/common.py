"""What every command shares: strict argument types with documented limits, the
precision flags, checks of files and of ``--out``, progress bars and the JSON output.

Limits (each refused with exit status 2 and one line naming the argument):

* numbers are plain ASCII decimals or scientific notation of any length
  (:func:`slump.eigen.inputs.parse_decimal`); counts are plain ASCII digits;
* S_f* ≤ :data:`SF_MAX` = 1e4 (the float64 seeding of the root finder fails near
  1e5); commands that need a bypass stage also need S_f* > 1 (S_f* ≤ 1 is the regime
  "none": no avalanche);
* ``--dps`` in [5, 5000] (default :data:`slump.eigen.accuracy.DEFAULT_DPS`), ``--rtol``
  in [1e-300, 1e-2] (a float: smaller tolerances are asked for with ``--dps``);
* ``--n`` (roots) in [1, :data:`ROOTS_MAX`]; times t* finite, in [0, :data:`TIME_MAX`],
  at most :data:`TIMES_MAX` of them;
* input files exist, are regular, readable, UTF-8 text of at most :data:`FILE_MAX`
  bytes; an ``--out`` FILE or DIR must have an existing writable parent, be of the
  right kind if it exists, and not be written by another slump process meanwhile.
"""

import argparse
import contextlib
import math
import os
import re
import sys
import threading
from pathlib import Path

from slump.eigen.accuracy import DEFAULT_DPS, DPS_MAX, DPS_MIN, RTOL_MAX, Accuracy
from slump.eigen.errors import InputError
from slump.eigen.inputs import parse_decimal
from slump.eigen.validate import N_MAX

from ..output import records
from ..text_table import table_text

#: largest S_f* any command accepts (the float64 seeding of the root finder fails at 1e5).
SF_MAX = 10_000
#: largest number of roots (--n).
ROOTS_MAX = N_MAX
#: largest time t* and number of times accepted in a list of times (--at).
TIME_MAX = 10_000_000
TIMES_MAX = 10_000
#: largest input file read (bytes).
FILE_MAX = 1 << 30
#: smallest --rtol (it is a double; more digits are asked for with --dps).
RTOL_MIN = 1e-300
_DIGITS = re.compile(r"[0-9]+", re.ASCII)


class UsageError(Exception):
    """A command-line argument is malformed (exit status 2)."""


class Interrupted(Exception):
    """The run was interrupted; the message says what was kept (exit status 130)."""


# --- argument types --------------------------------------------------------------------
def _refuse(message):
    raise argparse.ArgumentTypeError(message)


def _clean(read):
    """An argument type whose unexpected ValueError still gives one short line."""

    def typed(text):
        try:
            return read(text)
        except (ValueError, OverflowError) as exc:
            if isinstance(exc, argparse.ArgumentTypeError):
                raise
            _refuse(f"cannot read {_short(text)!r} ({_short(exc, 80)})")

    typed.__name__ = getattr(read, "__name__", "value")
    return typed


def decimal(meaning):
    """A type reading a decimal string exactly (ExactReal); ``meaning`` names the value."""

    def read(text):
        try:
            return parse_decimal(text, meaning)
        except InputError as exc:
            _refuse(str(exc))

    return _clean(read)


def slope(above_one=False):
    """S_f* as an ExactReal: at most :data:`SF_MAX`, and > 1 with ``above_one``."""
    read_decimal = decimal("S_f*")

    def read(text):
        value = read_decimal(text)
        if value.compare(SF_MAX) > 0:
            _refuse(f"S_f* = {_short(text)} is above {SF_MAX:.0e}, the limit of the method "
                    "(the float64 seeding of the root finder fails near 1e5)")
        if above_one and value.compare(1) <= 0:
            _refuse(f"S_f* must exceed 1 here, got {_short(text)} (S_f* <= 1 is the regime "
                    "'none': no avalanche, no bypass stage)")
        return value

    return _clean(read)


def count(meaning, lo, hi):
    """A type reading an integer in [lo, hi] written as plain ASCII digits."""

    def read(text):
        if not _DIGITS.fullmatch(text) or len(text) > 12:
            _refuse(f"{meaning} must be an integer from {lo} to {hi} (plain digits), "
                    f"got {_short(text)!r}")
        value = int(text)
        if not lo <= value <= hi:
            _refuse(f"{meaning} must be an integer from {lo} to {hi}, got {value}")
        return value

    return _clean(read)


def real(meaning, lo=None, hi=None, *, lo_open=False, hi_open=False):
    """A type reading a finite float in the interval [lo, hi] (ends open on request)."""
    read_decimal = decimal(meaning)
    lo_text = "-inf" if lo is None else f"{lo:g}"
    hi_text = "inf" if hi is None else f"{hi:g}"
    interval = f"{'(' if lo_open or lo is None else '['}{lo_text}, {hi_text}" \
               f"{')' if hi_open or hi is None else ']'}"

    def read(text):
        value = read_decimal(text)
        try:
            x = float(value)
        except OverflowError:
            x = math.inf
        ok = math.isfinite(x)
        if ok and lo is not None:
            ok = x > lo if lo_open else x >= lo
        if ok and hi is not None:
            ok = x < hi if hi_open else x <= hi
        if not ok:
            _refuse(f"{meaning} must be a finite number in {interval}, got {_short(text)}")
        return x

    return _clean(read)


def times(meaning="times t*"):
    """A type reading ``"0.3,1,2"``: ExactReals, each finite in [0, TIME_MAX]."""
    read_decimal = decimal("a time t*")

    def read(text):
        items = text.split(",")
        if len(items) > TIMES_MAX:
            _refuse(f"at most {TIMES_MAX} {meaning} are accepted, got {len(items)}")
        out = []
        for item in items:
            if item == "":
                _refuse(f"{meaning} must be a comma-separated list of numbers such as "
                        f"0.3,1,2 (no blanks or empty items), got {_short(text)!r}")
            value = read_decimal(item)
            if value.sign < 0 or value.compare(TIME_MAX) > 0:
                _refuse(f"each of the {meaning} must lie in [0, {TIME_MAX}] (time from "
                        f"failure), got {_short(item)}")
            out.append(value)
        return out

    return _clean(read)


def _short(text, width=40):
    text = str(text)
    return text if len(text) <= width else text[:width - 3] + "..."


# --- shared flags ----------------------------------------------------------------------
def add_sf(parser, above_one=False, required=True, help_extra=""):
    limit = f"1 < S_f* <= {SF_MAX:.0e}" if above_one else f"S_f* <= {SF_MAX:.0e}"
    parser.add_argument("--sf", type=slope(above_one), required=required, metavar="X",
                        help=f"failure slope S_f* as a decimal string, read exactly ({limit})"
                             + help_extra)


#: what --rtol does where the backend is chosen for it, and where only digits follow from it.
RTOL_CHOOSES = "the cheapest backend that meets it is used"
RTOL_DIGITS_ONLY = "computed in mpmath at ceil(-log10 R) + 3 digits"


def add_precision(parser, rtol=True, rtol_note=RTOL_CHOOSES):
    """--dps (and --rtol, mutually exclusive): one default, DEFAULT_DPS digits."""
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--dps", type=count("--dps (significant digits)", DPS_MIN, DPS_MAX),
                       default=None, metavar="D",
                       help=f"significant digits, {DPS_MIN}..{DPS_MAX} (default {DEFAULT_DPS})")
    if rtol:
        group.add_argument("--rtol", type=real("--rtol (relative tolerance)", RTOL_MIN, RTOL_MAX),
                           default=None, metavar="R",
                           help=f"relative tolerance in [{RTOL_MIN:g}, {RTOL_MAX:g}] instead of "
                                f"--dps ({rtol_note})")


def accuracy(args):
    """The :class:`~slump.eigen.accuracy.Accuracy` of the precision flags."""
    return Accuracy.of(dps=args.dps, rtol=getattr(args, "rtol", None))


def add_json(parser, what="the result"):
    parser.add_argument("--json", action="store_true",
                        help=f"print {what} as one JSON object (schema: "
                             "slump/series/output/schema.json)")


def add_quiet(parser):
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar (shown on stderr only when it is a terminal)")


# --- files ------------------------------------------------------------------------------
def input_file(meaning):
    """A type checking an input file: exists, regular, readable, UTF-8, <= FILE_MAX bytes."""

    def read(text):
        path = Path(text)
        try:
            st = path.stat()
        except OSError as exc:
            _refuse(f"{meaning} {text!r}: cannot be read ({exc.strerror})")
        import stat

        if stat.S_ISDIR(st.st_mode):
            _refuse(f"{meaning} {text!r} is a directory; give a file")
        if not stat.S_ISREG(st.st_mode):
            _refuse(f"{meaning} {text!r} is not a regular file")
        if st.st_size > FILE_MAX:
            _refuse(f"{meaning} {text!r} has {st.st_size} bytes; at most {FILE_MAX} are read")
        try:
            with open(path, encoding="utf-8", newline="") as fh:
                while fh.read(1 << 16):
                    pass
        except OSError as exc:
            _refuse(f"{meaning} {text!r}: cannot be read ({exc.strerror})")
        except UnicodeDecodeError as exc:
            _refuse(f"{meaning} {text!r} is not UTF-8 text (byte {exc.start} is invalid)")
        return path

    return _clean(read)


def _writable_directory(directory):
    """Whether a file can be created in ``directory`` (tried: permissions alone mislead
    for root and for read-only file systems)."""
    probe = Path(directory) / f".slump-probe-{os.getpid()}-{threading.get_ident()}"
    try:
        fd = os.open(probe, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except OSError:
        return False
    os.close(fd)
    probe.unlink()
    return True


def _parent_writable(path, flag):
    parent = path.parent
    if not parent.is_dir():
        raise InputError(f"{flag} {str(path)!r}: the directory {str(parent)!r} does not exist")
    if not _writable_directory(parent):
        raise InputError(f"{flag} {str(path)!r}: the directory {str(parent)!r} is not "
                         "writable")


def check_out_file(path, flag="--out"):
    """``path`` may be written as a file: its directory exists and is writable, and if it
    exists it is a writable regular file.  Returns the Path."""
    path = Path(path)
    if path.exists() or path.is_symlink():
        if path.is_dir():
            raise InputError(f"{flag} {str(path)!r} is a directory; {flag} names a FILE here")
        if not path.is_file():
            raise InputError(f"{flag} {str(path)!r} is not a regular file (a device or pipe?); "
                             f"{flag} names a FILE here")
        if not os.access(path, os.W_OK):
            raise InputError(f"{flag} {str(path)!r} is not writable")
    _parent_writable(path, flag)
    return path


def check_out_dir(path, flag="--out"):
    """``path`` may be written as a directory: if it exists it is a writable directory,
    otherwise its parent is.  Returns the Path."""
    path = Path(path)
    if path.exists():
        if not path.is_dir():
            raise InputError(f"{flag} {str(path)!r} exists and is not a directory; {flag} "
                             "names a DIRECTORY here")
        if not _writable_directory(path):
            raise InputError(f"{flag} {str(path)!r} is not writable")
        return path
    _parent_writable(path, flag)
    return path


# --- duplicates and the inputs record --------------------------------------------------
def _option_actions(parser):
    return {s: a for a in parser.registered for s in a.option_strings}


def check_duplicates(parser, argv):
    """Refuse a flag given twice (argparse would silently keep the last value)."""
    seen = {}
    options = _option_actions(parser)
    for token in argv:
        if token == "--":
            break
        flag = token.split("=", 1)[0]
        if flag in options:
            dest = options[flag].dest
            if dest in seen:
                raise UsageError(f"argument {flag}: given twice ({seen[dest]} and {token}); "
                                 "give each flag once")
            seen[dest] = token


def attach_values(parser, argv):
    """``--flag -1e-9`` as ``--flag=-1e-9``: argparse takes a value that starts with "-"
    and is not a plain negative number for a flag, so negative values in scientific
    notation (and "-inf", refused later with its reason) would be lost."""
    options = _option_actions(parser)
    out, k = [], 0
    while k < len(argv):
        token = argv[k]
        action = options.get(token)
        if (action is not None and action.nargs is None and k + 1 < len(argv)
                and argv[k + 1].startswith("-") and argv[k + 1].split("=", 1)[0] not in options
                and argv[k + 1] != "--"):
            out.append(f"{token}={argv[k + 1]}")
            k += 2
            continue
        if token == "--":
            out += argv[k:]
            break
        out.append(token)
        k += 1
    return out


def inputs_of(parser, args, argv):
    """The arguments given on the command line, as typed: {flag or name: text}; flags
    without a value are true, and a flag with several values gives a list."""
    options = _option_actions(parser)
    given, positional, k = {}, [], 0
    while k < len(argv):
        token = argv[k]
        k += 1
        if token == "--":
            positional += argv[k:]
            break
        flag, eq, value = token.partition("=")
        action = options.get(flag)
        if action is None:
            positional.append(token)
            continue
        key = flag.lstrip("-")
        if action.nargs == 0:
            given[key] = True
        elif eq:
            given[key] = value
        elif action.nargs in ("+", "*"):
            values = []
            while k < len(argv) and not argv[k].startswith("--"):
                values.append(argv[k])
                k += 1
            given[key] = values
        elif k < len(argv):
            given[key] = argv[k]
            k += 1
    actions = [a for a in parser.registered if not a.option_strings]
    if len(actions) == 1 and actions[0].nargs in ("+", "*"):  # compare FILE [FILE ...]
        given[actions[0].dest] = positional[0] if len(positional) == 1 else positional
        return given
    given.update(zip((a.dest for a in actions), positional))
    return given


# --- progress --------------------------------------------------------------------------
class _Silent:
    def update(self, n=1):
        pass

    def describe(self, text):
        pass


class _Bar:
    """A tqdm bar on stderr; with ``refresh`` a thread redraws it twice a second so that a
    long single step shows its clock (not used where worker processes are forked: no
    thread may hold the stderr lock at a fork)."""

    def __init__(self, total, desc, unit, refresh):
        import tqdm

        tqdm.tqdm.monitor_interval = 0  # no tqdm monitor thread either
        self.bar = tqdm.tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, leave=False,
                             dynamic_ncols=True)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._tick, daemon=True) if refresh else None
        if self._thread is not None:
            self._thread.start()

    def _tick(self):
        while not self._stop.wait(0.5):
            self.bar.refresh()

    def update(self, n=1):
        self.bar.update(n)

    def describe(self, text):
        self.bar.set_postfix_str(text, refresh=False)

    def close(self):
        self._stop.set()
        if self._thread is not None:
            self._thread.join()
        self.bar.close()


@contextlib.contextmanager
def progress(args, total=None, desc="", unit="step", refresh=True):
    """A progress bar on stderr if it is a terminal and ``--quiet`` was not given;
    otherwise an object whose methods do nothing.  Yields it (``update``, ``describe``).
    ``refresh=False`` draws only on updates (no thread; for commands that fork workers)."""
    if getattr(args, "quiet", False) or not sys.stderr.isatty():
        yield _Silent()
        return
    bar = _Bar(total, desc, unit, refresh)
    try:
        yield bar
    finally:
        bar.close()


# --- output ----------------------------------------------------------------------------
def emit(args, command, accuracy_block, result):
    """Print the JSON envelope of ``result`` (it validates against the shipped schema)."""
    print(records.dumps(records.envelope(command, args.inputs, accuracy_block, result)))


def table(rows, header):
    """Print a plain aligned text table."""
    print(table_text(rows, header))


def shown_proven(record):
    """``v ± r`` of a certified record whose error is its proven radius (the radius is
    not repeated)."""
    if record is None:
        return "-"
    return records.shown({k: v for k, v in record.items() if k != "radius"})


#: the line the text output of a certified result ends with.
PROVEN_NOTE = "certified: every ± is a proven radius (Arb ball arithmetic)"
