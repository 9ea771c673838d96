"""``python -m slump``: the ``slump`` console script.

The commands are those of :mod:`slump.series.app.cli` plus the ones of higher layers
(``bench`` from :mod:`slump.papers.bench.command`): series must not import papers, so
the full list is made here, at the top.
"""

import sys


def commands():
    """{name: module path} of every command."""
    from slump.series.app.cli import COMMANDS as SERIES

    return {**SERIES, "bench": "slump.papers.bench.command"}


def main(argv=None):
    """Entry point of the ``slump`` console script; returns the exit status."""
    from slump.series.app.cli import main as cli_main

    return cli_main(argv, commands())


if __name__ == "__main__":
    sys.exit(main())
