"""Integrity of a reference set fails closed (series/app/output/sidecar.py).

The set in ``tests/data/hostile/files/refset`` was written by ``slump reference --sf 2.2
--grid 16 --levels 3 --samples 11 --at 0.5``.  Every single-bit flip of its sidecar, every
field taken out of it, a malformed listing and every edit of a data file are refused with
InputError (exit status 2 from ``slump compare``); the intact set is "verified"; a file of
another solver without a slump sidecar is "absent".
"""

import json
import shutil
from pathlib import Path

import pytest
from slump.eigen.errors import InputError
from slump.series.app.output.sidecar import FIELDS, seal, sidecar_check

SET = Path(__file__).resolve().parent / "data" / "hostile" / "files" / "refset"


@pytest.fixture
def refset(tmp_path):
    out = tmp_path / "set"
    shutil.copytree(SET, out)
    return out


def _meta(refset):
    return json.loads((refset / "sf2.2.json").read_text(encoding="utf-8"))


def _write(refset, meta, sealed=True):
    text = seal(meta) if sealed else json.dumps(meta, indent=1) + "\n"
    (refset / "sf2.2.json").write_text(text, encoding="utf-8")


def test_the_intact_set_is_verified(refset):
    assert sidecar_check(refset / "sf2.2_series.csv") == "verified"
    assert sidecar_check(refset / "sf2.2_profiles.csv") == "verified"


def test_every_bit_flip_of_the_sidecar_is_refused(refset, monkeypatch):
    """Every single-bit flip of the sidecar (8 x 2674 of them: milestones, versions,
    format_version, the data files' checksums, the blanks between tokens, "e" for "E",
    a 17th digit that reads as the same double): each one refused.  The flipped bytes
    are handed to the check in memory (writing 21 000 files would take a minute)."""
    from slump.series.app.output import sidecar as module

    original = (refset / "sf2.2.json").read_bytes()
    now = [original]
    monkeypatch.setattr(module, "_read_bytes", lambda path, what: now[0])
    passed = []
    for k in range(len(original)):
        for bit in range(8):
            flipped = bytearray(original)
            flipped[k] ^= 1 << bit
            now[0] = bytes(flipped)
            try:
                sidecar_check(refset / "sf2.2_series.csv")
            except InputError:
                continue
            passed.append((k, bit))
    assert passed == [], f"{len(passed)} flips passed, first at byte {passed[0][0]}"


@pytest.mark.parametrize("field", FIELDS)
def test_a_sidecar_without_any_field_is_refused(refset, field):
    """Each field taken out (and the sidecar sealed again, so only the missing field is
    wrong; without the checksum field the seal itself is missing; without "format" the
    file is no slump sidecar, which a file named as one of a set must have)."""
    meta = {k: v for k, v in _meta(refset).items() if k != field}
    _write(refset, meta, sealed=field != "checksum")
    message = "not a slump reference" if field == "format" else f"lacks the field '{field}'"
    with pytest.raises(InputError, match=message):
        sidecar_check(refset / "sf2.2_series.csv")


@pytest.mark.parametrize("change, message", [
    (lambda m: {**m, "files": list(m["files"].values())}, "must be objects"),
    (lambda m: {**m, "files": {**m["files"], "series": "../sf2.2_series.csv"}},
     "plain file name"),
    (lambda m: {**m, "rows": {**m["rows"], "series": "11"}}, "must be a count"),
    (lambda m: {**m, "sha256": {**m["sha256"], "series": "0" * 63}}, "64 hex digits"),
    (lambda m: {**m, "files": {"series": "other.csv", "profiles": "sf2.2_profiles.csv"}},
     "does not list this file"),
    (lambda m: {**m, "format_version": 1}, "format_version is 1"),
    (lambda m: {**m, "format_version": True}, "format_version is true"),
    (lambda m: {k: v for k, v in m.items() if k != "format"}, "not a slump reference"),
])
def test_a_malformed_sidecar_is_refused(refset, change, message):
    """Sealed again after the change: the fields themselves are checked, not only the
    checksum."""
    _write(refset, change(_meta(refset)))
    with pytest.raises(InputError, match=message):
        sidecar_check(refset / "sf2.2_series.csv")


@pytest.mark.parametrize("text, message", [
    ("{}", "not a slump reference"), ("[]", "not a slump reference"), ("", "not JSON"),
    ('{"format": "slump-reference", "format": "slump-reference"}', "repeated"),
    ("\xff", "not UTF-8"),
])
def test_an_empty_or_unreadable_sidecar_is_refused(refset, text, message):
    (refset / "sf2.2.json").write_bytes(text.encode("latin-1"))
    with pytest.raises(InputError, match=message):
        sidecar_check(refset / "sf2.2_series.csv")


def test_a_missing_sidecar_is_refused_for_a_file_of_a_set(refset, tmp_path):
    """Named as a file of a set (sf2.2_series.csv) without its sidecar: refused; the same
    data under a name of one's own (no sidecar): "absent", as any other solver's file."""
    (refset / "sf2.2.json").unlink()
    with pytest.raises(InputError, match="sidecar sf2.2.json is missing"):
        sidecar_check(refset / "sf2.2_series.csv")
    mine = tmp_path / "mine.csv"
    shutil.copy(refset / "sf2.2_series.csv", mine)
    assert sidecar_check(mine) == "absent"


@pytest.mark.parametrize("edit", ["cut", "digit", "appended", "blank line"])
def test_an_edited_data_file_is_refused(refset, edit):
    series = refset / "sf2.2_series.csv"
    text = series.read_text(encoding="utf-8")
    changed = {"cut": text[:len(text) // 2], "digit": text.replace("0.", "1.", 1),
               "appended": text + text.splitlines(keepends=True)[-1],
               "blank line": text + "\n"}[edit]
    series.write_text(changed, encoding="utf-8")
    with pytest.raises(InputError, match="does not match its sidecar"):
        sidecar_check(series)
