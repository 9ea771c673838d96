"""Signals from the first instruction of the ``slump`` entry point (root ``__main__.py``):
Ctrl-C (SIGINT) or SIGTERM while the commands are still being imported exits with status
130 and the one line "slump: interrupted" (no KeyboardInterrupt traceback, no silent death
by the signal), as it does once a command runs.

The child runs with ``-X importtime``, whose report lines on stderr show how far the
imports have come; the signal is sent once mpmath (imported only from inside ``main``)
has been imported, while the rest of the commands' imports are still under way.
"""

import signal
import subprocess
import sys
import threading

import pytest

EXIT_WITHIN = 60


def _interruptible():
    signal.signal(signal.SIGINT, signal.SIG_DFL)  # not ignored, whatever the test runner does


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_a_signal_while_importing_exits_130_with_one_line(signum):
    # a command that runs for seconds, so that the signal lands before it ends however fast
    # the imports after mpmath are: while importing, or in the run (the same exit either way)
    proc = subprocess.Popen([sys.executable, "-X", "importtime", "-m", "slump", "solve", "--sf",
                             "3", "--dps", "300"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, cwd="/", preexec_fn=_interruptible)
    lines, importing = [], threading.Event()

    def read():
        for line in proc.stderr:
            lines.append(line)
            if line.startswith("import time:") and line.split("|")[-1].strip() == "mpmath":
                importing.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    assert importing.wait(EXIT_WITHIN), "mpmath was never imported"
    proc.send_signal(signum)
    proc.wait(EXIT_WITHIN)
    reader.join(EXIT_WITHIN)
    said = [line for line in lines if not line.startswith("import time:")]
    assert proc.returncode == 130 and said == ["slump: interrupted\n"], (proc.returncode, said)
    assert proc.stdout.read() == ""
