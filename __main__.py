"""``python -m slump``: the ``slump`` console script."""

import sys


def main(argv=None):
    """Entry point of the ``slump`` console script; returns the exit status."""
    from slump.series.cli import main as cli_main

    return cli_main(argv)


if __name__ == "__main__":
    sys.exit(main())
