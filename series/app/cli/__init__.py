"""The ``slump`` console script: one sub-command per module.

Each command module defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and
``run(args) -> int``; only the module of the command being run is imported (``slump
--help`` imports them all).  The commands of this package are :data:`COMMANDS`; the
root ``slump.__main__`` adds the ones of higher layers (``bench``) and calls
:func:`main` with the full table.

Every argument is checked before anything is computed; the exit status is

* 0 — a result was printed or written;
* 1 — a numerical check failed (nothing unchecked is printed), or an output could not
  be written (e.g. the disk filled up; rows already written are kept);
* 2 — bad input: one line on stderr naming the argument and what is accepted;
* 130 — interrupted (Ctrl-C): one line saying what was kept.
"""

import importlib
import signal
import sys
import threading

from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.inputs import MAX_LENGTH
from slump.series.app.cli.common import Interrupted, Parser, UsageError, ascii_fallback
from slump.series.quantities.records import version

#: command name -> module, in the order ``slump --help`` lists them.
COMMANDS = {name: f"{__name__}.{name}" for name in (
    "roots", "solve", "critical", "table", "reference", "compare", "verify", "scene",
    "analyse", "schema")}


def build_parser(commands, chosen=None):
    """The top-level parser and {name: (module, sub-parser)} for ``chosen`` (or all)."""
    parser = Parser(prog="slump", description="slump: the continuum model of discrete granular "
                     "avalanches in slowly rotating drums (certified eigenmodes, bypass series, "
                     "arrest)",
                     epilog="exit status: 0 result, 1 failed check, 2 bad input, "
                            "130 interrupted; 'slump COMMAND --help' for a command's flags")
    parser.add_argument("--version", action="version", version=f"slump {version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=Parser)
    found = {}
    for name in [chosen] if chosen else list(commands):
        module = importlib.import_module(commands[name])
        p = sub.add_parser(module.NAME, help=module.HELP, description=module.HELP)
        if chosen:  # ``slump --help`` lists the commands: their flags are not needed
            module.add_arguments(p)
        found[module.NAME] = (module, p)
    return parser, found


def _terminated(signum, frame):
    raise KeyboardInterrupt


def main(argv=None, commands=None):
    """Run the command line ``argv`` (default ``sys.argv[1:]``); returns the exit status.

    ``commands`` maps command names to module paths (default :data:`COMMANDS`).  SIGTERM
    is handled as Ctrl-C (the same clean stop, exit status 130) while it runs.
    """
    in_main = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _terminated) if in_main else None
    try:
        return _main(argv, commands)
    finally:
        if in_main:
            signal.signal(signal.SIGTERM, previous)


def _main(argv, commands):
    commands = COMMANDS if commands is None else commands
    argv = sys.argv[1:] if argv is None else [str(a) for a in argv]
    ascii_fallback(sys.stdout, sys.stderr)
    # numbers of any length up to the accepted one (a 5000-digit S_c printed by
    # ``slump critical --dps 5000`` is read back): Python's int-from-string guard is set
    # to that length for this process
    if sys.get_int_max_str_digits() and sys.get_int_max_str_digits() < MAX_LENGTH:
        sys.set_int_max_str_digits(MAX_LENGTH)
    try:
        chosen = argv[0] if argv and argv[0] in commands else None
        parser, found = build_parser(commands, chosen)
        if not argv:
            parser.print_help()
            return 0
        if chosen is None and not argv[0].startswith("-"):
            raise UsageError(f"unknown command {argv[0]!r} (commands: {', '.join(commands)})")
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 0
        args.inputs = vars(args).get("inputs", {})
        return found[args.command][0].run(args)
    except (UsageError, InputError) as exc:
        print(f"slump: error: {_one_line(exc)}", file=sys.stderr)
        return 2
    except CheckFailed as exc:
        print(f"slump: check failed: {_one_line(exc)}", file=sys.stderr)
        return 1
    except OSError as exc:
        if isinstance(exc, BrokenPipeError):  # piped into a reader that closed early
            sys.stderr.close()
            return 0
        where = f" {exc.filename}" if exc.filename else ""
        print(f"slump: error: cannot write{where}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    except Interrupted as exc:
        print(f"slump: interrupted: {_one_line(exc)}", file=sys.stderr)
        return 130
    except KeyboardInterrupt:
        print("slump: interrupted", file=sys.stderr)
        return 130
    except SystemExit as exc:  # --help and --version
        return exc.code or 0


def _one_line(exc):
    return " ".join(str(exc).split()) or type(exc).__name__


if __name__ == "__main__":
    sys.exit(main())
