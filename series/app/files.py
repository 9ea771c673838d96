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
  into place.

Numbers are formatted by the callers (:mod:`slump.series.quantities.records` for the
commands, :mod:`slump.eigen.enclose` for table rows); this module moves text.
"""

import contextlib
import csv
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


def _temporary(path):
    return path.with_name(f".{path.name}.tmp-{os.getpid()}")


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
    target = Path(target)
    return target.with_name(f".{target.name}.lock")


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
                             "to finish or choose another --out)") from None
        if guard.exists():
            break
        lock.release()  # the holder before us removed the file we locked
    else:
        raise InputError(f"{what} {target}: its lock file {guard.name} keeps disappearing; "
                         "choose another --out")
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
    for prefix in (f".{target.name}.tmp-", f".{target.name}.old-"):
        for left in target.parent.glob(prefix + "*"):
            if _stale(left):
                shutil.rmtree(left, ignore_errors=True)
    tmp = _temporary(target)
    tmp.mkdir()
    try:
        yield tmp
        old = None
        if target.exists():
            old = target.with_name(f".{target.name}.old-{os.getpid()}")
            os.replace(target, old)
        os.replace(tmp, target)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
