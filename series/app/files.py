"""Files written whole or not at all, rows appended whole, outputs locked while written.

* :func:`atomic_text` — a text file written to a temporary sibling, flushed to disk
  and renamed over the target: a reader sees the old file or the complete new one;
* :func:`write_csv` / :func:`write_json` — the one CSV and JSON writer of the commands
  (CSV: ``\\n`` line ends, a header row; JSON: no NaN or ∞); both report the rows
  written and the SHA-256 of the bytes, which a sidecar records;
* :class:`Appender` — rows appended to an open file in one write per batch, flushed
  and synced, and cut back to the last whole row if a write fails (a full disk);
* :func:`locked` — an exclusive ``flock`` on an output, refused at once (exit 2,
  "in use") when another process holds it;
* :func:`atomic_directory` — a directory built under a temporary name and renamed
  into place.

Numbers are formatted by the callers (:mod:`slump.series.quantities.records` for the
commands, :mod:`slump.eigen.enclose` for table rows); this module moves text.  It sits
in ``eigen`` because the root tables (:mod:`slump.series.app.table`) are its lowest user.
"""

import contextlib
import csv
import errno
import fcntl
import hashlib
import io
import json
import os
import shutil
from pathlib import Path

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


@contextlib.contextmanager
def locked(path, what="--out"):
    """Hold an exclusive lock on ``path`` (a regular file, created if missing, opened
    read-write); yields its descriptor.  Another holder makes this raise InputError
    ("in use") at once.  The lock is released when the block ends."""
    path = Path(path)
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            os.close(fd)
            if exc.errno in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise InputError(f"{what} {path}: in use by another slump process "
                                 f"(wait for it to finish or choose another {what})") from None
            raise
        try:
            same = os.path.samestat(os.fstat(fd), os.stat(path))
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)  # the file was replaced while we waited for it: lock the new one
    try:
        yield fd
    finally:
        os.close(fd)


def lock_path(directory):
    """The lock file guarding the output directory ``directory`` (a hidden sibling)."""
    directory = Path(directory)
    return directory.with_name(f".{directory.name}.lock")


@contextlib.contextmanager
def directory_lock(target, what="--out"):
    """Hold the lock of the output directory ``target`` for the whole block (a second
    process writing ``target`` meanwhile gets InputError, "in use"); the lock file is
    removed at the end."""
    guard = lock_path(target)
    with locked(guard, what):
        try:
            yield
        finally:
            with contextlib.suppress(FileNotFoundError):
                guard.unlink()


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
