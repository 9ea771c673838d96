"""``slump bench --quick``: the files, their documented columns, and the bench helpers.

One quick run of the suite (about 45 s) is shared by the module; no timing is
asserted, only that every documented file exists with exactly its documented
columns, that errors and costs are numbers, that the claimed errors in the honesty and
integrator studies cover the measured ones, and that targets.csv is well formed.  The
helpers are tested on manufactured data; the run without cxroots by hiding it.
"""

import csv
import importlib
import os
import sys

import mpmath
import numpy as np
import pytest
import slump.papers.bench as bench
from slump.__main__ import main
from slump.eigen.float64 import FLOAT64
from slump.papers.bench import common, roots_compare, startup, suite, targets
from slump.symbolic import generated as gen


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    directory = tmp_path_factory.mktemp("bench")
    assert main(["bench", "--quick", "--out", str(directory)]) == 0
    return directory


def _read(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _columns(filename):
    if filename == "imports.csv":
        return startup.IMPORT_COLUMNS
    return importlib.import_module(bench.FILES[filename]).COLUMNS


@pytest.mark.parametrize("filename", [*bench.FILES, "imports.csv"])
def test_csv_has_documented_columns(out, filename):
    columns = _columns(filename)
    with open(out / filename, newline="", encoding="utf-8") as f:
        assert tuple(next(csv.reader(f))) == tuple(columns)
    assert _read(out / filename), filename
    section = bench.__doc__.split(f"``{filename}``", 1)[1].split(".csv``")[0]
    for column in columns:
        assert column in section, (filename, column)


def test_plots_written(out):
    for name in bench.PLOTS:
        assert (out / name).stat().st_size > 1000, name
        with open(out / name, "rb") as f:
            assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_precision_errors_measured(out):
    """Every precision row has a finite achieved error below 10^-dps and within the run's
    own estimate, and a positive cost."""
    rows = _read(out / "precision.csv")
    assert {r["quantity"] for r in rows} == {"lambda", "C", "Sc", "td", "ta", "Sa"}
    for r in rows:
        error = mpmath.mpf(r["error"])
        assert mpmath.isfinite(error) and error <= mpmath.mpf(10) ** -(int(r["dps"]) - 2), r
        assert float(r["seconds"]) > 0 and int(r["reference_dps"]) > int(r["dps"])
        assert error <= mpmath.mpf(r["estimate"]), r  # the run's own estimate holds


def test_targets_well_formed(out):
    rows = _read(out / "targets.csv")
    names = " ".join(r["target"] for r in rows)
    for word in ("baseline", "15 digits", "50 digits", "100 digits", "cxroots", "S_c",
                 "start-up", "float64", "--dps 1000", "t_a*", "honesty", "tightness",
                 "precision study", "slump --help", "import slump"):
        assert word in names, word
    for r in rows:
        assert r["met"] in ("True", "False")
        if r["met"] == "False":
            assert r["note"].startswith(("missed by", "not measured")), r


def test_honesty_table(out):
    """Every claimed error covers the true one (ratio ≤ 1, against a run 20 digits higher)
    and is tight: no claim exceeds the accuracy asked for while the truth is 100 times
    below it (docs/cost.md, the tightness target; the mpmath t_d*, S_d*, q_d*, ψ, t_a*,
    S_a* of S_f* = 3 at dps 15 used to claim ~1e-15 with true errors of 1e-22 to 1e-27),
    and the integrator's own claims from exact inputs are at most the accuracy asked for."""
    rows = _read(out / "honesty.csv")
    assert {r["backend"] for r in rows} == {"float64", "mpmath"}
    for r in rows:
        assert mpmath.mpf(r["ratio"]) <= 1 and r["honest"] == "True", r
        assert r["tight"] == "True", r
        if r["method"] == "arrest":
            assert mpmath.mpf(r["claimed"]) <= mpmath.mpf(r["target"]), r


def test_integrator_study(out):
    """The Taylor rows: error ≤ own estimate ≤ the accuracy asked for; the DOP853 rows have
    no estimate; Taylor orders grow with the digits."""
    rows = _read(out / "integrator.csv")
    assert {r["method"] for r in rows} >= {"dop853", "taylor-float64", "taylor-recurrences"}
    for r in rows:
        if r["method"] == "dop853":
            assert r["ta_estimate"] == "" and r["order"] == ""
            continue
        for q in ("ta", "Sa"):
            error, estimate = mpmath.mpf(r[f"{q}_error"]), mpmath.mpf(r[f"{q}_estimate"])
            assert error <= estimate <= mpmath.mpf(r["tol"]), r
    orders = [int(r["order"]) for r in rows if r["method"] == "taylor-recurrences"]
    assert orders == sorted(orders) and len(set(orders)) == len(orders)


def test_without_cxroots(monkeypatch, tmp_path):
    """With cxroots hidden (as after a plain ``pip install .``): its root rows are skipped,
    the sweep target is "not measured" naming the extra, and the suite says so on its log."""
    monkeypatch.setitem(sys.modules, "cxroots", None)
    message = roots_compare.cxroots_missing()
    assert message and "pip install slump[bench]" in message
    sweep = [{"kind": "sweep", "method": "continuation-15", "points": 2, "error": 1e-26,
              "seconds": 1.0}]
    measured, note = targets._sweep(sweep)
    target = targets._at_least("root sweep: continuation speed-up over cxroots", measured,
                               10, note)
    assert not target.met and target.note.startswith("not measured")
    assert "pip install slump[bench]" in target.note
    assert all(r["method"] != "cxroots" for r in roots_compare.sweep_rows(2))
    logged = []
    monkeypatch.setattr(suite, "STUDIES", {})
    monkeypatch.setattr(suite.plots, "write_all", lambda out: [])
    monkeypatch.setattr(suite.targets, "evaluate", lambda results, quick, before: [])
    monkeypatch.setattr(suite.targets, "write", lambda out, found: None)
    suite.run(tmp_path, quick=True, log=logged.append)
    assert message in logged


def test_side_by_side_found_the_same_roots(out):
    for r in _read(out / "roots.csv"):
        assert int(r["found"]) == 8 and float(r["error"]) < 1e-10, r


def test_fit_exponent_on_manufactured_data():
    x = [100, 200, 500, 1000]
    assert common.fit_exponent(x, [3e-6 * d**1.7 for d in x]) == pytest.approx(1.7, 1e-12)


def test_write_csv_asserts_its_header(tmp_path):
    common.write_csv(tmp_path / "a.csv", ("x", "y"), [{"x": 1, "y": 2.5}])
    assert _read(tmp_path / "a.csv") == [{"x": "1", "y": "2.5"}]
    with pytest.raises(AssertionError):
        common.write_csv(tmp_path / "b.csv", ("x", "y"), [{"y": 1, "x": 2}])


def test_counter_counts_and_restores():
    """Calls on any mpmath context count as mpmath evaluations (E: 2 hyp0f1, dE: 3, as
    generated); float64 calls count their array sizes."""
    original = gen.E
    ctx = common.context(20)
    h = gen.he(ctx, ctx.mpf(3))
    with common.Counted() as c:
        gen.E(ctx, ctx.mpf(2), h)
        gen.dE(ctx, ctx.mpf(2), h)
        gen.E(mpmath.mp, mpmath.mpf(2), h)
        gen.E(FLOAT64, np.array([1.0, 2.0, 3.0]), float(h))
    assert (c.evaluations, c.derivative_evaluations, c.float_samples) == (2, 1, 3)
    assert c.hyp0f1 == 2 + 3 + 2
    assert gen.E is original


def test_rel_error_uses_high_precision():
    with mpmath.workdps(50):
        a, b = mpmath.mpf(1) + mpmath.mpf(10) ** -40, mpmath.mpf(1)
    assert float(common.rel_error(a, b)) == pytest.approx(1e-40, rel=1e-6)
    with mpmath.workdps(1100):
        tiny = common.rel_error(mpmath.mpf(1) + mpmath.mpf(10) ** -1000, 1, dps=1100)
    assert common.fmt(tiny).endswith("e-1000")


def test_the_report_says_not_measured_for_what_it_did_not_measure():
    """``slump bench`` prints "not measured" (not MISSED) for a target without a
    measurement (a --quick run, an optional package missing), met or MISSED otherwise."""
    from slump.papers.bench.command import _verdict

    assert _verdict(common.Target("t", None, "<= 1", False, "not measured: quick")) \
        == "not measured"
    assert _verdict(common.Target("t", 2.0, "<= 1", False, "missed by 2x")) == "MISSED"
    assert _verdict(common.Target("t", 0.5, "<= 1", True, "")) == "met"


def test_a_stopped_startup_run_leaves_no_zombie(monkeypatch):
    """Ctrl-C (here: KeyboardInterrupt from a timer) while the start-up study runs a child:
    the child is killed and reaped before the interrupt goes on (no zombie is left while
    the suite winds down)."""
    import signal
    import subprocess

    from slump.papers.bench import startup

    started = []
    popen = subprocess.Popen

    def recording(*args, **kwargs):
        started.append(popen(*args, **kwargs))
        return started[-1]

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    monkeypatch.setattr(subprocess, "Popen", recording)
    previous = signal.signal(signal.SIGALRM, interrupt)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.5)
        with pytest.raises(KeyboardInterrupt):
            startup._run(["-c", "import time; time.sleep(60)"])
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    (child,) = started
    assert child.returncode is not None  # waited for: its exit status was collected
    with pytest.raises(ChildProcessError):
        os.waitpid(child.pid, os.WNOHANG)
