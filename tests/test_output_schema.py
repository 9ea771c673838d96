"""Every command's ``--json`` output validates against the JSON Schema shipped in the package
(slump/series/output/schema.json, JSON Schema 2020-12), and no output holds NaN or ∞.

The commands run in-process on small cases (a 3-level direct ladder of 16 intervals, a
synthetic inclination history, ``bench`` with its suite replaced by two fixed targets);
what is checked is the shape of what they print, the numbers are checked elsewhere
(tests/test_enclosure.py).
"""

import json
import math
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from slump.series.app.cli import main
from slump.series.app.output import schema

SCENES = Path(__file__).resolve().parents[1] / "series" / "physical" / "scenes" / "examples"
LADDER = ["--method", "bdf2", "--grid", "16", "--levels", "3", "--quiet"]


def _strict_json(text):
    """json.loads that refuses NaN, Infinity and -Infinity."""
    def refuse(name):
        raise AssertionError(f"non-finite JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def run_json(capsys, *argv, code=0):
    assert main(list(argv)) == code
    return _strict_json(capsys.readouterr().out)


@pytest.fixture(scope="module")
def validator():
    s = schema()
    jsonschema.Draft202012Validator.check_schema(s)
    return jsonschema.Draft202012Validator(s)


def _history(path):
    """A synthetic sawtooth θ(t): rotation at 1 deg/s from θ_a, a smooth drop of 1.5 deg
    (a tanh in time) at each failure, 6 events, sampled every 5 ms (an input file for
    ``analyse``; its parameters are not checked here)."""
    t = np.arange(0.0, 30.0, 0.005)
    theta = np.full_like(t, 25.0)
    start, base = 0.0, 25.0
    for k in range(6):
        tf = 2.0 + 4.5 * k + 0.3 * (k % 2)
        rest = (t >= start) & (t < tf)
        theta[rest] = base + (t[rest] - start)
        top = base + tf - start
        drop = 1.4 + 0.1 * (k % 3)
        moving = t >= tf
        theta[moving] = top - drop * (1 + np.tanh((t[moving] - tf - 0.6) / 0.2)) / 2
        start, base = tf + 1.5, top - drop * (1 + np.tanh((0.9) / 0.2)) / 2
    with open(path, "w", encoding="utf-8") as fh:
        fh.write("t (s),theta (deg)\n")
        for a, b in zip(t, theta):
            fh.write(f"{float(a)!r},{float(b)!r}\n")
    return path


CASES = {
    "roots": ["roots", "--sf", "2.7", "--n", "3", "--dps", "15", "--json"],
    "roots-certify": ["roots", "--sf", "2.7", "--n", "2", "--certify", "--json"],
    "roots-rtol": ["roots", "--sf", "1.3", "--n", "3", "--rtol", "1e-9", "--json"],
    "solve": ["solve", "--sf", "2.7", "--dps", "12", "--at", "0,0.3,1,1.3,5", "--json"],
    "solve-rtol": ["solve", "--sf", "2.7", "--rtol", "1e-9", "--json"],
    "solve-paper": ["solve", "--sf", "3.0", "--variant", "paper", "--dps", "10", "--json"],
    "solve-overdamped": ["solve", "--sf", "1.4", "--json", "--at", "3"],
    "solve-none": ["solve", "--sf", "0.5", "--json", "--at", "1"],
    "solve-certify": ["solve", "--sf", "2.7", "--dps", "10", "--certify", "--json"],
    "critical": ["critical", "--json"],
    "critical-certify": ["critical", "--dps", "30", "--certify", "--json"],
    "critical-rtol": ["critical", "--rtol", "1e-12", "--json"],
    "scene": ["scene", str(SCENES / "case3c.toml"), "--json"],
    "scene-durations": ["scene", str(SCENES / "case1.toml"), "--json"],
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_command_output_validates(name, capsys, validator):
    out = run_json(capsys, *CASES[name])
    validator.validate(out)
    assert out["command"] == CASES[name][0]
    assert out["inputs"]["json"] is True


def test_table_outputs_validate(tmp_path, capsys, validator):
    """The summary on stdout and the JSON table file both validate."""
    out = tmp_path / "t.json"
    summary = run_json(capsys, "table", "--sf-from", "1.45", "--sf-to", "1.6", "--points", "3",
                       "--n", "2", "--dps", "12", "--certify", "--format", "json", "--out",
                       str(out), "--quiet", "--json")
    validator.validate(summary)
    assert "rows" not in summary["result"]
    written = _strict_json(out.read_text(encoding="utf-8"))
    validator.validate(written)
    assert len(written["result"]["rows"]) == 6


def test_direct_outputs_validate(tmp_path, capsys, validator):
    """reference, compare (with its sidecar verified) and verify."""
    ref = run_json(capsys, "reference", "--sf", "2.2", "--out", str(tmp_path / "r"),
                   "--samples", "11", *LADDER, "--json")
    validator.validate(ref)
    assert {f["name"] for f in ref["result"]["files"]} == {"sf2.2_series.csv",
                                                            "sf2.2_profiles.csv"}
    cmp_ = run_json(capsys, "compare", str(tmp_path / "r" / "sf2.2_series.csv"), "--sf", "2.2",
                    *LADDER, "--json")
    validator.validate(cmp_)
    assert cmp_["result"]["sidecar"] == "verified" and not cmp_["result"]["flagged"]
    ver = run_json(capsys, "verify", "--sf", "2.2", "--dps", "12", *LADDER, "--json")
    validator.validate(ver)


def test_analyse_output_validates(tmp_path, capsys, validator):
    path = _history(tmp_path / "h.csv")
    out = run_json(capsys, "analyse", str(path), "--json", "--out", str(tmp_path / "a"))
    validator.validate(out)
    assert out["result"]["events"] >= 3 and len(out["result"]["written"]) == 2


def test_bench_output_validates(tmp_path, capsys, validator, monkeypatch):
    """``bench --json`` with the suite replaced by two fixed targets (the suite itself is
    run by tests/test_bench.py); the dispatcher of the root package lists ``bench``."""
    from slump.__main__ import main as root_main
    from slump.papers.bench import suite
    from slump.papers.bench.targets import Target

    fixed = [Target("ratio", 2.5, "<= 10", True, ""),
             Target("missing", None, ">= 50", False, "not measured")]
    monkeypatch.setattr(suite, "run", lambda out, quick, log: fixed)
    assert root_main(["bench", "--quick", "--out", str(tmp_path / "b"), "--json"]) == 0
    out = _strict_json(capsys.readouterr().out)
    validator.validate(out)
    assert [t["measured"] for t in out["result"]["targets"]] == ["2.5", None]


def test_schema_refuses_what_the_contract_forbids(validator):
    """Floats instead of decimal strings, a missing error, NaN spelt as a string and an
    unknown command do not validate (the schema is not vacuous)."""
    good = {"format": "slump-output", "format_version": 2, "slump": "0", "command": "critical",
            "inputs": {}, "accuracy": {"dps": 20, "rtol": None, "backend": "mpmath",
                                       "certified": False},
            "result": {k: {"value": "1.5", "error": "1e-20"}
                       for k in ("sf_crit", "lambda_crit", "he_crit")}}
    good["result"]["puiseux"] = {k: {"value": "1", "error": "0"} for k in "abc"}
    validator.validate(good)
    for bad in ({"value": 1.5, "error": "1e-20"}, {"value": "1.5"},
                {"value": "nan", "error": "0"}, {"value": "1.5", "error": "-1e-3"},
                {"value": "1.5", "error": "1e-20", "radius": "1e-20"},
                {"value": "1.5", "error": "1e-20", "proven": False}):
        broken = json.loads(json.dumps(good))
        broken["result"]["sf_crit"] = bad
        assert not validator.is_valid(broken), bad
    assert not validator.is_valid({**good, "command": "bogus"})
    assert math.isfinite(float(good["result"]["sf_crit"]["value"]))
