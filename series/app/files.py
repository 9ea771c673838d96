"""Files written whole or not at all, rows appended whole, outputs locked while written.

* :func:`atomic_text` — a text file written to a temporary sibling, flushed to disk
  and renamed over the target: a reader sees the old file or the complete new one;
* :func:`write_csv` / :func:`write_json` — the one CSV and JSON writer of the commands
  (CSV: ``\\n`` line ends, a header row; JSON: no NaN or ∞); both report the rows
  written and the SHA-256 of the bytes, which a sidecar records;
* :class:`Appender` — rows appended to an open file in one write per batch, flushed
  and synced, and cut back to the last whole row if a write fails (a full disk);
* :func:`output_lock` / :func:`locked` — an exclusive lock on an output (``filelock``: a
  hidden ``.NAME.lock`` sibling), refused at once (exit 2, "in use") when another
  process holds it;
* :func:`atomic_directory` — a directory built under a temporary name and renamed
  into place;
* :func:`mark` / :func:`marked_by` — the marker file by which an output directory is
  known as slump's (an ``--out`` is replaced or written into only if slump wrote it);
* :func:`sibling` — the temporary, old and lock files beside an output, named so that
  they fit the file system's name limit whatever the output's name.

Numbers are formatted by the callers (:mod:`slump.series.quantities.records` for the
commands, :mod:`slump.eigen.enclose` for table rows); this module moves text.
"""

import contextlib
import csv
import glob
import hashlib
import io
import json
import os
import shutil
from pathlib import Path

import filelock
from slump.eigen.errors import InputError


class _Hashing(io.TextIOBase):
    """A text sink that counts lines and hashes the UTF-8 bytes passed to ``target``."""

    def __init__(self, target):
        self.target, self.sha, self.lines = target, hashlib.sha256(), 0

    def write(self, text):
        self.sha.update(text.encode("utf-8"))
        self.lines += text.count("\n")
        return self.target.write(text)


#: longest file name where the file system does not say (POSIX pathconf, Windows).
NAME_MAX = 255
#: room a sibling's suffix needs (".tmp-" or ".old-" and a process id, ".partial.csv").
_SUFFIX_ROOM = 16


def name_max(directory):
    """The longest file name (bytes) the file system of ``directory`` allows."""
    try:
        return os.pathconf(directory, "PC_NAME_MAX")
    except (AttributeError, OSError, ValueError):
        return NAME_MAX


def sibling(path, suffix, hidden=True):
    """The file beside ``path`` named ``.NAME<suffix>`` (``NAME<suffix>`` unless
    ``hidden``); for a name too long to take a suffix, NAME is replaced by 16 hex digits
    of its SHA-256 (the same for every sibling of ``path``)."""
    path = Path(path)
    name = path.name
    if len(os.fsencode(name)) + 1 + _SUFFIX_ROOM > name_max(path.parent):
        name = hashlib.sha256(os.fsencode(name)).hexdigest()[:16]
    return path.with_name(("." if hidden else "") + name + suffix)


def _temporary(path):
    return sibling(path, f".tmp-{os.getpid()}")


#: the file that marks a directory as written by slump: JSON naming the command.
MARKER = ".slump-output"


def mark(directory, command):
    """Mark ``directory`` as an output of the slump command ``command``."""
    return write_json(Path(directory) / MARKER, {"format": "slump-output-directory",
                                                 "command": command})


def marked_by(directory):
    """The command whose output ``directory`` is by its marker, or None."""
    try:
        with open(Path(directory) / MARKER, "rb") as fh:
            meta = json.loads(fh.read(4096).decode("utf-8"))
    except (OSError, UnicodeDecodeError, ValueError):
        return None
    if isinstance(meta, dict) and meta.get("format") == "slump-output-directory":
        return meta.get("command")
    return None


@contextlib.contextmanager
def atomic_text(path):
    """Open a temporary sibling of ``path`` for text; on success it is synced and renamed
    onto ``path``, on any failure (or interrupt) removed."""
    path = Path(path)
    tmp = _temporary(path)
    try:
        with open(tmp, "w", encoding="utf-8", newline="") as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as exc:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        if isinstance(exc, OSError) and exc.filename is None:
            raise OSError(exc.errno, exc.strerror, str(path)) from exc
        raise


def csv_rows(fh, header, rows):
    """Write ``header`` and ``rows`` (iterables of strings) as CSV into the text file
    ``fh``; returns (data rows written, SHA-256 hex digest of the bytes)."""
    sink = _Hashing(fh)
    writer = csv.writer(sink, lineterminator="\n")
    writer.writerow(header)
    for row in rows:
        writer.writerow(row)
    return sink.lines - 1, sink.sha.hexdigest()


def write_csv(path, header, rows):
    """Write a CSV file atomically; returns (data rows, SHA-256)."""
    with atomic_text(path) as fh:
        return csv_rows(fh, header, rows)


def write_json(path, obj):
    """Write ``obj`` as indented JSON atomically (NaN and ∞ raise ValueError first)."""
    text = json.dumps(obj, indent=1, allow_nan=False) + "\n"
    with atomic_text(path) as fh:
        fh.write(text)
    return path


def file_digest(path, chunk=1 << 16):
    """(lines, SHA-256) of a file, read in chunks."""
    sha, lines = hashlib.sha256(), 0
    with open(path, "rb") as fh:
        while block := fh.read(chunk):
            sha.update(block)
            lines += block.count(b"\n")
    return lines, sha.hexdigest()


class Appender:
    """Appends batches of text lines to a file opened for appending.

    Each batch is written with as few ``os.write`` calls as the kernel needs, then
    synced; if a write fails (no space left, quota, I/O error) the file is cut back to
    its length before the batch, so it never ends in a torn row, and the OSError is
    re-raised.
    """

    def __init__(self, fd):
        self.fd = fd

    def append(self, text):
        data = text.encode("utf-8")
        start = os.lseek(self.fd, 0, os.SEEK_END)
        try:
            view = memoryview(data)
            while view:
                written = os.write(self.fd, view)
                view = view[written:]
            os.fsync(self.fd)
        except OSError:
            with contextlib.suppress(OSError):
                os.ftruncate(self.fd, start)
            raise


def lock_path(target):
    """The lock file guarding the output ``target`` (a file or a directory): a hidden
    sibling ``.NAME.lock``."""
    return sibling(target, ".lock")


#: attempts to take a lock whose file another process removed meanwhile.
_LOCK_ATTEMPTS = 10


@contextlib.contextmanager
def output_lock(target, what="--out"):
    """Hold the lock of the output ``target`` for the whole block: a second process (or
    thread) writing ``target`` meanwhile gets InputError ("in use") at once.  The lock
    is a ``filelock.FileLock`` on :func:`lock_path` (``flock`` on POSIX, ``msvcrt``
    locking on Windows); its file is removed at the end, while still held, and a lock
    taken on a file that was removed meanwhile is given up and taken again."""
    guard = lock_path(target)
    for _ in range(_LOCK_ATTEMPTS):
        lock = filelock.FileLock(str(guard), timeout=0)
        try:
            lock.acquire()
        except filelock.Timeout:
            raise InputError(f"{what} {target}: in use by another slump process (wait for it "
                             f"to finish or choose another {what})") from None
        if guard.exists():
            break
        lock.release()  # the holder before us removed the file we locked
    else:
        raise InputError(f"{what} {target}: its lock file {guard.name} keeps disappearing; "
                         f"choose another {what}")
    try:
        yield
    finally:
        try:
            with contextlib.suppress(FileNotFoundError):
                guard.unlink()
        finally:
            lock.release()


#: the lock of an output directory (the same lock as a file's).
directory_lock = output_lock


@contextlib.contextmanager
def locked(path, what="--out"):
    """Hold :func:`output_lock` of the regular file ``path`` and open it (created if
    missing) for reading and appending; yields its descriptor, closed at the end."""
    with output_lock(path, what):
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o644)
        try:
            yield fd
        finally:
            os.close(fd)


def _stale(path):
    """Whether a temporary sibling ``.NAME.tmp-PID`` / ``.NAME.old-PID`` belongs to a
    process that is gone (left by a killed run)."""
    try:
        pid = int(path.name.rsplit("-", 1)[1])
    except (IndexError, ValueError):
        return False
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except PermissionError:
        return False
    return False


@contextlib.contextmanager
def atomic_directory(target):
    """Build a directory under a temporary sibling name and rename it onto ``target``.

    Yields the temporary directory.  An existing ``target`` (checked by the caller: empty,
    or written by this function before) is renamed aside first and removed after the new
    one is in place.  On failure or interrupt the temporary directory is removed and
    ``target`` is left as it was; temporary siblings left by killed runs are removed.
    Hold :func:`directory_lock` around it when other processes may write ``target``.
    """
    target = Path(target)
    for prefix in (sibling(target, ".tmp-"), sibling(target, ".old-")):
        for left in target.parent.glob(glob.escape(prefix.name) + "*"):
            if _stale(left):
                shutil.rmtree(left, ignore_errors=True)
    tmp = _temporary(target)
    tmp.mkdir()
    try:
        yield tmp
        old = None
        if target.exists():
            old = sibling(target, f".old-{os.getpid()}")
            os.replace(target, old)
        os.replace(tmp, target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
