"""``python -m slump``: the ``slump`` console script.

The commands are those of :mod:`slump.series.app.cli` plus the ones of higher layers
(``bench`` from :mod:`slump.papers.bench.command`): series must not import papers, so
the full list is made here, at the top.

Signals are handled from the first instruction of :func:`main`, before anything heavy is
imported (the package face imports nothing until it is used): Ctrl-C or SIGTERM while
the commands load exits with status 130 and one line, as it does later.
"""

import signal
import sys
import threading


def commands():
    """{name: module path} of every command."""
    from slump.series.app.cli import COMMANDS as SERIES

    return {**SERIES, "bench": "slump.papers.bench.command"}


#: signals received while the commands were imported.
_received = []


def _stop(signum, frame):
    _received.append(signum)
    raise KeyboardInterrupt


def _handle(signum):
    """Handle ``signum`` by :func:`_stop` (unless it is ignored); returns the handler before."""
    previous = signal.getsignal(signum)
    if previous is not signal.SIG_IGN:
        signal.signal(signum, _stop)
    return previous


def main(argv=None):
    """Entry point of the ``slump`` console script; returns the exit status."""
    in_main = threading.current_thread() is threading.main_thread()
    previous = {s: _handle(s) for s in (signal.SIGINT, signal.SIGTERM)} if in_main else {}
    try:
        try:
            from slump.series.app.cli import main as cli_main

            if _received:  # a library's bare "except:" swallowed it while importing
                raise KeyboardInterrupt
        except KeyboardInterrupt:
            print("slump: interrupted", file=sys.stderr)
            return 130
        return cli_main(argv, commands())
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


if __name__ == "__main__":
    sys.exit(main())
