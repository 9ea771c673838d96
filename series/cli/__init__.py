"""The ``slump`` console script: one sub-command per module of this package.

Each command module defines ``NAME``, ``HELP``, ``add_arguments(parser)`` and
``run(args) -> int``; the module is named after its command.  Only the module of the
command being run is imported (``slump --help`` imports them all), so start-up pays
for nothing else.  Bad input exits with status 2 and one line on stderr.
"""

import argparse
import importlib
import sys

from slump.eigen.errors import SlumpError

#: command modules, in the order ``slump --help`` lists them.
COMMANDS = ["roots", "solve", "critical", "table", "reference", "compare", "verify"]
COMMANDS += ["scene", "analyse", "bench"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(message)


class UsageError(Exception):
    """A command-line argument is malformed."""


def build_parser(argv=None):
    """The parser, with sub-parsers for the command named in ``argv`` (or for all)."""
    parser = _Parser(prog="slump", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    modules = {}
    chosen = [a for a in (argv or [])[:1] if a in COMMANDS]
    for name in chosen or COMMANDS:
        module = importlib.import_module(f"{__name__}.{name}")
        p = sub.add_parser(module.NAME, help=module.HELP, description=module.HELP)
        module.add_arguments(p)
        modules[module.NAME] = module
    return parser, modules


def main(argv=None):
    """Entry point of the ``slump`` script; returns the exit status."""
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        parser, modules = build_parser(argv)
        args = parser.parse_args(argv)
        return modules[args.command].run(args)
    except UsageError as exc:
        print(f"slump: error: {exc}", file=sys.stderr)
        return 2
    except SlumpError as exc:
        print(f"slump: error: {exc}", file=sys.stderr)
        return 2 if isinstance(exc, ValueError) else 1
    except BrokenPipeError:  # output piped into a reader that closed early (e.g. head)
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
