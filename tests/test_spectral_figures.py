"""The figure modules of the full problem: closure error (papers/fig_closure_error.py) and the
spectral solver's convergence (papers/fig_spectral_convergence.py).

Expected values: the closure errors of the 25-digit table in docs/direct.md (a higher-precision
run of the same solver; the doubles row must agree within its bars), and t_d* (semi) - t_d*
(full) = 0 within the bars (bypass is exact).
"""

import csv

import pytest
from slump.papers import fig_closure_error, fig_spectral_convergence

#: Δt_a*, ΔS_a* at S_f* = 3 from the 25-digit run (docs/direct.md).
DTA_3 = 1.61573784541809818227e-3
DSA_3 = 5.1615503605302611703e-4


def test_closure_row_in_doubles_matches_the_25_digit_table():
    row = fig_closure_error.closure_row("3.0")
    assert abs(row["dta"] - DTA_3) <= row["dta_err"]
    assert abs(row["dSa"] - DSA_3) <= row["dSa_err"]
    assert row["dta_err"] < 1e-13 and row["dSa_err"] < 1e-13
    assert abs(row["dtd"]) <= row["dtd_err"]
    assert 0.01 < row["max_dh"] < 0.02 and row["max_dq"] > 100 * row["max_dq_err"]


@pytest.mark.slow
def test_closure_table_row_carries_its_digits():
    """At 25 digits: at least 10 significant digits, and the printed value with its printed
    error holds the stored 20-digit value."""
    row = fig_closure_error.table_row("3.0")
    assert row["digits"] >= fig_closure_error.TABLE_DIGITS
    assert abs(float(row["dta"]) - DTA_3) <= float(row["dta_err"]) + 1e-22


@pytest.mark.slow
def test_convergence_module_quick(tmp_path):
    """--quick (doubles): the CSV has the documented columns, the n = 8 row is off by more
    than 1e-10 and n >= 16 by less than 1e-14 (the doubles' floor)."""
    assert fig_spectral_convergence.main(["--out", str(tmp_path), "--quick"]) == 0
    with open(tmp_path / "spectral_convergence.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert tuple(rows[0]) == fig_spectral_convergence.COLUMNS
    nodes = {int(r["nodes"]): float(r["ta_rel"]) for r in rows if r["study"] == "nodes"}
    assert nodes[8] > 1e-10 and all(v < 1e-14 for n, v in nodes.items() if n >= 16)
    assert (tmp_path / "spectral_convergence.png").stat().st_size > 1000
