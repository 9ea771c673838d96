"""The hostile-input corpus: every case fails with its exit status and one line naming the
argument, before anything is computed.

``tests/data/hostile/cases.jsonl`` holds one case per line: the argument list (``{data}``
stands for ``tests/data/hostile/files``, ``{tmp}`` for a fresh directory into which the
files listed under ``copy`` are copied first), the expected exit status, a fragment of the
expected message and a note.  The cases cover every command: numbers that are not plain
ASCII decimals, S_f* beyond the method's range, counts, times and tolerances out of their
documented limits, duplicate and unknown flags, missing arguments, unreadable, binary,
non-UTF-8 and malformed input files, scenes with unphysical values, and ``--out`` targets
that are missing, read-only, of the wrong kind, foreign, damaged or computed with other
settings.  Every computing entry point is replaced by a function that fails the test, so
a case that starts computing is caught; the whole corpus runs in seconds.
"""

import io
import json
import shutil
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
    import slump.series.cli.compare as compare_cmd
    import slump.series.cli.table as table_cmd
    import slump.series.direct.options as options
    import slump.series.direct.spectral_ladder as spectral_ladder
    import slump.series.direct.spectral_reference as spectral_reference
    from slump.papers.bench import suite
    from slump.series import api, history, scenes

    def boom(*args, **kwargs):
        raise Computed("a computation started")

    for module, name in ((api, "roots"), (api, "critical"), (api, "avalanche"),
                         (api, "table"), (table_cmd, "sweep"), (options, "solve_levels"),
                         (compare_cmd, "compare_table"), (compare_cmd, "solve_ladder"),
                         (spectral_ladder, "solve_spectral"),
                         (spectral_reference, "preview_milestones"),
                         (scenes, "run"), (history, "analyse"), (suite, "run"),
                         (table_cmd, "_client")):
        monkeypatch.setattr(module, name, boom)


def _prepare(case, tmp):
    for name in case.get("copy", []):
        src = FILES / name.rstrip("/")
        if name.endswith("/"):
            shutil.copytree(src, tmp / src.name)
        else:
            shutil.copy(src, tmp / src.name)
    return [a.replace("{data}", str(FILES)).replace("{tmp}", str(tmp)) for a in case["args"]]


def test_corpus_is_large_and_well_formed():
    """At least 300 cases, each with an exit status, a message fragment and a note; every
    file a case names exists."""
    assert len(CASES) >= 300
    for case in CASES:
        assert case["exit"] == 2 and case["message"] and case["note"], case
        for arg in case["args"]:
            if arg.startswith("{data}/") and "does_not_exist" not in arg:
                assert (FILES / arg[len("{data}/"):]).exists(), arg


def test_every_case_fails_before_computing(monkeypatch, tmp_path):
    """Each case: exit status as listed, nothing on stdout, exactly one line on stderr that
    starts with "slump:" and contains the listed fragment, no traceback, no computation."""
    from slump.__main__ import main

    _forbid(monkeypatch)
    problems = []
    for k, case in enumerate(CASES):
        tmp = tmp_path / f"case{k}"
        tmp.mkdir()
        argv = _prepare(case, tmp)
        out, err = io.StringIO(), io.StringIO()
        try:
            with redirect_stdout(out), redirect_stderr(err):
                code = main(argv)
        except Computed:
            problems.append(f"{case['note']}: {case['args'][:4]}: started computing")
            continue
        lines = err.getvalue().splitlines()
        why = []
        if code != case["exit"]:
            why.append(f"exit {code}")
        if out.getvalue():
            why.append("wrote to stdout")
        if len(lines) != 1 or not lines[0].startswith("slump:"):
            why.append(f"stderr {err.getvalue()[:200]!r}")
        elif case["message"].lower() not in lines[0].lower():
            why.append(f"message {lines[0][:200]!r} lacks {case['message']!r}")
        if why:
            problems.append(f"{case['note']}: {[a[:30] for a in case['args'][:6]]}: "
                            + "; ".join(why))
    assert not problems, f"{len(problems)} of {len(CASES)} cases:\n" + "\n".join(problems)


@pytest.mark.parametrize("argv", [["--version"], []])
def test_version_and_bare_usage(argv, capsys):
    """``slump --version`` prints the version; bare ``slump`` prints the usage; both exit 0."""
    from slump import __version__
    from slump.__main__ import main

    assert main(argv) == 0
    out = capsys.readouterr().out
    assert (f"slump {__version__}" in out) if argv else ("usage: slump" in out and "bench" in out)
