"""The hostile-input corpus: every case fails with its exit status and one line naming the
argument, before anything is computed.

``tests/data/hostile/cases.jsonl`` holds one case per line: the argument list (``{data}``
stands for ``tests/data/hostile/files``, ``{tmp}`` for a fresh directory into which the
files listed under ``copy`` are copied first; a file ``NAME.in`` is a template, copied as
``NAME`` with its placeholders filled in: see :func:`_render`), the expected exit status,
a fragment of the expected message and a note.  The cases cover every command: numbers
that are not plain ASCII decimals, S_f* beyond the method's range, counts, times and
tolerances out of their documented limits (checked on the exact decimal), duplicate and
unknown flags, missing arguments, unreadable, binary, non-UTF-8, NUL-holding, endless
(/proc) and malformed input files, cells over csv's field limit, scenes with unphysical
values, scheduler addresses, reference sets whose sidecar is missing, incomplete or
changed, table files to resume that hold edited, junk, duplicated or misplaced rows, and
``--out`` targets that are missing, read-only, of the wrong kind, foreign (files and
directories slump did not write), symbolic links, names too long, damaged or computed with
other settings.  Every computing entry point is replaced by a function that fails the
test, so a case that starts computing is caught; the whole corpus runs in seconds.  Two
kinds of case are run apart: ``"computes": true`` (the refusal comes from the computation,
e.g. a record whose events cannot be fitted) and cases with an ``"env"`` (an output
encoding), run as ``python -m slump``; with ``"exit": 0`` the fragment is looked for on
stdout.
"""

import io
import json
import os
import shutil
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

import pytest

DATA = Path(__file__).resolve().parent / "data" / "hostile"
FILES = DATA / "files"
CASES = [json.loads(line) for line in (DATA / "cases.jsonl").read_text(encoding="utf-8")
         .splitlines() if line.strip()]


class Computed(BaseException):
    """Raised by a computing entry point during the corpus (not caught by the CLI)."""


def _forbid(monkeypatch):
    import slump.series.app.cli.compare as compare_cmd
    import slump.series.app.cli.table as table_cmd
    import slump.series.direct.compare as direct_compare
    import slump.series.direct.spectral_ladder as spectral_ladder
    import slump.series.direct.spectral_reference as spectral_reference
    import slump.series.direct.summary as summary
    from slump.papers.bench import suite
    from slump.series.app import api, scheduler
    from slump.series.physical import history, scenes

    def boom(*args, **kwargs):
        raise Computed("a computation started")

    for module, name in ((api, "roots"), (api, "critical"), (api, "avalanche"),
                         (api, "table"), (table_cmd, "sweep"), (summary, "solve_levels"),
                         (direct_compare, "compare_table"), (compare_cmd, "solve_ladder"),
                         (spectral_ladder, "solve_spectral"),
                         (spectral_reference, "preview_milestones"),
                         (scenes, "run"), (history, "analyse"), (suite, "run"),
                         (scheduler, "connect")):
        monkeypatch.setattr(module, name, boom)


#: what the placeholders of a template stand for: a cell longer than csv's field limit of
#: 128 KiB, and a byte that is not UTF-8.
LONG_CELL, NOT_UTF8 = "1" * 200_000, b"\xff"


def _render(template):
    """The bytes of a file made from a template ``NAME.in``: ``{version}`` is the slump
    version, ``{long}`` a 200 000-digit cell, ``{ff}`` the byte 0xff, and a line starting
    with "+" a table row whose check is appended (computed for the template's first line,
    the settings), so that only the defect the case is about is wrong."""
    from slump.series.app.table import row_check
    from slump.series.quantities.records import version

    lines = template.read_text(encoding="utf-8").replace("{version}", version()) \
        .replace("{long}", LONG_CELL).splitlines(keepends=True)
    out = []
    for line in lines:
        if line.startswith("+"):
            cells = line[1:].rstrip("\n").split(",")  # plain cells: no quotes
            line = line[1:].rstrip("\n") + "," + row_check(lines[0], cells) + "\n"
        out.append(line)
    return "".join(out).encode("utf-8").replace(b"{ff}", NOT_UTF8)


def _prepare(case, tmp):
    for name in case.get("copy", []):
        src = FILES / name.rstrip("/")
        if name.endswith("/"):
            shutil.copytree(src, tmp / src.name)
        elif name.endswith(".in"):
            (tmp / src.name[:-len(".in")]).write_bytes(_render(src))
        else:
            shutil.copy(src, tmp / src.name)
    return [a.replace("{data}", str(FILES)).replace("{tmp}", str(tmp)) for a in case["args"]]


def test_corpus_is_large_and_well_formed():
    """At least 300 cases, each with an exit status, a message fragment and a note; every
    file a case names exists; no fragment is part of a path the case gives (a message that
    only echoes the path would match it); exit status 0 only for a case run in a process
    of its own with an environment (its fragment is looked for on stdout)."""
    assert len(CASES) >= 300
    for case in CASES:
        assert case["exit"] in ((0, 2) if "env" in case else (2,)), case
        assert case["message"] and case["note"], case
        paths = [a for a in case["args"] if "/" in a] + case.get("copy", [])
        assert not any(case["message"].lower() in a.lower() for a in paths), case
        for arg in case["args"]:
            if arg.startswith("{data}/") and "does_not_exist" not in arg:
                path = FILES / arg[len("{data}/"):]
                assert path.exists() or path.is_symlink(), arg
        for name in case.get("copy", []):
            assert (FILES / name.rstrip("/")).exists(), name


def _problems(case, code, out, err):
    """What is wrong with a case's outcome: the listed exit status; for a refusal nothing
    on stdout and one line on stderr, "slump: ..." with the fragment; for a success the
    fragment on stdout and nothing on stderr."""
    lines, why = err.splitlines(), []
    if code != case["exit"]:
        why.append(f"exit {code}")
    if case["exit"] == 0:
        if err or case["message"] not in out:
            why.append(f"stdout {out[:200]!r} stderr {err[:200]!r}")
    elif out:
        why.append("wrote to stdout")
    elif len(lines) != 1 or not lines[0].startswith("slump:"):
        why.append(f"stderr {err[:200]!r}")
    elif case["message"].lower() not in lines[0].lower():
        why.append(f"message {lines[0][:200]!r} lacks {case['message']!r}")
    return [f"{case['note']}: {[a[:30] for a in case['args'][:6]]}: " + "; ".join(why)] \
        if why else []


def _in_process(case, tmp):
    from slump.__main__ import main

    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(_prepare(case, tmp))
    return code, out.getvalue(), err.getvalue()


def test_every_case_fails_before_computing(monkeypatch, tmp_path):
    """Each case (but those that compute or need a process): exit status as listed,
    nothing on stdout, exactly one line on stderr that starts with "slump:" and contains
    the listed fragment, no traceback, no computation."""
    _forbid(monkeypatch)
    problems = []
    for k, case in enumerate(c for c in CASES if not c.get("computes") and "env" not in c):
        tmp = tmp_path / f"case{k}"
        tmp.mkdir()
        try:
            problems += _problems(case, *_in_process(case, tmp))
        except Computed:
            problems.append(f"{case['note']}: {case['args'][:4]}: started computing")
    assert not problems, f"{len(problems)} of {len(CASES)} cases:\n" + "\n".join(problems)


def test_cases_that_compute_or_need_a_process(tmp_path):
    """The cases whose refusal comes from the computation itself (``"computes"``: a record
    that turns out unfittable) run in process; those with an ``"env"`` (an output
    encoding) run as ``python -m slump`` with it.  Each gives its exit status and line."""
    problems = []
    for k, case in enumerate(c for c in CASES if c.get("computes") or "env" in c):
        tmp = tmp_path / f"case{k}"
        tmp.mkdir()
        if "env" in case:
            run = subprocess.run([sys.executable, "-m", "slump", *_prepare(case, tmp)],
                                 capture_output=True, text=True, timeout=240, cwd="/",
                                 env={**os.environ, **case["env"]}, encoding="utf-8",
                                 errors="backslashreplace")
            problems += _problems(case, run.returncode, run.stdout, run.stderr)
        else:
            problems += _problems(case, *_in_process(case, tmp))
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("argv", [["--version"], []])
def test_version_and_bare_usage(argv, capsys):
    """``slump --version`` prints the version; bare ``slump`` prints the usage; both exit 0."""
    from slump import __version__
    from slump.__main__ import main

    assert main(argv) == 0
    out = capsys.readouterr().out
    assert (f"slump {__version__}" in out) if argv else ("usage: slump" in out and "bench" in out)
