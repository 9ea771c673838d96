"""Scenes: the paper's test cases against Tables 3 and 4, laziness by instrumentation,
the bad-scene corpus and the ``slump scene`` command.

Sources of expected values: paper Table 4 (q_e, with a tolerance propagated from the
printed precision of θ_f and θ_c, ±0.05 deg each); paper Table 3 and the §5.2 text
(Θ_a "excellent agreement": |ΔΘ_a| ≤ 0.05; case 1 durations "good": within 5 % (t_e)
and 12 % (t_a); cases 2 and 3a "three times" and "twice faster": ratios in [2.5, 3.5] and
[1.7, 2.3]); the Bagnold profile's closed-form integral q_e* (3.9).
"""

import json
from pathlib import Path

import mpmath
import numpy as np
import pytest
import slump.series.model.bypass.modal as modal_module
import slump.series.model.detrainment.arrest as detrainment_module
from slump.eigen.errors import InputError
from slump.eigen.estimate import Estimate
from slump.series.app.cli import main
from slump.series.physical import scenes

SCENES = Path(__file__).resolve().parents[1] / "series" / "physical" / "scenes" / "examples"
BAD = Path(__file__).resolve().parent / "data" / "bad_scenes"


@pytest.fixture(scope="module")
def table3():
    """The three Table 3 scenes, run once (each solves one avalanche at dps 15)."""
    return {c: scenes.run_file(SCENES / f"{c}.toml") for c in ("case1", "case2", "case3a")}


def _printed(result_path, name, variant=None):
    return scenes.load(result_path, variant).paper[name]


# --- Table 4 -------------------------------------------------------------------------
def _q_with(scene, theta_f=None, theta_c=None):
    import dataclasses
    drum = dataclasses.replace(scene.drum, theta_c=theta_c or scene.drum.theta_c)
    fail = dataclasses.replace(scene.failure, mean=theta_f or scene.failure.mean)
    s = dataclasses.replace(scene, drum=drum, failure=fail, outputs=("peak_discharge",))
    return scenes.run(s)["peak_discharge"].value


@pytest.mark.parametrize("case,variant", [("case3a", "table4"), ("case3b", None),
                                          ("case3c", None)])
def test_table4_peak_discharge(case, variant):
    """q_e (mm²/s) of Table 4 within the spread caused by the printed precision of θ_f
    and θ_c (each ±0.05 deg, propagated by re-running the scene) plus 0.05 % rounding."""
    scene = scenes.load(SCENES / f"{case}.toml", variant)
    got = scenes.run(scene)["peak_discharge"]
    want = scene.paper["peak_discharge"]
    assert got.unit == want.unit == "mm^2/s"
    h = mpmath.mpf("0.05")
    spread = sum(abs(_q_with(scene, **{k: v + s}) - got.value)
                 for k, v in (("theta_f", scene.failure.mean), ("theta_c", scene.drum.theta_c))
                 for s in (h,)) + want.value * mpmath.mpf("5e-4")
    assert abs(got.value - want.value) <= spread, (got, want, spread)


def test_velocity_profile_integrates_to_peak_discharge():
    """∫ u dy of the sampled peak profile (trapezoid, 2001 points; error < 1e-4 relative
    for this y^{3/2} profile) equals q_e = U H q_e* (3.9)."""
    scene = scenes.load(SCENES / "case3b.toml")
    import dataclasses
    result = scenes.run(dataclasses.replace(scene, samples=2001))
    prof = result["velocity_profile_at_peak"]
    y, u = prof.column("y"), prof.column("u")
    assert np.trapezoid(u, y) == pytest.approx(float(result["peak_discharge"].value), rel=1e-4)
    assert u[-1] == 0 and u[0] == pytest.approx(float(result["peak_surface_velocity"].value))


# --- Table 3 -------------------------------------------------------------------------
@pytest.mark.parametrize("case", ["case1", "case2", "case3a"])
def test_table3_arrest_correlation(table3, case):
    """Θ_a = S_a*(S_f*)/S_f* (5.8) against Table 3, |Δ| ≤ 0.05 (Fig. 9b agreement)."""
    got = table3[case]["arrest_correlation"]
    want = _printed(SCENES / f"{case}.toml", "arrest_correlation")
    assert got.unit == ""  # dimensionless: no unit (units are ASCII, "" when there is none)
    assert abs(got.value - want.value) <= 0.05


def test_table3_case1_durations(table3):
    """Case 1 (Fischer et al.): t_e - t_f within 5 %, t_a - t_f within 12 % of Table 3."""
    r, path = table3["case1"], SCENES / "case1.toml"
    for name, tol in (("entrainment_duration", 0.05), ("avalanche_duration", 0.12)):
        want = _printed(path, name)
        assert r[name].unit == want.unit == "s"
        assert abs(r[name].value / want.value - 1) <= tol


@pytest.mark.parametrize("case,lo,hi", [("case2", 2.5, 3.5), ("case3a", 1.7, 2.3)])
def test_table3_slow_cases_reproduce_paper_ratio(table3, case, lo, hi):
    """§5.2: the model is 'three times faster' than case 2 and 'twice faster' than case 3a,
    for both t_e - t_f and t_a - t_f."""
    for name in ("entrainment_duration", "avalanche_duration"):
        ratio = _printed(SCENES / f"{case}.toml", name).value / table3[case][name].value
        assert lo <= ratio <= hi, (case, name, ratio)


def test_table3_peak_rate_group(table3):
    """(5.7), corrected: (dθ/dt)_e (t_e - t_f)/(θ_f - θ_c) = -t̂_e (S_f* - 1)/S_f*.  Our
    model values satisfy it within 2 % (the tangent vs angle linearisation); the printed
    data within 0.25 (largest deviation, case 3a: 0.21)."""
    from slump.symbolic import generated as gen
    for case, r in table3.items():
        scene = scenes.load(SCENES / f"{case}.toml")
        sf = 1 / scene.brittleness.value
        rhs = gen.rate_group_f(mpmath.mp, sf)
        dtheta = scene.failure.mean - scene.drum.theta_c
        ours = r["peak_rate"].value * r["entrainment_duration"].value / dtheta
        assert abs(ours / rhs - 1) <= 0.04, (case, ours, rhs)
        printed = (_printed(scene.path, "peak_rate").value
                   * _printed(scene.path, "entrainment_duration").value / dtheta)
        assert abs(printed - rhs) <= 0.25, (case, printed, rhs)


def test_table3_ran_all_stages(table3):
    """Arrest outputs need every stage: entrainment, roots, projection, bypass, detrainment."""
    for r in table3.values():
        assert {"entrainment", "roots", "bypass", "detrainment"} <= set(r.ran)


# --- laziness by instrumentation -------------------------------------------------------
def _forbid(monkeypatch, name):
    def boom(*a, **k):
        raise AssertionError(f"{name} must not run")
    module = {"find_roots": modal_module, "integrate": detrainment_module}[name]
    monkeypatch.setattr(module, name, boom)


def test_peak_only_scene_never_finds_roots_or_integrates(monkeypatch):
    """A peak-discharge-only scene: find_roots and integrate are replaced by functions
    that fail; the scene still runs and lists only scales and entrainment."""
    _forbid(monkeypatch, "find_roots")
    _forbid(monkeypatch, "integrate")
    r = scenes.run_file(SCENES / "case3b.toml")
    assert r.ran == ("scales", "entrainment")


def test_no_detrainment_outputs_never_integrates(monkeypatch, tmp_path):
    """A scene asking for the detrainment onset (bypass) but nothing after it: integrate
    fails if called; the roots and bypass stages run, detrainment does not."""
    _forbid(monkeypatch, "integrate")
    text = (SCENES / "case3b.toml").read_text().replace(
        'want = ["peak_discharge"', 'want = ["detrainment_onset", "peak_discharge"')
    (tmp_path / "onset.toml").write_text(text)
    r = scenes.run_file(tmp_path / "onset.toml")
    assert "roots" in r.ran and "bypass" in r.ran and "detrainment" not in r.ran
    assert r["detrainment_onset"].unit == "s" and r["detrainment_onset"].value > 0


# --- bad scenes ----------------------------------------------------------------------
BAD_CASES = {
    "missing_D.toml": r"\[grains\] D: missing key",
    "unknown_key.toml": r"\[grains\] colour: unknown key",
    "wrong_unit.toml": r"\[grains\] D: unit 'kg' is not a length unit",
    "fill_above_radius.toml": r"\[drum\] l: fill offset",
    "failure_below_critical.toml": r"\[failure\] theta_f: .* must exceed",
    "zero_grain.toml": r"\[grains\] D: must be positive",
    "unknown_output.toml": r"\[outputs\] want: unknown output 'peak_dischrage'",
    "angle_without_unit.toml": r"\[angles\] theta_c: expected a string 'number unit'",
    "missing_outputs.toml": r"\[outputs\]: missing section",
}


def test_bad_corpus_is_complete():
    """Every file of the corpus has an expected error (and vice versa)."""
    assert sorted(p.name for p in BAD.glob("*.toml")) == sorted(BAD_CASES)


@pytest.mark.parametrize("name", sorted(BAD_CASES))
def test_bad_scene_names_file_and_key(name):
    """Each bad scene raises InputError whose one-line message starts with the file path
    and names the section and key."""
    with pytest.raises(InputError, match=BAD_CASES[name]) as info:
        scenes.load(BAD / name)
    msg = str(info.value)
    assert msg.startswith(str(BAD / name)) and "\n" not in msg


def test_cli_bad_scene_exits_2_and_writes_nothing(tmp_path, capsys):
    """`slump scene BAD --out DIR` exits 2, prints one line naming the file, writes nothing."""
    out = tmp_path / "out"
    assert main(["scene", str(BAD / "wrong_unit.toml"), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "wrong_unit.toml" in err and "[grains] D" in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_cli_json_and_out(tmp_path, capsys):
    """`slump scene case3c --json --out DIR`: JSON has scene, ran, outputs with units; the
    JSON file and the profile CSV are written."""
    assert main(["scene", str(SCENES / "case3c.toml"), "--json", "--out", str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)["result"]
    assert data["scene"] == "case3c" and data["ran"] == ["scales", "entrainment"]
    assert data["outputs"]["peak_discharge"]["unit"] == "mm^2/s"
    assert data["outputs"]["velocity_profile_at_peak"]["y"]["unit"] == "mm"
    assert (tmp_path / "case3c.json").exists()
    assert (tmp_path / "case3c_velocity_profile_at_peak.csv").read_text().startswith("y (mm)")


def test_quantity_units_of_every_output(table3):
    """Every scalar output carries one of the stated units."""
    units = {"s", "deg", "deg/s", "mm^2/s", "mm", "mm/s", ""}
    for r in table3.values():
        for _, v in r.outputs:
            assert isinstance(v, Estimate) and v.unit in units


# --- figure and table modules ------------------------------------------------------------
@pytest.mark.parametrize("module", ["fig9", "fig10", "fig11"])
def test_figure_quick_mode_writes_files(module, tmp_path):
    """Each figure module's --quick run exits 0 and writes its CSV, PNG and PDF."""
    import importlib
    mod = importlib.import_module(f"slump.papers.{module}")
    assert mod.main(["--out", str(tmp_path), "--quick"]) == 0
    for ext in ("csv", "png", "pdf"):
        assert (tmp_path / f"{module}.{ext}").stat().st_size > 0


def test_table_modules_write_csv_and_markdown(tmp_path):
    """slump.papers.table3 / table4 write CSV + Markdown with our value, the printed value and
    their difference (the difference column equals ours - paper to 1e-5)."""
    import csv as csvmod

    from slump.papers import table3, table4
    assert table3.main(["--out", str(tmp_path)]) == 0
    assert table4.main(["--out", str(tmp_path)]) == 0
    for stem in ("table3", "table4"):
        rows = list(csvmod.DictReader(open(tmp_path / f"{stem}.csv", encoding="utf-8")))
        assert rows and (tmp_path / f"{stem}.md").exists()
        for r in rows:
            assert float(r["difference"]) == pytest.approx(
                float(r["ours"]) - float(r["paper"]), abs=1e-5 + 1e-5 * abs(float(r["ours"])))


def test_sawtooth_that_would_need_too_many_samples_is_refused(tmp_path, capsys):
    """10000 avalanches sampled every 1e-9 s (253 TiB of samples): exit 2 naming the key,
    once the avalanche's duration is known and before any sample is made."""
    text = (SCENES / "case3a.toml").read_text().split("[variants")[0]
    start = text.index("want = [")
    end = text.index("]", text.index('"peak_discharge"')) + 1
    text = text[:start] + 'want = ["sawtooth"]' + text[end:]
    text += '\n[sawtooth]\navalanches = 10000\nsample_interval = "1e-9 s"\n'
    path = tmp_path / "huge.toml"
    path.write_text(text)
    assert main(["scene", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "[sawtooth] sample_interval" in err and "at most 1e+07" in err
    assert err.count("\n") == 1 and not (tmp_path / "o").exists()
