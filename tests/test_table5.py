"""Table 5 (§5.2 of the paper: the inverse step θ_f ← q_e and the ratios Ω/(−dθ̄/dt)_e) and
the cell machinery shared by Tables 1, 2 and 5 (papers.compare).

Sources of expected values: the printed θ_f of Table 4 (33.9, 39.3, 45.2 deg) and the
§5.2 ratios (1, 12, 36 %); the Table 3 entries Ω and (dθ̄/dt)_e (exact arithmetic); an
independent forward evaluation of q_e = q_e* U H with (3.9), (2.29), (2.31) and (2.37)
typed in here in float64 (round trip of the inversion); the g = 9.8 m/s² inversions
33.901, 39.252, 45.169 deg of an independent re-derivation (quoted in docs/reproduction.md
§7), to their last
printed digit.  Runtime: about 3 s.
"""

import csv
import math
from fractions import Fraction

import pytest
from slump.eigen.errors import CheckFailed
from slump.papers import compare, table5
from slump.papers.printed import ROTATION_RATIO_PERCENT, TABLE3, TABLE4


def forward_qe(case, theta_f, g):
    """q_e (mm²/s) from θ_f (deg): (3.9) times U H of (2.29), (2.31), S_e from (2.37)
    with S_f* = 2.70 and χ = 0.95 (float64, typed in from the paper)."""
    row = TABLE4[case]
    L, D, chi, sf = float(row["L"]), float(row["D"]), 0.95, 2.70
    tc = math.radians(float(row["theta_c"]))
    Se = (math.tan(math.radians(theta_f)) - math.tan(tc)) / sf
    g_perp = g * math.cos(tc)
    H = math.sqrt(chi * D * L * math.cos(tc))
    U = math.sqrt(g_perp) * (L * math.cos(tc)) ** 0.75 / (chi * D) ** 0.25 * Se
    qe_star = 0.4 * (5 / 8) ** (5 / 8) * (sf - 1) ** 1.25
    return qe_star * U * H


@pytest.mark.parametrize("case", sorted(TABLE4))
@pytest.mark.parametrize("g", ["9810", "9800"])
def test_inverse_step_round_trip(case, g):
    """θ_f(q_e) put back into the typed-in forward formula gives q_e (rel 1e-12)."""
    theta = table5.failure_angle(case, g)
    assert theta.error < 1e-20
    assert forward_qe(case, float(theta.value), float(g)) == pytest.approx(
        float(TABLE4[case]["qe"]), rel=1e-12)


def test_inverse_step_against_printed():
    """g = 9.8 m/s²: all three θ_f round to the printed ones (33.901, 39.252, 45.169 to
    5e-4); g = 9.81 m/s²: case 3b gives 39.247, printing 39.2 instead of 39.3."""
    expected = {"case3a": 33.901, "case3b": 39.252, "case3c": 45.169}
    for case, value in expected.items():
        theta = float(table5.failure_angle(case, "9800").value)
        assert theta == pytest.approx(value, abs=5e-4)
        assert compare.rounded(theta, TABLE4[case]["theta_f"]) == TABLE4[case]["theta_f"]
    theta_3b = float(table5.failure_angle("case3b", "9810").value)
    assert theta_3b == pytest.approx(39.247, abs=5e-4)
    assert compare.rounded(theta_3b, "39.3") == "39.2"


def test_failure_angle_bracket_is_consistent():
    """The q_e range that prints the Table 4 θ_f brackets θ_f(q) = printed ± 0.05."""
    lo, hi = table5.failure_angle_bracket("case3b", "9810", "39.3")
    for q, angle in ((lo, 39.25), (hi, 39.35)):
        assert float(table5.failure_angle("case3b", "9810", str(float(q))).value) == \
            pytest.approx(angle, abs=1e-9)


def test_rotation_ratios():
    """Ω/(−(dθ̄/dt)_e) from Table 3 is 1, 12.105..., 35.714... % (exact fractions) and
    rounds to the printed 1, 12, 36 %."""
    for case, printed in ROTATION_RATIO_PERCENT.items():
        row = TABLE3[case]
        exact = Fraction(row["Omega"]) / -Fraction(row["rate_e"]) * 100
        got = table5.rotation_ratio(case, row["rate_e"])
        assert abs(float(got.value) - float(exact)) <= float(got.error) + 1e-25
        assert compare.rounded(got.value, printed) == printed


def test_model_peak_rate_matches_table3():
    """The model's (dθ/dt)_e of table5 (public avalanche + dimensional scales) equals the
    scene path of papers.table3 (series.physical.scenes) to 1e-10."""
    from slump.papers import table3

    rows = {r[0]: r[3] for r in table3.compute() if r[1] == "peak_rate"}
    for case in TABLE3:
        assert float(table5.model_peak_rate(case).value) == pytest.approx(rows[case],
                                                                          rel=1e-10)


def test_table5_files(tmp_path, capsys):
    """table5.csv/md: one cell per row, difference = ours − printed, and the summary the
    main job prints."""
    assert table5.main(["--out", str(tmp_path)]) == 0
    rows = list(csv.DictReader(open(tmp_path / "table5.csv", encoding="utf-8")))
    assert len(rows) == 2 * len(TABLE4) + 2 * len(ROTATION_RATIO_PERCENT)
    for r in rows:
        assert float(r["difference"]) == pytest.approx(
            float(r["ours"]) - float(r["printed"]), rel=1e-2, abs=1e-9)
        assert r["unit"] in ("deg", "%")
    assert (tmp_path / "table5.md").read_text().startswith("# Table 5")
    assert table5.status(tmp_path) == ("g = 9.81 2/3, g = 9.8 3/3, Table 3 rate 3/3, "
                                       "model rate 1/3 cells agree to the printed digits")
    assert "table5: g = 9.81 2/3" in capsys.readouterr().out


# --- the cell machinery -------------------------------------------------------------------
def test_rounding_is_exact_half_even():
    assert compare.round_as(Fraction(5, 2), 0) == "2"
    assert compare.round_as(Fraction(7, 2), 0) == "4"
    assert compare.round_as(0.125, 2) == "0.12"  # 0.125 is exact in binary
    assert compare.round_as(-0.0056, 4) == "-0.0056"
    assert compare.rounded(-9.96e-6, "-0.0000") == "-0.0000"
    assert compare.rounded(float("inf"), "inf") == "inf"


def test_undecided_rounding_raises():
    """A value whose error interval straddles a rounding boundary is not an agreement."""
    with pytest.raises(CheckFailed):
        compare.rounded(1.2345, "1.234", error=1e-3)
    assert compare.rounded(1.2344, "1.234", error=1e-5) == "1.234"


def test_entry_cells():
    from slump.eigen.estimate import Estimate

    e = compare.entry("5", "c", "q", "v", Estimate(2.0004, 1e-9), "2.000", "mm")
    assert e.agrees and e.ours_rounded == "2.000" and e.difference == "0.0004"
    missing = compare.entry("2", "1.4", "td", "exact", None, None)
    assert missing.agrees and missing.printed == "—"


def test_scene_files_match_the_printed_tables():
    """The scene files (the shipped scenes, read here as plain TOML) carry the inputs and
    printed values of papers.printed: one source for the Table 3/4 numbers."""
    import tomllib
    from pathlib import Path

    scenes = Path(__file__).resolve().parents[1] / "series" / "physical" / "scenes" / "examples"

    def number(text):
        return float(str(text).split()[0])

    for case, row in TABLE3.items():
        data = tomllib.loads((scenes / f"{case}.toml").read_text(encoding="utf-8"))
        assert number(data["drum"]["L"]) == float(row["L"])
        assert number(data["grains"]["D"]) == float(row["D"])
        assert number(data["drum"]["rotation_rate"]) == float(row["Omega"])
        assert number(data["angles"]["theta_c"]) == float(row["theta_c"])
        assert float(data["angles"]["Theta_e"]) == float(row["Theta_e"])
        assert number(data["failure"]["mean"]) == float(row["theta_f"])
        paper = data["paper"]
        for key, name in (("te_tf", "entrainment_duration"), ("rate_e", "peak_rate"),
                          ("Theta_a", "arrest_correlation"), ("ta_tf", "avalanche_duration")):
            assert number(paper[name]) == float(row[key])
    for case, row in TABLE4.items():
        data = tomllib.loads((scenes / f"{case}.toml").read_text(encoding="utf-8"))
        if case == "case3a":
            data = {**data, **data["variants"]["table4"]}
        assert number(data["grains"]["D"]) == float(row["D"])
        assert float(data["grains"]["chi"]) == 0.95
        assert number(data["angles"]["theta_c"]) == float(row["theta_c"])
        assert number(data["failure"]["theta_f"]) == float(row["theta_f"])
        assert number(data["paper"]["peak_discharge"]) == float(row["qe"])
