"""The ``slump`` console script (series.app.cli:main), run as a subprocess.

Source of the expected behaviour: the README, "The `slump` command" (stage and regime
names, "inf"/null conventions) and "Bad input and exit codes" (exit status 2 with a
one-line message), and
the output contract of the shipped schema (slump/series/output/schema.json: every quantity
``{"value", "error"}`` or ``{"re", "im", "error"}`` with decimal strings).  Numbers are
checked against the library (eigen.find_roots, series.model.avalanche) at a higher precision;
tolerances stated per test.
"""

import io
import json
import subprocess
import sys
from pathlib import Path

import mpmath
import pytest
from slump.eigen import find_roots
from slump.eigen.projection import project

QUANTITIES = ("he", "te", "qe", "td", "Sd", "qd", "phi", "psi", "ta", "Sa")
STAGES = {"entrainment", "bypass", "detrainment", "rest"}


def slump(*args, timeout=240):
    """Run ``python -m slump.series.app.cli ARGS`` from a neutral directory; return the result."""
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
    (("solve", "--sf", "3", "--mode", "foo"), "mode"),  # the flag is --variant now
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
    naming the problem, without a traceback (README, "Bad input and exit codes")."""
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
    """`roots --sf 3 --n 3 --dps 20 --json`: the envelope with accuracy {"dps": 20, ...} and
    result {"sf": str, "he": {"value","error"}, "modes": [{"n", "lambda", "C", "Cprime"}]},
    each of λ, C, C' {"re","im","error"} of decimal strings; n = 1, 2, 3 in order."""
    out = roots_out["result"]
    assert roots_out["accuracy"]["dps"] == 20 and isinstance(roots_out["accuracy"]["dps"], int)
    assert {"sf", "he", "modes"} <= set(out)
    assert isinstance(out["sf"], str)
    assert is_decimal(out["he"]["value"]) and is_decimal(out["he"]["error"])
    assert [r["n"] for r in out["modes"]] == [1, 2, 3]
    for r in out["modes"]:
        assert set(r) == {"n", "lambda", "C", "Cprime"}
        for key in ("lambda", "C", "Cprime"):
            assert set(r[key]) == {"re", "im", "error"}
            assert all(is_decimal(r[key][k]) for k in ("re", "im", "error"))


def test_roots_json_values(roots_out):
    """The printed λ_n, C_n, C'_n equal the library's values at dps 40 to 1e-19 relative
    (requested dps 20; reference: find_roots/project at dps 40), and the printed error
    bounds |λ_printed − λ_40| up to the 20-digit rounding."""
    ref = project(find_roots("3", 3, dps=40))
    with mpmath.workdps(45):
        for r in roots_out["result"]["modes"]:
            i = r["n"] - 1
            for key, want in (("lambda", ref.lam[i]), ("C", ref.C[i]),
                              ("Cprime", ref.Cprime[i])):
                got = mpmath.mpc(r[key]["re"], r[key]["im"])
                assert abs(got - want) <= mpmath.mpf(10) ** -19 * abs(want), (key, i)
                assert abs(got - want) <= mpmath.mpf(r[key]["error"]), (key, i)
        he = mpmath.mpf(roots_out["result"]["he"]["value"])
        assert abs(he - ref.h) <= mpmath.mpf(10) ** -19 * ref.h


@pytest.fixture(scope="module")
def solve_out():
    return slump_json("solve", "--sf", "3", "--dps", "15", "--json", "--at", "0.3,1.0,1.3,5")


def test_solve_json_schema(solve_out):
    """`solve --sf 3 --dps 15 --json --at 0.3,1.0,1.3,5`: result keys, "states" entries
    {"t","stage","S","q","h","gamma_b","u_s"} and every quantity {"value","error"} of
    decimal strings."""
    out = solve_out["result"]
    assert {"sf", "variant", "regime", "quantities", "states"} <= set(out)
    assert solve_out["accuracy"]["dps"] == 15
    assert out["variant"] == "exact" and out["regime"] == "underdamped"
    for k in QUANTITIES:
        assert is_decimal(out["quantities"][k]["value"]), k
        assert is_decimal(out["quantities"][k]["error"]), k
    assert len(out["states"]) == 4
    for row in out["states"]:
        assert set(row) == {"t", "stage", "S", "q", "h", "gamma_b", "u_s"}
        assert row["stage"] in STAGES and is_decimal(row["t"])
        for f in ("S", "q", "h", "gamma_b", "u_s"):
            assert is_decimal(row[f]["value"]) and is_decimal(row[f]["error"]), f


def test_solve_json_stages_and_values(solve_out):
    """Stages at t = 0.3, 1.0, 1.3, 5 for S_f* = 3.0 (t_e = 0.680, t_d = 1.197, t_a = 1.395):
    entrainment, bypass, detrainment, rest; the rest slope is S_a*; t_e*, t_d* agree with
    Table 2 to the printed digits (0.680, 1.197)."""
    out, q = solve_out["result"], solve_out["result"]["quantities"]
    states = out["states"]
    assert [r["stage"] for r in states] == ["entrainment", "bypass", "detrainment", "rest"]
    assert states[3]["S"] == q["Sa"]
    assert float(states[3]["q"]["value"]) == 0
    assert f"{float(q['te']['value']):.3f}" == "0.680"
    assert f"{float(q['td']['value']):.3f}" == "1.197"
    assert f"{float(q['Sa']['value']):.3f}" == "-1.228"


def test_solve_overdamped():
    """`solve --sf 1.4`: regime "overdamped", t_d* null, t_a* "inf", S_a* 0 (Table 2 row 1:
    '—', ∞, 0); the state at t = 3 is bypass."""
    out = slump_json("solve", "--sf", "1.4", "--json", "--at", "3")["result"]
    q = out["quantities"]
    assert out["regime"] == "overdamped"
    assert q["td"] is None and q["Sd"] is None and q["phi"] is None
    assert q["ta"] == {"value": "inf", "error": "0"}
    assert float(q["Sa"]["value"]) == 0
    assert out["states"][0]["stage"] == "bypass"


def test_solve_no_avalanche():
    """`solve --sf 0.5`: regime "none"; every stage quantity null; at rest with S* = S_f*."""
    out = slump_json("solve", "--sf", "0.5", "--json", "--at", "1")["result"]
    assert out["regime"] == "none"
    assert all(out["quantities"][k] is None for k in QUANTITIES)
    assert out["states"][0]["stage"] == "rest" and float(out["states"][0]["S"]["value"]) == 0.5


def test_text_output():
    """Without --json both commands print a readable table and exit 0 (README, "The `slump`
    command")."""
    for args in (("roots", "--sf", "3", "--n", "2"), ("solve", "--sf", "1.4")):
        res = slump(*args)
        assert res.returncode == 0, res.stderr
        assert res.stdout.strip() and not res.stdout.lstrip().startswith("{")


# --- one tool: defaults, versions, progress, long inputs --------------------------------
class _Terminal(io.StringIO):
    """A stderr that says it is a terminal."""

    def isatty(self):
        return True


@pytest.mark.parametrize("quiet", [False, True])
def test_progress_bar_only_on_a_terminal_and_not_with_quiet(quiet, monkeypatch, capsys):
    """tqdm's bar goes to stderr when it is a terminal, unless --quiet; never to stdout."""
    from slump.series.app.cli import main

    fake = _Terminal()
    monkeypatch.setattr(sys, "stderr", fake)
    argv = ["solve", "--sf", "1.3", "--dps", "10"] + (["--quiet"] if quiet else [])
    assert main(argv) == 0
    assert ("slump solve" in fake.getvalue()) is not quiet
    assert "slump solve" not in capsys.readouterr().out


def test_no_progress_output_when_stderr_is_not_a_terminal():
    """Piped stderr (a log file): no progress bar, no carriage returns."""
    res = slump("solve", "--sf", "2.2", "--dps", "10")
    assert res.returncode == 0 and res.stderr == ""


def test_one_default_precision():
    """Every precision flag defaults to DEFAULT_DPS, stated in each command's help."""
    from slump.eigen.accuracy import DEFAULT_DPS

    for command in ("roots", "solve", "critical", "table", "verify"):
        res = slump(command, "--help", timeout=60)
        assert res.returncode == 0 and f"(default {DEFAULT_DPS})" in res.stdout, command


def test_help_says_what_out_is():
    """--out is a FILE for table and a DIRECTORY elsewhere, and the help says which."""
    for command, kind in (("table", "FILE"), ("reference", "DIRECTORY"), ("scene", "DIRECTORY"),
                          ("analyse", "DIRECTORY"), ("bench", "DIRECTORY")):
        res = slump(command, "--help", timeout=60)
        assert res.returncode == 0 and kind in res.stdout, command


def test_a_5000_digit_slope_is_read_back():
    """A slope of 4500 digits (beyond Python's default int-string limit) is accepted and
    read exactly: S_f* = 2.777… prints the same roots as its 40-digit rounding."""
    long = "2." + "7" * 4500
    a = slump_json("roots", "--sf", long, "--n", "2", "--dps", "10", "--json")["result"]
    b = slump_json("roots", "--sf", long[:42], "--n", "2", "--dps", "10", "--json")["result"]
    assert a["sf"] == long and a["modes"] == b["modes"]


def test_text_output_of_every_command(tmp_path):
    """Without --json each command prints readable text (no JSON) and exits 0."""
    scenes = Path(__file__).resolve().parents[1] / "series" / "physical" / "scenes" / "examples"
    runs = [("critical", "--dps", "10"), ("roots", "--sf", "2.7", "--certify"),
            ("scene", str(scenes / "case3c.toml")),
            ("table", "--sf-from", "1.6", "--sf-to", "1.8", "--points", "2", "--n", "2",
             "--dps", "10", "--out", str(tmp_path / "t.csv")),
            ("verify", "--sf", "2.2", "--dps", "10", "--method", "bdf2", "--grid", "16",
             "--levels", "3")]
    for args in runs:
        res = slump(*args)
        assert res.returncode == 0, (args, res.stderr)
        assert res.stdout.strip() and not res.stdout.lstrip().startswith("{"), args
        assert "±" in res.stdout or "wrote" in res.stdout or "direct" in res.stdout, args


def test_weak_avalanche_just_above_one_solves():
    """S_f* = 1 + 1e-26 at the default precision (it divided by zero before): exit 0 with
    a valid result, an overdamped avalanche."""
    out = slump_json("solve", "--sf", "1.00000000000000000000000001", "--json")["result"]
    assert out["regime"] == "overdamped" and out["quantities"]["td"] is None


def test_weak_avalanche_matches_the_closed_form():
    """h_e* of S_f* = 1 + 1e-26 is the closed form (3.7) to the printed error."""
    out = slump_json("solve", "--sf", "1.00000000000000000000000001", "--json")["result"]
    he = out["quantities"]["he"]
    with mpmath.workdps(60):
        truth = (mpmath.mpf(5) / 8) ** 0.25 * mpmath.sqrt(mpmath.mpf("1e-26"))
        assert abs(mpmath.mpf(he["value"]) - truth) <= mpmath.mpf(he["error"])
