"""Root tables (series.app.table) and the ``slump table`` / ``slump critical`` commands.

Expected values: the same table computed in one piece (one continuation run, in
process) for the chunked/pooled and resumed runs; S_c to 20 digits from
``find_critical(100)`` (see tests/test_critical.py) for ``slump critical``;
Σ C_n ≈ 1 (paper §3.2, the initial condition S*(t_e*) = 1) as a sanity check.
The JSON outputs follow the shipped schema (tests/test_output_schema.py validates them).
"""

import concurrent.futures
import json

import mpmath
import pytest
from slump.series.app.cli import main
from slump.series.app.table import (
    COLUMNS,
    SETTINGS_MARK,
    TableFile,
    TableSpec,
    build_table,
    compute_chunk,
    read_rows,
)

VALUE_COLUMNS = ("sf", "n", "lambda_re", "lambda_im", "C_re", "C_im", "Cprime_re", "Cprime_im")
#: crosses S_c ≈ 1.4976 between the 2nd and 3rd point.
SPEC = TableSpec("1.45", "1.57", 5, 2, 20)


def _values(rows):
    return [tuple(r[c] for c in VALUE_COLUMNS) for r in rows]


@pytest.fixture(scope="module")
def one_piece():
    rows, _ = compute_chunk(SPEC.grid(), SPEC.n, SPEC.dps)
    return rows


def _in_grid_order(path):
    """The data rows of a table file, as written, are in grid order (sf, then n)."""
    grid = SPEC.grid()
    keys = [(grid.index(r["sf"]), int(r["n"])) for r in read_rows(path)]
    return keys == sorted(keys) and len(keys) == SPEC.points * SPEC.n


def test_chunked_process_pool_equals_one_piece(tmp_path, one_piece):
    """Chunks of 2 points on a 2-process pool give the same digits as one run, and the
    file, written in the order the chunks finished, ends in grid order."""
    with concurrent.futures.ProcessPoolExecutor(max_workers=2) as pool:
        result = build_table(SPEC, tmp_path / "t.csv", executor=pool, chunk_size=2,
                             progress=None)
    assert _values(result.rows) == _values(one_piece)
    assert len(result.rows) == SPEC.points * SPEC.n
    assert _in_grid_order(tmp_path / "t.csv")


def test_resume_computes_only_missing_points(tmp_path, one_piece):
    """A file holding two points (the last and the first: an interrupted run whose chunks
    finished out of order) is completed, not recomputed, and ends in grid order."""
    out = tmp_path / "t.csv"
    with TableFile(SPEC, out) as table:
        table.append(one_piece[-2:] + one_piece[:2])
    assert out.read_text(encoding="utf-8").startswith(SETTINGS_MARK)
    with concurrent.futures.ThreadPoolExecutor(max_workers=1) as pool:
        result = build_table(SPEC, out, executor=pool, chunk_size=5, progress=None)
    rows, evaluations = result.rows, result.evaluations
    assert _values(rows) == _values(one_piece) and _in_grid_order(out)
    assert len(read_rows(out)) == len(one_piece)
    _, full = compute_chunk(SPEC.grid()[1:-1], SPEC.n, SPEC.dps)
    assert evaluations == full


def test_coefficients_sum_to_one(one_piece):
    """Σ_n C_n ≈ 1 (paper §3.2); two modes leave a remainder below 10^-3."""
    for sf in SPEC.grid():
        total = sum(mpmath.mpf(r["C_re"]) for r in one_piece if r["sf"] == sf)
        assert abs(total - 1) < mpmath.mpf("1e-3")


def test_cli_table_json_with_certify(tmp_path, capsys):
    out = tmp_path / "t.json"
    code = main(["table", "--sf-from", "1.6", "--sf-to", "1.7", "--points", "2", "--n", "2",
                 "--dps", "15", "--certify", "--format", "json", "--out", str(out), "--quiet"])
    assert code == 0
    data = json.loads(out.read_text(encoding="utf-8"))["result"]
    assert sorted((r["sf"], r["n"]) for r in data["rows"]) == [
        ("1.6", 1), ("1.6", 2), ("1.7", 1), ("1.7", 2)]
    assert all(r["lambda"]["proven"] and float(r["lambda"]["error"]) < 1e-14
               for r in data["rows"])
    assert not (tmp_path / "t.json.partial.csv").exists()


def test_cli_critical_json(capsys):
    assert main(["critical", "--dps", "20", "--certify", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    data = out["result"]
    assert out["accuracy"]["dps"] == 20 and out["accuracy"]["certified"] is True
    assert set(data) == {"sf_crit", "lambda_crit", "he_crit", "puiseux"}
    assert data["sf_crit"]["value"] == "1.4976005746149367145"
    assert len(data["puiseux"]) == 3 and float(data["sf_crit"]["error"]) < 1e-20
    assert data["sf_crit"]["proven"] and "proven" not in data["puiseux"]["a"]


def test_cli_critical_without_certify_has_no_radius(capsys):
    assert main(["critical", "--dps", "10", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)["result"]
    assert "proven" not in data["sf_crit"] and "proven" not in data["lambda_crit"]


def test_critical_and_table_run_on_their_defaults(tmp_path, capsys):
    """`slump critical --json` and `slump table --sf-from 1.2 --sf-to 2 --points 3 --out
    x.csv` run with no precision flag, at DEFAULT_DPS digits (they exited 2 before)."""
    from slump.eigen.accuracy import DEFAULT_DPS

    assert main(["critical", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["accuracy"]["dps"] == DEFAULT_DPS
    out = tmp_path / "x.csv"
    assert main(["table", "--sf-from", "1.2", "--sf-to", "2", "--points", "3", "--out",
                 str(out), "--quiet"]) == 0
    assert len(read_rows(out)) == 9
    assert json.loads(out.read_text().splitlines()[0][len(SETTINGS_MARK):])["dps"] == DEFAULT_DPS


@pytest.mark.parametrize("argv", [
    ["table", "--sf-from", "1.2", "--sf-to", "1.4", "--points", "0", "--out", "x.csv"],
    ["table", "--sf-from", "0.5", "--sf-to", "1.4", "--points", "3", "--out", "x.csv"],
    ["table", "--sf-from", "1.2", "--sf-to", "1.2", "--points", "3", "--out", "x.csv"],
    ["table", "--sf-from", "1.2", "--sf-to", "1.4", "--points", "3", "--dps", "2",
     "--out", "x.csv"],
    ["critical", "--dps", "3"],
])
def test_cli_bad_input_exits_2_with_one_line(argv, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("slump: error:") and "\n" not in err
    assert not (tmp_path / "x.csv").exists()


def test_a_table_of_the_earlier_format_reads_back(tmp_path, one_piece):
    """A table file of format 3 (a ``radius`` column, equal to ``lambda_error`` in a
    proven row: only the names changed) reads back with today's columns."""
    from slump.series.app.table import read_table

    old = tmp_path / "old.csv"
    header = [*COLUMNS[:-2], "radius", *COLUMNS[-2:]]
    with old.open("w", encoding="utf-8") as f:
        f.write(SETTINGS_MARK + json.dumps({**SPEC.settings(), "format_version": 3}) + "\n")
        f.write(",".join(header) + "\n")
        for row in one_piece:
            f.write(",".join({**row, "radius": ""}[c] for c in header) + "\n")
    table = read_table(old)
    assert [dict(r) for r in table.rows] == one_piece
    assert table.to_pandas().shape == (len(one_piece), len(COLUMNS))
