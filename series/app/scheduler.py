"""A dask.distributed scheduler named on the command line (``slump table --scheduler``).

:func:`check_address` reads ``tcp://HOST:PORT`` strictly (HOST a DNS name, an IPv4 address
or a bracketed IPv6 address; PORT 1..65535) before anything is computed.  :func:`connect`
first asks the address who it is (distributed's handshake and an ``identity`` call, with a
deadline of :data:`CONNECT_TIMEOUT` seconds) and makes the client only if a dask scheduler
answers: a closed port, a server that is not dask (one that sends junk, or never replies)
and a scheduler that does not answer in time each give InputError with one line.  The
attempt runs in a helper thread, so Ctrl-C stops it at once.
"""

import asyncio
import ipaddress
import re
import threading

from slump.eigen.errors import InputError

#: seconds allowed to reach a dask scheduler and make the client.
CONNECT_TIMEOUT = 10
_ADDRESS = re.compile(r"(?P<scheme>[a-z]+)://(?P<host>\[[0-9A-Fa-f:.]+\]|[^:/\[\]]+)"
                      r":(?P<port>[0-9]{1,5})", re.ASCII)
_LABEL = re.compile(r"[A-Za-z0-9](?:[A-Za-z0-9-]{0,61}[A-Za-z0-9])?", re.ASCII)


def _host_ok(host):
    if host.startswith("["):
        try:
            ipaddress.IPv6Address(host[1:-1])
        except ValueError:
            return False
        return True
    if re.fullmatch(r"[0-9.]+", host):
        try:
            ipaddress.IPv4Address(host)
        except ValueError:
            return False
        return True
    return len(host) <= 253 and all(_LABEL.fullmatch(label) for label in host.split("."))


def check_address(address, flag="--scheduler"):
    """``address`` if it is ``tcp://HOST:PORT``; InputError saying what is accepted."""
    match = _ADDRESS.fullmatch(address)
    if match is not None and match["scheme"] == "tls":
        raise InputError(f"{flag}: tls:// needs certificates, which slump table does not "
                         "take; use tcp://HOST:PORT, or slump.table(executor=...) with a "
                         "distributed.Client made with its security settings")
    if (match is None or match["scheme"] != "tcp" or not _host_ok(match["host"])
            or not 1 <= int(match["port"]) <= 65535):
        shown = address if len(address) <= 40 else address[:37] + "..."
        raise InputError(f"{flag} must look like tcp://HOST:PORT (HOST a name, an IPv4 "
                         f"address or [an IPv6 address], port 1..65535), got {shown!r}")
    return address


async def _identify(address):
    """The reply of ``address`` to distributed's handshake and an identity call."""
    from distributed.comm import connect as open_comm

    comm = await open_comm(address, timeout=CONNECT_TIMEOUT)
    try:
        await comm.write({"op": "identity", "reply": True})
        return await comm.read()
    finally:
        comm.abort()


def _text(exc):
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 120 else text[:117] + "..."


def _attempt(address, outcome):
    """In the helper thread: a client of ``address`` into ``outcome["client"]``, or the
    reason there is none into ``outcome["error"]``."""
    import distributed

    try:
        reply = asyncio.run(asyncio.wait_for(_identify(address), CONNECT_TIMEOUT))
    except (TimeoutError, asyncio.TimeoutError):
        outcome["error"] = f"no answer within {CONNECT_TIMEOUT} s"
        return
    except OSError as exc:
        outcome["error"] = _text(exc)
        return
    except Exception as exc:  # what a server that is not dask sends breaks the protocol
        outcome["error"] = f"it does not speak dask's protocol: {_text(exc)}"
        return
    if not isinstance(reply, dict) or reply.get("type") != "Scheduler":
        outcome["error"] = "it answered, but it is not a dask scheduler"
        return
    try:
        outcome["client"] = distributed.Client(address, timeout=CONNECT_TIMEOUT,
                                               set_as_default=False)
    except Exception as exc:
        outcome["error"] = _text(exc)


def connect(address):
    """A ``distributed.Client`` of the scheduler at ``address`` (checked); InputError when
    dask is missing or no scheduler answers within :data:`CONNECT_TIMEOUT` seconds
    (twice that for the handshake and the client together); KeyboardInterrupt at once
    on Ctrl-C."""
    check_address(address)
    try:
        import distributed  # noqa: F401
    except ImportError:
        raise InputError("--scheduler needs dask.distributed: pip install "
                         "'slump[distributed]'") from None
    outcome = {}
    helper = threading.Thread(target=_attempt, args=(address, outcome), daemon=True,
                              name="slump-connect")
    helper.start()
    helper.join(2 * CONNECT_TIMEOUT + 1)  # Ctrl-C interrupts the wait
    if "client" not in outcome:
        reason = outcome.get("error", f"no answer within {CONNECT_TIMEOUT} s")
        raise InputError(f"--scheduler {address}: cannot connect ({reason})")
    return outcome["client"]
