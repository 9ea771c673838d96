"""``slump bench --quick``: the files, their documented columns, and the bench helpers.

One quick run of the suite (about 40 s) is shared by the module; no timing is
asserted, only that every documented file exists with exactly its documented
columns, that errors and costs are numbers, and that targets.csv is well formed.
The helpers are tested on manufactured data.
"""

import csv
import importlib

import mpmath
import pytest
import slump.papers.bench as bench
from slump.papers.bench import common, startup
from slump.__main__ import main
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
    """Every precision row has a finite achieved error below 10^-dps and a positive cost."""
    rows = _read(out / "precision.csv")
    assert {r["quantity"] for r in rows} == {"lambda", "C", "Sc", "td", "ta", "Sa"}
    for r in rows:
        error = mpmath.mpf(r["error"])
        assert mpmath.isfinite(error) and error <= mpmath.mpf(10) ** -(int(r["dps"]) - 2), r
        assert float(r["seconds"]) > 0 and int(r["reference_dps"]) > int(r["dps"])


def test_targets_well_formed(out):
    rows = _read(out / "targets.csv")
    names = " ".join(r["target"] for r in rows)
    for word in ("baseline", "15 digits", "50 digits", "cxroots", "S_c", "start-up",
                 "float64"):
        assert word in names, word
    for r in rows:
        assert r["met"] in ("True", "False")
        if r["met"] == "False":
            assert r["note"].startswith(("missed by", "not measured")), r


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
    original = gen.E
    with mpmath.workdps(20), common.Counted() as c:
        h = gen.he(mpmath.mp, mpmath.mpf(3))
        gen.E(mpmath.mp, mpmath.mpf(2), h)
        gen.dE(mpmath.mp, mpmath.mpf(2), h)
    assert (c.evaluations, c.derivative_evaluations) == (1, 1)
    assert gen.E is original


def test_rel_error_uses_high_precision():
    with mpmath.workdps(50):
        a, b = mpmath.mpf(1) + mpmath.mpf(10) ** -40, mpmath.mpf(1)
    assert float(common.rel_error(a, b)) == pytest.approx(1e-40, rel=1e-6)
    with mpmath.workdps(1100):
        tiny = common.rel_error(mpmath.mpf(1) + mpmath.mpf(10) ** -1000, 1, dps=1100)
    assert common.fmt(tiny).endswith("e-1000")
