"""The JSON sidecar of a reference set, sealed and checked so that integrity fails closed.

:func:`seal` writes the sidecar as indented JSON whose last member is ``"checksum"``: the
SHA-256 of the file's own bytes with the checksum's 64 digits written as zeros.  Every
byte is covered — the milestones, the versions, ``format_version``, the data files' own
SHA-256, even the blanks and the spelling of a number that reads as the same double — so
that every change of the file is seen.  :func:`sidecar_check` verifies a data file of a
set against its sidecar:

* a file named as a file of a set (``sf<X>_series.csv``, ``_profiles.csv``,
  ``_dimensional.csv``, ``_profiles_dimensional.csv``) must have its sidecar
  ``sf<X>.json`` beside it, a slump reference sidecar that lists the file;
* a sidecar is read whole (at most :data:`SIDECAR_MAX` bytes), must end in a checksum
  that matches, and be one JSON object without repeated keys, of
  :data:`FORMAT_VERSION`, with every field present and of its type;
* the data file must have the row count and SHA-256 its sidecar records.

Anything else raises InputError (exit status 2) with one line; a file of another
solver, without a slump sidecar beside it, is "absent" (nothing to verify).  The
checksum detects accidents (a bit flipped, a file edited or cut, a sidecar from
another set), not a forger, who can recompute it.
"""

import hashlib
import json
import re
from pathlib import Path

from slump.eigen.errors import InputError
from slump.series.app.files import file_digest

#: the format of the sidecar (2: sealed by "checksum").
FORMAT_VERSION = 2
#: largest sidecar read (bytes); one is a few kB.
SIDECAR_MAX = 1 << 20
#: the data files of a set: ``sf<X>_<kind>.csv`` (and the netCDF ``sf<X>_<kind>.nc``).
_OURS = re.compile(r"(sf[0-9.e+-]+)_(series|profiles|dimensional|profiles_dimensional)"
                   r"\.(csv|nc)", re.ASCII)
#: every field of a sidecar, and of its "dimensional" block when it has one.
FIELDS = ("format", "format_version", "model", "parameters", "method", "precision",
          "error_bars", "versions", "milestones", "files", "rows", "sha256", "columns",
          "units", "checksum")
DIMENSIONAL_FIELDS = ("scene", "parameters", "scales", "conversions", "error_bars", "files",
                      "rows", "sha256", "columns")
_HEX = re.compile(r"[0-9a-f]{64}", re.ASCII)
#: the last member of a sealed sidecar.
_SEAL = re.compile(rb'\n "checksum": "([0-9a-f]{64})"\n\}\n\Z')


def _zeroed(raw, match):
    return raw[:match.start(1)] + b"0" * 64 + raw[match.end(1):]


def seal(meta):
    """The text of the sidecar ``meta`` (without a "checksum") sealed by its checksum."""
    body = {k: v for k, v in meta.items() if k != "checksum"}
    raw = (json.dumps({**body, "checksum": "0" * 64}, indent=1, allow_nan=False)
           + "\n").encode("ascii")
    match = _SEAL.search(raw)
    sha = hashlib.sha256(raw).hexdigest().encode("ascii")
    return (raw[:match.start(1)] + sha + raw[match.end(1):]).decode("ascii")


def _unsealed(raw):
    """None if the bytes ``raw`` end in the checksum of their own content, else why not."""
    match = _SEAL.search(raw)
    if match is None:
        return "it lacks the field 'checksum' (its last member, 64 hex digits)"
    if hashlib.sha256(_zeroed(raw, match)).hexdigest().encode("ascii") != match.group(1):
        return "its checksum does not match its content (the sidecar was changed after it " \
               "was written)"
    return None


def sidecar_of(path):
    """(the sidecar path of the data file ``path``, whether the name is that of a file of
    a set)."""
    path = Path(path)
    match = _OURS.fullmatch(path.name)
    if match:
        return path.with_name(f"{match.group(1)}.json"), True
    stem = path.name.rsplit("_", 1)[0] if "_" in path.name else path.stem
    return path.with_name(f"{stem}.json"), False


def _unique(pairs):
    out = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"the key {key[:30]!r} is repeated")
        out[key] = value
    return out


def _read_bytes(sidecar, what):
    """The bytes of ``sidecar``, at most :data:`SIDECAR_MAX` of them."""
    try:
        with open(sidecar, "rb") as fh:
            raw = fh.read(SIDECAR_MAX + 1)
    except OSError as exc:
        raise InputError(f"{what}: its sidecar {sidecar.name} is unreadable "
                         f"({exc.strerror})") from None
    if len(raw) > SIDECAR_MAX:
        raise InputError(f"{what}: its sidecar {sidecar.name} is longer than {SIDECAR_MAX} "
                         "bytes (a sidecar is a few kB)")
    return raw


def parse_sidecar(raw, sidecar, what):
    """The JSON of the bytes ``raw`` of the sidecar ``sidecar`` (InputError naming ``what``
    otherwise)."""
    try:
        return json.loads(raw.decode("utf-8"), object_pairs_hook=_unique)
    except UnicodeDecodeError as exc:
        raise InputError(f"{what}: its sidecar {sidecar.name} is unreadable (byte "
                         f"{exc.start} is not UTF-8)") from None
    except (ValueError, RecursionError) as exc:
        raise InputError(f"{what}: its sidecar {sidecar.name} is unreadable (not JSON: "
                         f"{' '.join(str(exc).split())[:80]})") from None


def _listing(block, where):
    """{kind: (file name, rows, sha256)} of a block, every field of its type."""
    files, rows, sha = block.get("files"), block.get("rows"), block.get("sha256")
    if not all(isinstance(x, dict) for x in (files, rows, sha)) or not (
            set(files) == set(rows) == set(sha)):
        raise ValueError(f"{where}files, rows and sha256 must be objects with the same keys")
    out = {}
    for kind, name in files.items():
        if not isinstance(name, str) or Path(name).name != name or not name:
            raise ValueError(f"{where}files.{kind} must be a plain file name")
        count, hexdigest = rows[kind], sha[kind]
        if isinstance(count, bool) or not isinstance(count, int) or count < 0:
            raise ValueError(f"{where}rows.{kind} must be a count")
        if not isinstance(hexdigest, str) or not _HEX.fullmatch(hexdigest):
            raise ValueError(f"{where}sha256.{kind} must be 64 hex digits")
        out[kind] = (name, count, hexdigest)
    return out


def listed_files(meta, raw):
    """{file name: (rows, sha256)} of every data file a sidecar lists (``meta`` read from
    the bytes ``raw``) if it is sealed and well formed; ValueError saying what is wrong
    otherwise."""
    if not isinstance(meta, dict) or meta.get("format") != "slump-reference":
        raise ValueError('it is not a slump reference sidecar (no "format": '
                         '"slump-reference")')
    unsealed = _unsealed(raw)
    if unsealed:
        raise ValueError(unsealed)
    missing = [k for k in FIELDS if k not in meta]
    if missing:
        raise ValueError(f"it lacks the field {missing[0]!r}")
    if meta["format_version"] != FORMAT_VERSION or isinstance(meta["format_version"], bool):
        raise ValueError(f"its format_version is {json.dumps(meta['format_version'])[:20]}, "
                         f"this slump reads {FORMAT_VERSION} (rewrite the set with slump "
                         "reference)")
    blocks = [("", meta)]
    if "dimensional" in meta:
        block = meta["dimensional"]
        if not isinstance(block, dict):
            raise ValueError("its dimensional block is not an object")
        missing = [k for k in DIMENSIONAL_FIELDS if k not in block]
        if missing:
            raise ValueError(f"its dimensional block lacks the field {missing[0]!r}")
        blocks.append(("dimensional.", block))
    out = {}
    for where, block in blocks:
        for name, count, hexdigest in _listing(block, where).values():
            if name in out:
                raise ValueError(f"it lists {name} twice")
            out[name] = (count, hexdigest)
    return out


def sidecar_check(path):
    """Check the data file ``path`` against the sidecar of its reference set: "verified",
    or "absent" for a file of another solver (no slump sidecar beside it, and not named
    as a file of a set).  InputError (one line) for a missing, unreadable, incomplete or
    changed sidecar, a file it does not list, or a file whose row count or SHA-256
    differs from the recorded ones."""
    path = Path(path)
    sidecar, ours = sidecar_of(path)
    if not sidecar.exists() and not sidecar.is_symlink():
        if ours:
            raise InputError(f"{path}: is named as a file of a slump reference set, but its "
                             f"sidecar {sidecar.name} is missing (rename the file to compare "
                             "it as a file of your own)")
        return "absent"
    raw = _read_bytes(sidecar, path)
    meta = parse_sidecar(raw, sidecar, path)
    if not ours and not (isinstance(meta, dict) and meta.get("format") == "slump-reference"):
        return "absent"  # a JSON file of another program
    try:
        listed = listed_files(meta, raw)
    except ValueError as exc:
        raise InputError(f"{path}: its sidecar {sidecar.name} is refused: {exc}") from None
    if path.name not in listed:
        if not ours:
            return "absent"
        raise InputError(f"{path}: its sidecar {sidecar.name} does not list this file")
    rows, want = listed[path.name]
    lines, got = file_digest(path)
    if path.suffix == ".nc":
        lines = rows + 1  # a binary file: its checksum covers its records
    if lines - 1 != rows or got != want:
        raise InputError(f"{path}: does not match its sidecar {sidecar.name} ({lines - 1} rows, "
                         f"recorded {rows}; checksum {'differs' if got != want else 'agrees'}): "
                         "the file was truncated or changed after it was written")
    return "verified"
