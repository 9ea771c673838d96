"""Data safety of ``slump table`` and ``slump reference`` under Ctrl-C, kill -9, a full disk
and two concurrent writers, run as real processes.

* Ctrl-C (SIGINT to the parent only): exit 130 with one line, queued work cancelled (the
  table is left unfinished), every row written is whole, the worker processes are gone;
* kill -9 of the parent: the workers exit by themselves (they watch their parent), the
  file holds whole rows only (or a torn tail that the next run drops), a reference
  directory holds a complete set — the old one or the new one, never a mixture;
* a full disk, simulated by RLIMIT_FSIZE (writes beyond the limit fail with EFBIG, and the
  write that crosses it is partial, as on a full disk): exit 1 with one line, the table
  cut back to its last whole row and then finished by a resume; the reference directory
  untouched;
* a second writer on the same ``--out`` while the first runs: exit 2, "in use".

The table runs use 1500 digits and chunks of two points so that a chunk takes seconds
and the run is still going when it is interrupted.
"""

import json
import os
import resource
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from slump.series.app.cli import main
from slump.series.app.table import COLUMNS, TableFile, TableSpec, read_rows

SLOW_TABLE = ["table", "--sf-from", "1.6", "--sf-to", "2.6", "--points", "20", "--n", "3",
              "--dps", "1500", "--chunk-size", "2", "--workers", "2", "--quiet"]
SLOW_SPEC = TableSpec("1.6", "2.6", 20, 3, 1500)
LADDER = ["--method", "bdf2", "--grid", "16", "--levels", "3", "--quiet"]
#: generous bounds: how long a stopped process may take to exit (a hang fails the test).
EXIT_WITHIN = 30


def _interruptible(preexec=None):
    """The child's set-up: Ctrl-C back at its default (a shell running the tests in the
    background starts them with SIGINT ignored, which the child would inherit), then
    ``preexec``."""
    def apply():
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        if preexec is not None:
            preexec()
    return apply


def start(args, cwd, preexec=None):
    return subprocess.Popen([sys.executable, "-m", "slump", *args], cwd=cwd, text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            preexec_fn=_interruptible(preexec))


def wait_for(condition, timeout=240, what="condition"):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if condition():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def children(pid):
    """PIDs of the live processes whose parent is ``pid`` (from /proc)."""
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid and fields[0] != "Z":
                out.append(int(entry.name))
    return out


def alive(pid):
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def data_rows(path):
    return len(read_rows(path)) if path.exists() else 0


def assert_whole_rows(path, n=3):
    """Every line after the settings and header lines is a whole row; the rows of each
    point are complete (a torn tail would be dropped by the next run: see TableFile)."""
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    assert lines[0].startswith("# slump table ") and lines[1].startswith("sf,n,")
    rows = read_rows(path)
    assert all(len(r) == len(COLUMNS) and None not in r.values() for r in rows)
    assert len(rows) == len(lines) - 2 and all(line.endswith("\n") for line in lines)
    counts = {}
    for r in rows:
        counts[r["sf"]] = counts.get(r["sf"], 0) + 1
    assert set(counts.values()) <= {n}, counts
    return rows


# --- table -------------------------------------------------------------------------------
def test_table_ctrl_c_keeps_rows_and_stops_workers(tmp_path):
    out = tmp_path / "t.csv"
    proc = start([*SLOW_TABLE, "--out", str(out)], tmp_path)
    wait_for(lambda: data_rows(out) >= 6, what="the first chunk")
    workers = children(proc.pid)
    assert workers, "the table runs on worker processes"
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=EXIT_WITHIN)
    assert proc.returncode == 130, err
    assert err.count("\n") == 1 and err.startswith("slump: interrupted: table:"), err
    rows = assert_whole_rows(out)
    assert len(rows) < 20 * 3, "the queued chunks were cancelled"
    wait_for(lambda: not any(alive(w) for w in workers), timeout=10, what="workers to exit")
    with TableFile(SLOW_SPEC, out) as table:  # the resume sees exactly the finished points
        assert len(table.done) == len(rows) // 3 and table.dropped == 0


def test_table_kill9_leaves_no_orphans_and_a_resumable_file(tmp_path):
    out = tmp_path / "t.csv"
    proc = start([*SLOW_TABLE, "--out", str(out)], tmp_path)
    wait_for(lambda: data_rows(out) >= 6, what="the first chunk")
    workers = children(proc.pid)
    assert workers
    proc.kill()
    proc.communicate(timeout=EXIT_WITHIN)
    wait_for(lambda: not any(alive(w) for w in workers), timeout=20,
             what="orphaned workers to exit")
    with TableFile(SLOW_SPEC, out) as table:
        assert len(table.done) >= 2
    assert_whole_rows(out)


def test_table_torn_tail_is_dropped_on_resume(tmp_path):
    """A row torn in the middle (as a killed writer leaves it) and a point with only some
    of its rows are dropped when the file is opened; the resume recomputes that point and
    the table ends with every point complete, no duplicates."""
    spec = TableSpec("1.45", "1.6", 4, 2, 15)
    out = tmp_path / "t.csv"
    assert main(["table", "--sf-from", "1.45", "--sf-to", "1.6", "--points", "4", "--n", "2",
                 "--dps", "15", "--out", str(out), "--quiet"]) == 0
    full = out.read_text(encoding="utf-8").splitlines(keepends=True)
    out.write_text("".join(full[:-1]) + full[-1][:25], encoding="utf-8")  # torn last row
    with TableFile(spec, out) as table:
        assert table.dropped == 2 and len(table.done) == 3  # the torn row and its partner
    assert main(["table", "--sf-from", "1.45", "--sf-to", "1.6", "--points", "4", "--n", "2",
                 "--dps", "15", "--out", str(out), "--quiet"]) == 0
    rows = assert_whole_rows(out, n=2)
    assert sorted((r["sf"], r["n"]) for r in rows) == sorted(
        (sf, str(k)) for sf in spec.grid() for k in (1, 2))


def _file_limit(limit):
    def apply():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return apply


def test_table_full_disk_cuts_back_to_whole_rows_and_resumes(tmp_path):
    args = ["table", "--sf-from", "1.2", "--sf-to", "2.4", "--points", "12", "--n", "3",
            "--dps", "20", "--chunk-size", "2", "--workers", "1", "--quiet"]
    out = tmp_path / "t.csv"
    proc = start([*args, "--out", str(out)], tmp_path, preexec=_file_limit(3000))
    _, err = proc.communicate(timeout=240)
    assert proc.returncode == 1, err
    assert err.count("\n") == 1 and "cannot write" in err and str(out) in err, err
    assert out.stat().st_size <= 3000
    before = assert_whole_rows(out)
    assert 0 < len(before) < 36
    assert main([*args, "--out", str(out)]) == 0
    rows = assert_whole_rows(out)
    assert len(rows) == 36 and rows[:len(before)] == before


def test_table_second_writer_is_refused(tmp_path):
    out = tmp_path / "t.csv"
    first = start([*SLOW_TABLE, "--out", str(out)], tmp_path)
    try:
        wait_for(lambda: out.exists() and out.stat().st_size > 0, what="the first writer")
        second = subprocess.run([sys.executable, "-m", "slump", *SLOW_TABLE, "--out", str(out)],
                                capture_output=True, text=True, timeout=120, cwd=tmp_path)
        assert second.returncode == 2, second.stderr
        assert "in use" in second.stderr and second.stderr.count("\n") == 1
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=EXIT_WITHIN)
    assert_whole_rows(out)


# --- reference ---------------------------------------------------------------------------
def _reference_set(directory):
    """The files of a reference set, each checked against the sidecar (rows, SHA-256)."""
    from slump.series.app.output.sidecar import sidecar_check

    names = sorted(p.name for p in directory.iterdir())
    meta = json.loads((directory / "sf2.2.json").read_text(encoding="utf-8"))
    assert names == sorted([*meta["files"].values(), "sf2.2.json"])
    for name in meta["files"].values():
        if name.endswith(".csv"):
            assert sidecar_check(directory / name) == "verified"
    return {name: (directory / name).read_bytes() for name in names}


def _no_leftovers(parent, name):
    return [p.name for p in parent.iterdir() if p.name.startswith(f".{name}.tmp-")
            or p.name.startswith(f".{name}.old-")]


def test_reference_ctrl_c_writes_nothing(tmp_path):
    out = tmp_path / "ref"
    proc = start(["reference", "--sf", "2.2", "--method", "bdf2", "--grid", "256", "--levels",
                  "6", "--quiet",
                  "--out", str(out)], tmp_path)
    wait_for(lambda: (tmp_path / ".ref.lock").exists(), what="the run to start")
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=EXIT_WITHIN)
    assert proc.returncode == 130, err
    assert err.count("\n") == 1 and err.startswith("slump: interrupted:"), err
    assert not out.exists() and not _no_leftovers(tmp_path, "ref")
    assert not (tmp_path / ".ref.lock").exists()


def test_reference_kill9_leaves_a_complete_set(tmp_path):
    """A complete set is written first; a second run into the same directory is killed
    while it writes: the directory holds a complete set (the old one, or the new one if
    the rename came first), never a truncated file beside an old sidecar; the next run
    cleans up what the killed one left."""
    out = tmp_path / "ref"
    assert main(["reference", "--sf", "2.2", *LADDER, "--samples", "41", "--out", str(out)]) == 0
    old = _reference_set(out)
    proc = start(["reference", "--sf", "2.2", *LADDER, "--samples", "20000", "--out", str(out)],
                 tmp_path)
    wait_for(lambda: any(p.name.startswith(".ref.tmp-") for p in tmp_path.iterdir()),
             what="the writing phase")
    proc.kill()
    proc.communicate(timeout=EXIT_WITHIN)
    now = _reference_set(out)
    assert now == old or len(now["sf2.2_series.csv"]) > len(old["sf2.2_series.csv"])
    assert main(["reference", "--sf", "2.2", *LADDER, "--samples", "41", "--out", str(out)]) == 0
    assert _reference_set(out) == old and not _no_leftovers(tmp_path, "ref")


def test_reference_full_disk_leaves_the_directory_as_it_was(tmp_path):
    out = tmp_path / "ref"
    assert main(["reference", "--sf", "2.2", *LADDER, "--samples", "41", "--out", str(out)]) == 0
    old = _reference_set(out)
    proc = start(["reference", "--sf", "2.2", *LADDER, "--samples", "5000", "--out", str(out)],
                 tmp_path, preexec=_file_limit(50_000))
    _, err = proc.communicate(timeout=240)
    assert proc.returncode == 1, err
    assert err.count("\n") == 1 and "cannot write" in err, err
    assert _reference_set(out) == old and not _no_leftovers(tmp_path, "ref")


def test_reference_second_writer_is_refused(tmp_path):
    out = tmp_path / "ref"
    args = ["reference", "--sf", "2.2", "--method", "bdf2", "--grid", "256", "--levels", "6",
            "--quiet", "--out",
            str(out)]
    first = start(args, tmp_path)
    try:
        wait_for(lambda: (tmp_path / ".ref.lock").exists(), what="the first writer")
        second = subprocess.run([sys.executable, "-m", "slump", *args], capture_output=True,
                                text=True, timeout=120, cwd=tmp_path)
        assert second.returncode == 2 and "in use" in second.stderr, second.stderr
    finally:
        first.send_signal(signal.SIGINT)
        first.communicate(timeout=EXIT_WITHIN)


@pytest.mark.parametrize("command", ["verify", "compare"])
def test_direct_commands_stop_on_ctrl_c(command, tmp_path):
    """``verify`` (and ``compare``) stop on Ctrl-C with exit 130 and one line."""
    series = tmp_path / "s.csv"
    series.write_text("t,S\n0,2.2\n0.5,1.9\n", encoding="utf-8")
    args = {"verify": ["verify"], "compare": ["compare", str(series)]}[command]
    # grid 256 over 6 levels runs for over a minute on any machine, so the signal
    # at 3 s always lands inside the work.
    proc = start([*args, "--sf", "2.2", "--method", "bdf2", "--grid", "256", "--levels", "6",
                  "--quiet"], tmp_path)
    time.sleep(3.0)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=EXIT_WITHIN)
    assert proc.returncode == 130, err
    assert err.count("\n") == 1 and err.startswith("slump: interrupted"), err
    assert os.path.exists(series)
