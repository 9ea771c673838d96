"""Only our files: every ``--out`` refuses an existing file or directory slump did not write,
the same rule for every command and format; a symbolic link is followed, never replaced;
a name the file system allows is accepted whatever its length, a longer one refused.

Expected behaviour: README, "Bad input and exit codes" (the ``--out`` rule).  A refusal is
exit status 2 with one line, and the foreign file or directory is left byte for byte.
"""

import shutil
from pathlib import Path

import pytest
from slump.__main__ import main
from slump.series.app.files import MARKER, atomic_text, lock_path, sibling
from slump.series.app.output.sidecar import sidecar_check

FILES = Path(__file__).resolve().parent / "data" / "hostile" / "files"
SCENE = FILES / "scene_ok.toml"
TABLE = ["table", "--sf-from", "1.2", "--sf-to", "2", "--points", "3", "--quiet"]
LADDER = ["--method", "bdf2", "--grid", "16", "--levels", "3", "--samples", "11", "--quiet"]


def _snapshot(root):
    return {p.relative_to(root): p.read_bytes() if p.is_file() else None
            for p in sorted(root.rglob("*"))}


@pytest.mark.parametrize("argv, target", [
    (["bench", "--quick", "--out"], "foreign"),
    (["scene", str(SCENE), "--out"], "foreign"),
    (["analyse", str(FILES / "history_ok.csv"), "--out"], "foreign"),
    (["reference", "--sf", "2.2", "--out"], "foreign"),
    ([*TABLE, "--format", "json", "--out"], "foreign/notes.txt"),
    ([*TABLE, "--out"], "foreign/notes.txt"),
    (["scene", str(SCENE), "--out"], "analysed"),
], ids=["bench", "scene", "analyse", "reference", "table-json", "table-csv",
        "scene-into-analyse"])
def test_a_foreign_out_is_refused_and_left_alone(argv, target, tmp_path, capsys):
    """A directory holding a user's file (or one marked by another command), a user's
    file: exit 2, one line, nothing written, nothing changed."""
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("my notes\n", encoding="utf-8")
    analysed = tmp_path / "analysed"
    analysed.mkdir()
    (analysed / MARKER).write_text('{"format": "slump-output-directory", '
                                   '"command": "analyse"}\n', encoding="utf-8")
    before = _snapshot(tmp_path)
    assert main([*argv, str(tmp_path / target)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and ("slump did not write" in err or "is not a" in err), err
    assert _snapshot(tmp_path) == before


def test_a_directory_slump_wrote_is_written_again(tmp_path, capsys):
    """``scene --out DIR`` marks DIR; a second run writes into it again."""
    out = tmp_path / "scene"
    assert main(["scene", str(SCENE), "--out", str(out), "--quiet"]) == 0
    assert (out / MARKER).is_file() and (out / "scene_ok.json").is_file()
    assert main(["scene", str(SCENE), "--out", str(out), "--quiet"]) == 0


def test_reference_through_a_symbolic_link(tmp_path):
    """``reference --out LINK`` (LINK -> a directory) writes the set into the target, twice;
    the link stays a link, the target holds a verified set, nothing is left beside
    either."""
    target = tmp_path / "data" / "ref"
    target.parent.mkdir()
    link = tmp_path / "link"
    link.symlink_to(target, target_is_directory=True)
    target.mkdir()
    for _ in range(2):
        assert main(["reference", "--sf", "2.2", *LADDER, "--out", str(link)]) == 0
        assert link.is_symlink() and link.resolve() == target.resolve()
        assert sidecar_check(target / "sf2.2_series.csv") == "verified"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data", "link"]
    assert sorted(p.name for p in target.parent.iterdir()) == ["ref"]


def test_reference_refuses_a_set_holding_other_files(tmp_path, capsys):
    """A previous set is replaced whole, so a set with a user's file in it is refused."""
    out = tmp_path / "ref"
    shutil.copytree(FILES / "refset", out)
    (out / "notes.txt").write_text("mine\n", encoding="utf-8")
    before = _snapshot(tmp_path)
    assert main(["reference", "--sf", "2.2", *LADDER, "--out", str(out)]) == 2
    assert "notes.txt" in capsys.readouterr().err
    assert _snapshot(tmp_path) == before


@pytest.mark.parametrize("size", [1, 200, 238, 239, 248, 250, 255])
def test_siblings_fit_any_name_the_file_system_allows(size, tmp_path):
    """The temporary, old, lock and resume siblings of an output named with 1..255 bytes
    fit the 255-byte limit, and a file of that name is written atomically."""
    path = tmp_path / ("a" * size)
    for suffix in (".tmp-4194304", ".old-4194304", ".lock", ".partial.csv"):
        assert len(sibling(path, suffix).name.encode()) <= 255
    assert lock_path(path) == sibling(path, ".lock")
    with atomic_text(path) as fh:
        fh.write("x\n")
    assert path.read_text() == "x\n" and [p.name for p in tmp_path.iterdir()] == [path.name]


def test_a_name_too_long_is_bad_input(tmp_path, capsys):
    """256 bytes: exit 2 naming the limit (the system's "File name too long" was exit 1)."""
    assert main([*TABLE, "--out", str(tmp_path / ("a" * 256))]) == 2
    assert "has 256 bytes; the file system allows at most 255" in capsys.readouterr().err
