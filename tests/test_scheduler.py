"""``slump table --scheduler``: the address is read strictly before anything is computed,
and a connection that cannot be made ends with one line (exit 2) within its deadline — a
closed port, a server that sends junk, one that never answers — and Ctrl-C while
connecting stops at once (exit 130).  Expected behaviour: series/app/scheduler.py.
"""

import signal
import socket
import subprocess
import sys
import threading
import time

import pytest
from slump.eigen.errors import InputError
from slump.series.app import scheduler

pytest.importorskip("distributed")


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "tcp://localhost:1",
                                     "tcp://[::1]:65535", "tcp://node-7.cluster.example:8786"])
def test_good_addresses(address):
    assert scheduler.check_address(address) == address


@pytest.mark.parametrize("address, message", [
    ("tls://127.0.0.1:1", "tls:// needs certificates"),
    ("tcp://:::::1", "must look like tcp://HOST:PORT"),
    ("tcp://[zz::1]:1", "must look like"), ("tcp://256.1.1.1:1", "must look like"),
    ("tcp://a..b:1", "must look like"), ("tcp://-a:1", "must look like"),
    ("tcp://host:0", "must look like"), ("tcp://host:65536", "must look like"),
    ("tcp://host", "must look like"), ("http://host:1", "must look like"),
    ("tcp://h st:1", "must look like"), ("tcp://" + "a" * 64 + ":1", "must look like"),
])
def test_bad_addresses(address, message):
    with pytest.raises(InputError, match=message):
        scheduler.check_address(address)


def _server(mode):
    """A local TCP server that is not dask: it sends junk, or says nothing; its port."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(4)

    def serve():
        while True:
            conn, _ = sock.accept()
            if mode == "junk":
                conn.sendall(b"\xff" * 64)
            threading.Timer(30, conn.close).start()

    threading.Thread(target=serve, daemon=True).start()
    return sock.getsockname()[1]


@pytest.mark.parametrize("mode, message", [("junk", "does not speak dask's protocol"),
                                           ("silent", "no answer within 1 s")])
def test_a_server_that_is_not_dask_gives_one_line(mode, message, monkeypatch):
    monkeypatch.setattr(scheduler, "CONNECT_TIMEOUT", 1)
    start = time.monotonic()
    with pytest.raises(InputError, match=message):
        scheduler.connect(f"tcp://127.0.0.1:{_server(mode)}")
    assert time.monotonic() - start < 10


def test_ctrl_c_while_connecting_stops_at_once(tmp_path):
    port = _server("silent")
    proc = subprocess.Popen(
        [sys.executable, "-m", "slump", "table", "--sf-from", "1.2", "--sf-to", "2", "--points",
         "2", "--out", str(tmp_path / "t.csv"), "--scheduler", f"tcp://127.0.0.1:{port}"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(4)  # imports done, the handshake waiting on the silent server
    sent = time.monotonic()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130 and time.monotonic() - sent < 5, err
    assert err == "slump: interrupted: table: stopped while connecting to the scheduler; " \
                  "nothing was computed\n"
    assert not (tmp_path / "t.csv").exists()
