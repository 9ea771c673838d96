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
  bytes; an ``--out`` FILE or DIR must have an existing writable parent, a name the
  file system allows, be of the right kind if it exists and written by slump (a file
  slump recognises as its own, a directory with slump's marker or empty), and not be
  written by another slump process meanwhile; a symbolic link is followed.
"""

import argparse
import codecs
import contextlib
import math
import os
import re
import stat
import sys
import threading
from fractions import Fraction
from pathlib import Path

from slump.eigen.accuracy import DEFAULT_DPS, DPS_MAX, DPS_MIN, RTOL_MAX, Accuracy
from slump.eigen.errors import InputError
from slump.eigen.inputs import parse_decimal
from slump.eigen.validate import N_MAX, SF_MAX, check_excess
from slump.series.app import files
from slump.series.model.text_table import table_text
from slump.series.quantities import records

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
        try:
            check_excess(value)
        except InputError as exc:
            _refuse(str(exc))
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
    """A type reading a number in the interval [lo, hi] (ends open on request) as a float.

    The interval is checked on the exact decimal given (``0.0100000000000000001`` is
    above 1e-2 although its double is not), with the ends taken as the decimals they are
    written as (``repr``); then its double must still lie inside (a value that underflows
    to 0 does not lie in (0, 1])."""
    read_decimal = decimal(meaning)
    lo_text = "-inf" if lo is None else f"{lo:g}"
    hi_text = "inf" if hi is None else f"{hi:g}"
    interval = f"{'(' if lo_open or lo is None else '['}{lo_text}, {hi_text}" \
               f"{')' if hi_open or hi is None else ']'}"

    def inside(value, compare):
        ok = True
        if lo is not None:
            ok = compare(value, lo) > 0 if lo_open else compare(value, lo) >= 0
        if ok and hi is not None:
            ok = compare(value, hi) < 0 if hi_open else compare(value, hi) <= 0
        return ok

    def read(text):
        value = read_decimal(text)
        if not inside(value, lambda v, end: v.compare(Fraction(repr(end)))):
            _refuse(f"{meaning} must be a finite number in {interval}, got {_short(text)}")
        try:
            x = float(value)
        except OverflowError:
            x = math.inf
        if not (math.isfinite(x) and inside(x, lambda v, end: (v > end) - (v < end))):
            _refuse(f"{meaning} must be a finite number in {interval} in double precision, "
                    f"got {_short(text)} (its double is {x!r})")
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
                        help=f"print {what} as one JSON object (its JSON Schema: slump "
                             "schema)")


def add_quiet(parser):
    parser.add_argument("--quiet", action="store_true",
                        help="no progress bar (shown on stderr only when it is a terminal)")


def add_certify(parser, proves):
    """The options closing a command of one certifiable result (roots, critical, solve):
    ``--certify`` (its help saying what it ``proves`` and with what), ``--json``, ``--quiet``."""
    parser.add_argument("--certify", action="store_true", help=proves)
    add_json(parser)
    add_quiet(parser)


def add_out_dir(parser, command, holds, what="the result", required=False):
    """The options of a command writing a directory of files: ``--out DIR`` (the output
    directory of ``command``, holding ``holds``; see :func:`check_out_dir`), ``--json``
    (printing ``what``) and ``--quiet``."""
    parser.add_argument("--out", required=required, metavar="DIR",
                        help=f"output DIRECTORY for {holds} (created; an existing one must "
                             f"be empty or written by slump {command})")
    add_json(parser, what)
    add_quiet(parser)


# --- files ------------------------------------------------------------------------------
def input_file(meaning, limit=FILE_MAX):
    """A type checking an input file: exists, regular, readable, UTF-8 text without NUL
    bytes, at most ``limit`` bytes — counted as they are read, since the size the system
    reports can be 0 (``/proc`` files)."""

    def read(text):
        path = Path(text)
        try:
            st = path.stat()
        except OSError as exc:
            _refuse(f"{meaning} {text!r}: cannot be read ({exc.strerror})")
        if stat.S_ISDIR(st.st_mode):
            _refuse(f"{meaning} {text!r} is a directory; give a file")
        if not stat.S_ISREG(st.st_mode):
            _refuse(f"{meaning} {text!r} is not a regular file")
        if st.st_size > limit:
            _refuse(f"{meaning} {text!r} has {st.st_size} bytes; at most {limit} are read")
        try:
            _check_text(path, limit)
        except OSError as exc:
            _refuse(f"{meaning} {text!r}: cannot be read ({exc.strerror})")
        except UnicodeDecodeError as exc:
            _refuse(f"{meaning} {text!r} is not UTF-8 text (byte {exc.start} is invalid)")
        except ValueError as exc:
            _refuse(f"{meaning} {text!r} {exc}")
        return path

    return _clean(read)


def _check_text(path, limit, chunk=1 << 16):
    """Read ``path`` in chunks: UnicodeDecodeError for bytes that are not UTF-8 (``start``
    counted from the file's start), ValueError for a NUL byte or more than ``limit``
    bytes."""
    decoder = codecs.getincrementaldecoder("utf-8")()
    done = 0
    with open(path, "rb") as fh:
        while block := fh.read(chunk):
            nul = block.find(b"\0")
            if nul >= 0:
                raise ValueError(f"is not UTF-8 text (byte {done + nul} is a NUL byte)")
            _decode(decoder, block, done - len(decoder.getstate()[0]))
            done += len(block)
            if done > limit:
                raise ValueError(f"has more than {limit} bytes (counted as read); at most "
                                 f"{limit} are read")
        _decode(decoder, b"", done - len(decoder.getstate()[0]), final=True)


def _decode(decoder, block, offset, final=False):
    """Feed ``block`` to ``decoder``; an error's position counted from the file's start
    (``offset``: where the decoder's pending bytes begin)."""
    try:
        decoder.decode(block, final=final)
    except UnicodeDecodeError as exc:
        raise UnicodeDecodeError(exc.encoding, exc.object, offset + exc.start,
                                 offset + exc.end, exc.reason) from None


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


def _resolved(path, flag):
    """``path`` itself, or the target of a symbolic link (which is written, the link
    kept); a dangling link, a name longer than the file system allows and a path too
    long are refused."""
    path = Path(path)
    try:
        _check_name(path, flag)
        if path.is_symlink():
            target = Path(os.path.realpath(path))
            if not target.exists():
                raise InputError(f"{flag} {_short(path, 60)!r} is a symbolic link to "
                                 f"{_short(target, 60)!r}, which does not exist")
            path = target
            _check_name(path, flag)
        path.exists()  # a path too long for the system raises here
    except OSError as exc:
        raise InputError(f"{flag} {_short(path, 60)!r}: {exc.strerror or exc}") from None
    return path


def _check_name(path, flag):
    limit = files.name_max(path.parent if path.parent.is_dir() else ".")
    size = len(os.fsencode(path.name))
    if size > limit:
        raise InputError(f"{flag}: the name {_short(path.name, 30)!r} has {size} bytes; the "
                         f"file system allows at most {limit}")


def _not_ours(flag, path, what, kind):
    return InputError(f"{flag} {_short(path, 60)!r} exists and is not {what}; choose another "
                      f"{kind} (slump replaces or adds to only what it wrote)")


def check_out_file(path, flag="--out", owned=None, what="a file slump wrote"):
    """``path`` may be written as a file: its directory exists and is writable, and if it
    exists it is a writable regular file for which ``owned(path)`` is true (slump wrote
    it).  A symbolic link is followed (its target is written).  Returns the Path."""
    path = _resolved(path, flag)
    if path.exists():
        if path.is_dir():
            raise InputError(f"{flag} {str(path)!r} is a directory; {flag} names a FILE here")
        if not path.is_file():
            raise InputError(f"{flag} {str(path)!r} is not a regular file (a device or pipe?); "
                             f"{flag} names a FILE here")
        if not os.access(path, os.W_OK):
            raise InputError(f"{flag} {str(path)!r} is not writable")
        if owned is not None and not owned(path):
            raise _not_ours(flag, path, what, "FILE")
    _parent_writable(path, flag)
    return path


def check_out_dir(path, command, flag="--out", owned=None):
    """``path`` may be written as the output directory of ``command``: if it exists it is
    a writable directory that is empty or was written by ``command`` (its marker, see
    :func:`slump.series.app.files.mark`, or ``owned(path)``), otherwise its parent is
    writable.  A symbolic link is followed.  Returns the Path."""
    path = _resolved(path, flag)
    if path.exists():
        if not path.is_dir():
            raise InputError(f"{flag} {str(path)!r} exists and is not a directory; {flag} "
                             "names a DIRECTORY here")
        if not _writable_directory(path):
            raise InputError(f"{flag} {str(path)!r} is not writable")
        if any(path.iterdir()) and files.marked_by(path) != command and not (
                owned is not None and owned(path)):
            raise _not_ours(flag, path, f"an output directory of slump {command} (it holds "
                            "files slump did not write there)", "DIRECTORY")
        return path
    _parent_writable(path, flag)
    return path


# --- the parser: values as typed, each flag once ---------------------------------------
#: a token starting with one "-" that is not a flag is a value (``--x -1e-9``, ``--sf -inf``):
#: argparse's own pattern takes only plain negative numbers (``-1``, ``-.5``) for values.
_VALUE = re.compile(r"-[^-]")


def _record(action, namespace, option_string, raw):
    """Keep ``raw`` (the text as typed, True for a bare flag) in ``namespace.inputs`` under
    the flag's name (a positional's: its dest); a flag given twice is refused."""
    inputs = namespace.__dict__.setdefault("inputs", {})
    # one spelling: --sf-from is recorded as sf_from, the name of the results
    key = option_string.lstrip("-").replace("-", "_") if option_string else action.dest
    if key in inputs:
        raise argparse.ArgumentError(action, "given twice; give each flag once")
    inputs[key] = raw


class _Store(argparse.Action):
    """Store one value, converted by ``type`` here so that the text as typed is kept too."""

    def __init__(self, option_strings, dest, type=None, **kwargs):
        super().__init__(option_strings, dest, **kwargs)
        self.convert = type

    def __call__(self, parser, namespace, values, option_string=None):
        several = isinstance(values, list)  # nargs="+": each converted, one text kept plain
        _record(self, namespace, option_string,
                values[0] if several and len(values) == 1 else values)
        if self.convert is not None:
            try:
                values = ([self.convert(v) for v in values] if several
                          else self.convert(values))
            except argparse.ArgumentTypeError as exc:
                raise argparse.ArgumentError(self, str(exc)) from None
        setattr(namespace, self.dest, values)


class _Flag(argparse.Action):
    """A flag without a value: True when given (once)."""

    def __init__(self, option_strings, dest, default=False, required=False, help=None):
        super().__init__(option_strings, dest, nargs=0, default=default, required=required,
                         help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        _record(self, namespace, option_string, True)
        setattr(namespace, self.dest, True)


class Parser(argparse.ArgumentParser):
    """The parser of ``slump`` and its commands: errors raise :class:`UsageError` instead
    of exiting; flags must be spelled out (no abbreviations); a flag given twice is
    refused (argparse would keep the last value); values may start with "-"; the
    arguments as typed end up in ``args.inputs`` ({flag or name: text}, True for a flag
    without a value), which the JSON envelope records."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)
        self.register("action", None, _Store)
        self.register("action", "store", _Store)
        self.register("action", "store_true", _Flag)
        self._negative_number_matcher = _VALUE

    def error(self, message):
        raise UsageError(message)


# --- progress --------------------------------------------------------------------------
class _Silent:
    def update(self, n=1):
        pass

    def describe(self, text):
        pass


class _Bar:
    """A tqdm bar on stderr; a thread redraws it twice a second so that a long single step
    shows its clock."""

    def __init__(self, total, desc, unit):
        import tqdm

        tqdm.tqdm.monitor_interval = 0  # no tqdm monitor thread either
        self.bar = tqdm.tqdm(total=total, desc=desc, unit=unit, file=sys.stderr, leave=False,
                             dynamic_ncols=True)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._tick, daemon=True)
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
        self._thread.join()
        self.bar.close()


@contextlib.contextmanager
def progress(args, total=None, desc="", unit="step"):
    """A progress bar on stderr if it is a terminal and ``--quiet`` was not given;
    otherwise an object whose methods do nothing.  Yields it (``update``, ``describe``)."""
    if getattr(args, "quiet", False) or not sys.stderr.isatty():
        yield _Silent()
        return
    bar = _Bar(total, desc, unit)
    try:
        yield bar
    finally:
        bar.close()


# --- output ----------------------------------------------------------------------------
#: ASCII spellings of the characters the text output uses, for a terminal or pipe whose
#: encoding lacks them (PYTHONIOENCODING=ascii, a C locale).
ASCII = {"±": "+/-", "λ": "lambda", "θ": "theta", "Θ": "Theta", "φ": "phi", "ψ": "psi",
         "τ": "tau", "σ": "sigma", "η": "eta", "γ": "gamma", "δ": "delta", "Δ": "Delta",
         "ε": "eps", "π": "pi", "χ": "chi", "Ω": "Omega", "ω": "omega", "μ": "u",
         "×": "x", "·": "*", "−": "-", "–": "-", "—": "--", "≤": "<=", "≥": ">=",
         "≈": "~", "∞": "inf", "…": "...", "′": "'", "²": "^2", "³": "^3", "°": "deg",
         "→": "->", "√": "sqrt", "∫": "int", "∂": "d", "Σ": "Sum"}
_ERRORS = "slump-ascii"


def _spell(exc):
    """The codecs error handler: the ASCII spelling of a character that cannot be
    encoded, or its escape (``\\uff13``: an input echoed in a message stays distinct)."""
    if not isinstance(exc, UnicodeEncodeError):
        raise exc
    text = exc.object[exc.start:exc.end]
    return "".join(ASCII.get(ch) or ch.encode("ascii", "backslashreplace").decode("ascii")
                   for ch in text), exc.end


codecs.register_error(_ERRORS, _spell)


def ascii_fallback(*streams):
    """Make the text streams whose encoding cannot write "±" spell it (and the other
    characters of :data:`ASCII`) in ASCII instead of raising UnicodeEncodeError."""
    for stream in streams:
        encoding = getattr(stream, "encoding", None) or "utf-8"
        try:
            "±λθ−".encode(encoding)
        except (UnicodeEncodeError, LookupError):
            reconfigure = getattr(stream, "reconfigure", None)
            if reconfigure is not None:
                reconfigure(errors=_ERRORS)


def emit(args, command, accuracy_block, result):
    """Print the JSON envelope of ``result`` (it validates against the shipped schema)."""
    print(records.dumps(records.envelope(command, args.inputs, accuracy_block, result)))


def print_result(args, command, block, record, result):
    """Print ``result``: with ``--json`` the envelope of ``record(result)`` under the
    accuracy ``block``, otherwise its Python repr (the lines Python prints, digit for
    digit).  Returns the exit status 0."""
    if args.json:
        emit(args, command, block, record(result))
    else:
        print(repr(result))
    return 0


def table(rows, header):
    """Print a plain aligned text table."""
    print(table_text(rows, header))
