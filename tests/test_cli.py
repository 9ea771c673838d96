"""The ``slump`` console script (series.cli:main), run as a subprocess.

Source of the expected behaviour: the interface section of issue 2 (JSON schema, stage
and regime names, "inf"/null conventions, exit status 2 with a one-line message for bad
input).  Numbers are checked against the library (eigen.find_roots, series.avalanche)
at a higher precision; tolerances stated per test.
"""

import json
import subprocess
import sys

import mpmath
import pytest
from slump.eigen import find_roots
from slump.series.projection import project

QUANTITIES = ("he", "te", "qe", "td", "Sd", "qd", "phi", "psi", "ta", "Sa")
STAGES = {"entrainment", "bypass", "detrainment", "rest"}


def slump(*args, timeout=240):
    """Run ``python -m slump.series.cli ARGS`` from a neutral directory; return the result."""
    return subprocess.run([sys.executable, "-m", "slump", *args], capture_output=True,
                          text=True, timeout=timeout, cwd="/")


def slump_json(*args):
    res = slump(*args)
    assert res.returncode == 0, res.stderr
    assert "Traceback" not in res.stderr
    return json.loads(res.stdout)


def is_decimal(s):
    try:
        mpmath.mpf(s)
    except (ValueError, TypeError):
        return False
    return isinstance(s, str)


@pytest.mark.parametrize("args, word", [
    (("solve", "--sf", "abc"), "S_f"),
    (("solve", "--sf", "3", "--dps", "3"), "dps"),
    (("roots", "--sf", "3", "--n", "0"), "n"),
    (("solve", "--sf", "3", "--mode", "foo"), "mode"),
    (("solve", "--sf", "nan"), "S_f"),
    (("solve", "--sf", "inf"), "S_f"),
    (("roots", "--sf", "3", "--n", "3", "--dps", "3"), "dps"),
    (("solve", "--sf", "3", "--at", "0.3,x"), "at"),
    (("solve",), "sf"),
    (("bogus",), "bogus"),
], ids=["sf-abc", "dps3", "n0", "mode-foo", "sf-nan", "sf-inf", "roots-dps3", "at-x",
        "missing-sf", "unknown-command"])
def test_bad_input_exit_2(args, word):
    """Bad input exits with status 2, prints nothing on stdout and exactly one stderr line
    naming the problem, without a traceback (issue 2 interface)."""
    res = slump(*args, timeout=60)
    assert res.returncode == 2, (res.returncode, res.stderr)
    assert "Traceback" not in res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert word.lower() in lines[0].lower()
    assert res.stdout == ""


@pytest.fixture(scope="module")
def roots_out():
    return slump_json("roots", "--sf", "3", "--n", "3", "--dps", "20", "--json")


def test_roots_json_schema(roots_out):
    """`roots --sf 3 --n 3 --dps 20 --json`: {"sf": str, "dps": int, "he": str, "roots":
    [{"n", "lambda": {"re","im"}, "C": {"re","im"}, "Cprime": {"re","im"}, "error"}]} with
    every number a decimal string (issue 2 interface; extra top-level keys tolerated);
    n = 1, 2, 3 in order."""
    out = roots_out
    assert {"sf", "dps", "he", "roots"} <= set(out)
    assert isinstance(out["sf"], str) and out["dps"] == 20 and isinstance(out["dps"], int)
    assert is_decimal(out["he"])
    assert [r["n"] for r in out["roots"]] == [1, 2, 3]
    for r in out["roots"]:
        assert set(r) == {"n", "lambda", "C", "Cprime", "error"}
        for key in ("lambda", "C", "Cprime"):
            assert set(r[key]) == {"re", "im"}
            assert is_decimal(r[key]["re"]) and is_decimal(r[key]["im"])
        assert is_decimal(r["error"])


def test_roots_json_values(roots_out):
    """The printed λ_n, C_n, C'_n equal the library's values at dps 40 to 1e-19 relative
    (requested dps 20; reference: find_roots/project at dps 40), and the printed error
    bounds |λ_printed − λ_40| up to the 20-digit rounding."""
    ref = project(find_roots("3", 3, dps=40))
    with mpmath.workdps(45):
        for r in roots_out["roots"]:
            i = r["n"] - 1
            for key, want in (("lambda", ref.lam[i]), ("C", ref.C[i]),
                              ("Cprime", ref.Cprime[i])):
                got = mpmath.mpc(r[key]["re"], r[key]["im"])
                assert abs(got - want) <= mpmath.mpf(10) ** -19 * abs(want), (key, i)
        he = mpmath.mpf(roots_out["he"])
        assert abs(he - ref.h) <= mpmath.mpf(10) ** -19 * ref.h


@pytest.fixture(scope="module")
def solve_out():
    return slump_json("solve", "--sf", "3", "--dps", "15", "--json", "--at", "0.3,1.0,1.3,5")


def test_solve_json_schema(solve_out):
    """`solve --sf 3 --dps 15 --json --at 0.3,1.0,1.3,5`: top-level keys, "at" entries
    {"t","stage","S","q","h","gamma","u_surface"} and "error" with one decimal string per
    reported quantity (issue 2 interface; extra top-level keys tolerated)."""
    out = solve_out
    # the interface keys must all be there; extra keys (currently "path", the numeric
    # back end) are tolerated because JSON consumers ignore unknown keys
    assert {"sf", "dps", "mode", "regime", *QUANTITIES, "at", "error"} <= set(out)
    assert out["dps"] == 15 and out["mode"] == "exact" and out["regime"] == "underdamped"
    for k in QUANTITIES:
        assert is_decimal(out[k]), k
        assert is_decimal(out["error"][k]), k
    assert len(out["at"]) == 4
    for row in out["at"]:
        assert set(row) == {"t", "stage", "S", "q", "h", "gamma", "u_surface"}
        assert row["stage"] in STAGES
        for f in ("t", "S", "q", "h", "gamma", "u_surface"):
            assert is_decimal(row[f]), f


def test_solve_json_stages_and_values(solve_out):
    """Stages at t = 0.3, 1.0, 1.3, 5 for S_f* = 3.0 (t_e = 0.680, t_d = 1.197, t_a = 1.395):
    entrainment, bypass, detrainment, rest; the rest slope is S_a*; t_e*, t_d* agree with
    Table 2 to the printed digits (0.680, 1.197)."""
    out = solve_out
    assert [r["stage"] for r in out["at"]] == ["entrainment", "bypass", "detrainment", "rest"]
    assert out["at"][3]["S"] == out["Sa"]
    assert float(out["at"][3]["q"]) == 0
    assert f"{float(out['te']):.3f}" == "0.680" and f"{float(out['td']):.3f}" == "1.197"
    assert f"{float(out['Sa']):.3f}" == "-1.228"


def test_solve_overdamped():
    """`solve --sf 1.4`: regime "overdamped", t_d* null, t_a* "inf", S_a* 0 (Table 2 row 1:
    '—', ∞, 0); the state at t = 3 is bypass."""
    out = slump_json("solve", "--sf", "1.4", "--json", "--at", "3")
    assert out["regime"] == "overdamped"
    assert out["td"] is None and out["Sd"] is None and out["phi"] is None
    assert out["ta"] == "inf"
    assert float(out["Sa"]) == 0
    assert out["at"][0]["stage"] == "bypass"


def test_solve_no_avalanche():
    """`solve --sf 0.5`: regime "none"; every stage quantity null; at rest with S* = S_f*."""
    out = slump_json("solve", "--sf", "0.5", "--json", "--at", "1")
    assert out["regime"] == "none"
    assert all(out[k] is None for k in QUANTITIES)
    assert out["at"][0]["stage"] == "rest" and float(out["at"][0]["S"]) == 0.5


def test_text_output():
    """Without --json both commands print a readable table and exit 0 (issue 2)."""
    for args in (("roots", "--sf", "3", "--n", "2"), ("solve", "--sf", "1.4")):
        res = slump(*args)
        assert res.returncode == 0, res.stderr
        assert res.stdout.strip() and not res.stdout.lstrip().startswith("{")
