"""Certification as users call it: ``slump.roots/critical/table/avalanche(certify=True)``
and ``slump roots/critical/table/solve --certify``.

Expected values are independent uncertified computations at much higher precision
(``slump.roots`` at 60 digits, ``find_critical`` at 80, ``slump.avalanche`` at 30),
at S_f* values that are not in the paper (2.45, 1.35 below S_c, 3.7).  Each proven
ball must hold them; the printed value ± printed error (enclosure rule, compared in
exact rationals) must contain the whole ball.  Bad combinations are refused as bad
input: exit status 2, one line on stderr, before any work (the certificate is never
started, no file is written).
"""

import json
from fractions import Fraction

import pytest
import slump
from slump.eigen.certify import certify_critical
from slump.eigen.critical import find_critical
from slump.eigen.enclose import to_fraction
from slump.eigen.errors import InputError
from slump.series.app.cli import main
from slump.series.proof import avalanche as certified

DPS = 20


def _parts(x):
    x = complex(x) if isinstance(x, (int, float)) else x
    im = getattr(x, "imag", 0)
    return to_fraction(x.real), to_fraction(im)


def _distance_bound(a, b):
    """An upper bound of |a − b| in exact rationals (|re| + |im|)."""
    (ar, ai), (br, bi) = _parts(a), _parts(b)
    return abs(ar - br) + abs(ai - bi)


def _printed_encloses(est, radius, digits):
    """The printed value ± printed error contains the disc |z − est.value| ≤ radius."""
    p = est.printed(digits)
    if "re" in p:
        centre = (Fraction(p["re"]), Fraction(p["im"]))
        (vr, vi) = _parts(est.value)
        offset = ((vr - centre[0]) ** 2 + (vi - centre[1]) ** 2)
        # |value − printed| + radius ≤ printed error, squared without roots
        e = Fraction(p["error"]) - to_fraction(radius)
        return e >= 0 and offset <= e * e
    return abs(to_fraction(est.value) - Fraction(p["value"])) + to_fraction(radius) \
        <= Fraction(p["error"])


def _holds(est, reference):
    """The ball (value, proven error) holds the reference (exact rationals; a box bound)."""
    return _distance_bound(est.value, reference) <= 2 * to_fraction(est.error)


# --- the Python API -----------------------------------------------------------------------
@pytest.mark.parametrize("sf, n", [("2.45", 5), ("1.35", 3)])
def test_certified_roots_hold_the_60_digit_roots(sf, n):
    """Every certified λ_n, C_n, C'_n, h_e* holds slump.roots at 60 digits; the count is
    proven, λ's error is its disc radius, and the printed forms enclose the balls."""
    got = slump.roots(sf, n, dps=DPS, certify=True)
    ref = slump.roots(sf, n, dps=60)
    assert got.count_proven and got.count >= n and len(got) == n
    assert _holds(got.he, ref.he.value)
    for m, r in zip(got, ref, strict=True):
        assert m.certified and m.lam.error == m.radius and m.ball is not None
        assert _distance_bound(m.lam.value, r.lam.value) <= to_fraction(m.radius) * 2
        assert abs(m.lam.value - r.lam.value) <= m.radius
        for name in ("C", "Cprime"):
            assert _holds(getattr(m, name), getattr(r, name).value), (m.n, name)
        for est, rad in ((m.lam, m.radius), (m.C, m.C.error), (m.Cprime, m.Cprime.error)):
            assert _printed_encloses(est, rad, DPS), (m.n, est)
        assert m.radius < 1e-18 * abs(m.lam.value)
    assert "proven" in repr(got)


def test_uncertified_roots_are_unchanged():
    """certify=False keeps the estimated path: no radii, count not proven."""
    r = slump.roots("2.45", 3, dps=DPS)
    assert not r.count_proven and all(m.radius is None and not m.certified for m in r)
    assert type(r) is type(slump.roots("2.45", 3, dps=DPS, certify=True))


def test_certified_critical_box_holds_the_80_digit_double_root():
    """S_c, λ_c and h_e*(S_c) certified at 30 digits hold find_critical(80)."""
    got = slump.critical(dps=30, certify=True)
    ref = find_critical(80)
    assert got.certified and got.sf_crit.error == got.radius_sf
    for est, value in ((got.sf_crit, ref.sf_crit), (got.lambda_crit, ref.lambda_crit),
                       (got.he_crit, ref.he_crit)):
        assert abs(to_fraction(est.value) - to_fraction(value)) <= to_fraction(est.error)
        assert _printed_encloses(est, est.error, 30)
        assert est.error < 1e-30
    assert not slump.critical(dps=30).certified


def test_sc_bracket_holds_the_certified_box():
    """series.proof.avalanche.SC_LOWER < S_c < SC_UPPER, with the box at 40 digits inside."""
    box = certify_critical(find_critical(40))
    lo, hi = Fraction(certified.SC_LOWER), Fraction(certified.SC_UPPER)
    sc, r = to_fraction(box.sf_crit), to_fraction(box.radius_sf)
    assert lo < sc - r and sc + r < hi


def test_certified_table_rows_hold_the_40_digit_roots(tmp_path):
    """slump.table(certify=True): every row proven, λ, C, C' within their printed errors
    (proven radii, one error per number) of slump.roots at 40 digits (exact rationals)."""
    rows = slump.table("2.3", "2.5", 2, 3, dps=15, certify=True, out=tmp_path / "t.csv")
    assert len(rows) == 6 and rows.certified and "radius" not in rows[0]
    refs = {sf: slump.roots(sf, 3, dps=40) for sf in ("2.3", "2.5")}
    for row in rows:
        assert row["proven"] == "1"
        ref = refs[row["sf"]][int(row["n"]) - 1]
        for name, value in (("lambda", ref.lam.value), ("C", ref.C.value),
                            ("Cprime", ref.Cprime.value)):
            re, im = _parts(value)
            d = (re - Fraction(row[f"{name}_re"])) ** 2 + (im - Fraction(row[f"{name}_im"])) ** 2
            assert d <= Fraction(row[f"{name}_error"]) ** 2, (row["sf"], row["n"], name)


def test_certified_avalanche_from_the_facade(monkeypatch):
    """slump.avalanche(certify=True) is an Avalanche holding certify_avalanche's proof
    (arguments passed through)."""
    seen = {}

    def fake(value, dps):
        seen.update(value=str(value), dps=dps)
        return "certificate"

    monkeypatch.setattr(certified, "certify_avalanche", fake)
    av = slump.avalanche("3.7", dps=25, certify=True)
    assert av.certificate == "certificate" and av.certified
    assert type(av) is type(slump.avalanche("3.7", dps=25))
    assert seen == {"value": "3.7", "dps": 25}


@pytest.mark.parametrize("call, match", [
    (lambda: slump.roots("2.45", 3, rtol=1e-9, certify=True), "not rtol"),
    (lambda: slump.roots("2.45", 201, dps=DPS, certify=True), "at most 200"),
    (lambda: slump.critical(rtol=1e-9, certify=True), "not rtol"),
    (lambda: slump.table("2.3", "2.5", 2, 3, rtol=1e-9, certify=True), "not rtol"),
    (lambda: slump.avalanche("3.7", rtol=1e-9, certify=True), "not rtol"),
    (lambda: slump.avalanche("3.7", variant="paper", certify=True), "variant"),
    (lambda: slump.avalanche("1.4", certify=True), "≤ S_c"),
    (lambda: slump.avalanche("1.4976005746149367145070329363", certify=True), "≤ S_c"),
    (lambda: slump.avalanche("0.9", certify=True), "no avalanche"),
])
def test_api_refuses_what_cannot_be_certified(call, match, monkeypatch):
    monkeypatch.setattr(certified, "certify_avalanche", _never)
    with pytest.raises(InputError, match=match):
        call()


def _never(*args, **kwargs):
    raise AssertionError("the certificate was started")


# --- the command line ---------------------------------------------------------------------
def test_cli_solve_certify_json_holds_the_uncertified_solution(capsys):
    """``slump solve --certify --json`` at S_f* = 3.7, 12 digits: every quantity has a
    radius equal to its error, the certificate records the proven count, and each printed
    ball holds slump.avalanche at 30 digits."""
    assert main(["solve", "--sf", "3.7", "--dps", "12", "--certify", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["accuracy"]["certified"] is True
    result = out["result"]
    cert = result["certificate"]
    assert cert["count_proven"] is True and cert["count"] >= 2
    assert set(cert["basis"]) == set(result["quantities"])
    ref = slump.avalanche("3.7", dps=30)
    for name, rec in result["quantities"].items():
        assert rec["proven"] is True and "radius" not in rec, name
        value = to_fraction(getattr(ref, name).value)
        assert abs(value - Fraction(rec["value"])) <= Fraction(rec["error"]), name


def test_cli_roots_and_critical_certify_text(capsys):
    assert main(["roots", "--sf", "2.45", "--n", "2", "--certify", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "proven)" in text and "every ± is a proven radius" in text
    assert main(["critical", "--dps", "20", "--certify", "--quiet"]) == 0
    assert "Puiseux coefficients are estimates" in capsys.readouterr().out


def test_cli_table_certify_csv_has_the_proven_column(tmp_path, capsys):
    out = tmp_path / "t.csv"
    assert main(["table", "--sf-from", "2.3", "--sf-to", "2.5", "--points", "2", "--n", "2",
                 "--dps", "12", "--certify", "--out", str(out), "--quiet"]) == 0
    lines = out.read_text().splitlines()
    header = lines[1].split(",")
    assert "proven" in header and '"certify": true' in lines[0]
    column = header.index("proven")
    assert [line.split(",")[column] for line in lines[2:]] == ["1"] * 4


BAD = [
    (["roots", "--sf", "2.45", "--certify", "--rtol", "1e-9"], "--rtol"),
    (["roots", "--sf", "2.45", "--certify", "--n", "201"], "at most 200"),
    (["critical", "--certify", "--rtol", "1e-9"], "--rtol"),
    (["solve", "--sf", "1.4", "--certify"], "≤ S_c"),
    (["solve", "--sf", "1.49760057461493671450703", "--certify"], "≤ S_c"),
    (["solve", "--sf", "1", "--certify"], "no avalanche"),
    (["solve", "--sf", "3.7", "--certify", "--rtol", "1e-9"], "--rtol"),
    (["solve", "--sf", "3.7", "--certify", "--variant", "paper"], "--variant paper"),
    (["solve", "--sf", "3.7", "--certify", "--at", "0.5"], "--at"),
]


@pytest.mark.parametrize("argv, match", BAD)
def test_cli_refuses_bad_combinations_with_one_line(argv, match, capsys, monkeypatch):
    monkeypatch.setattr(certified, "certify_avalanche", _never)
    assert main(argv) == 2
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert captured.out == "" and "\n" not in err and err.startswith("slump: error:")
    assert match in err


def test_cli_table_certify_with_rtol_writes_nothing(tmp_path, capsys):
    out = tmp_path / "t.csv"
    assert main(["table", "--sf-from", "2.3", "--sf-to", "2.5", "--points", "2",
                 "--certify", "--rtol", "1e-9", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--rtol" in err and not out.exists()
