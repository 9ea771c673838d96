"""``slump reference --scene``: the physical-unit files convert back, with the scene's own
scales (2.29)-(2.32) computed independently here, to the dimensionless files; the sidecar
states every unit; bad or inconsistent scene input exits with status 2 and one line."""

import csv
import json
from pathlib import Path

import mpmath
import numpy as np
import pytest
from slump.eigen.estimate import Estimate
from slump.series.app.cli import main
from slump.series.app.output.reference_units import PROFILE_HEADER, SERIES_HEADER
from slump.series.physical import dimensional as dim
from slump.series.physical import scenes

CASE1 = (Path(__file__).resolve().parents[1] / "series" / "physical" / "scenes" / "examples"
         / "case1.toml")
CLI_LADDER = ["--nodes", "16", "--tol", "1e-8", "--quiet", "--samples", "41"]
#: pointwise relative round-trip tolerance (exact zeros, e.g. h at t = 0, must stay exact)
RTOL = 1e-12


def _columns(path):
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0] if k != "stage"}


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("refdim")
    assert main(["reference", "--scene", str(CASE1), "--out", str(out), *CLI_LADDER]) == 0
    stem = "sf2.22222"
    return {"series": _columns(out / f"{stem}_series.csv"),
            "profiles": _columns(out / f"{stem}_profiles.csv"),
            "dim_series": _columns(out / f"{stem}_dimensional.csv"),
            "dim_profiles": _columns(out / f"{stem}_profiles_dimensional.csv"),
            "meta": json.loads((out / f"{stem}.json").read_text()), "out": out}


@pytest.fixture(scope="module")
def case1_scales():
    """Case 1 gives Θ_e = 0.45, so S_f* = 1/Θ_e (§5.1); S_e by (2.37) at the mean θ_f."""
    scene = scenes.load(CASE1)
    with mpmath.workdps(30):
        sf = 1 / mpmath.mpf("0.45")
        Se = dim.slope_scale(scene.failure.mean, scene.drum.theta_c, sf).value
        sc = dim.scales(scene.drum, Se)
    return scene, sc


def _back(values, scale):
    """Dimensional floats -> dimensionless floats by series.physical.dimensional.dimensionless."""
    return np.array([float(dim.dimensionless(Estimate(mpmath.mpf(v), 0, scale.unit),
                                             scale).value) for v in values])


def _slope(theta_deg, scene, Se):
    """S* = (tan θ - tan θ_c)/S_e, (2.22) with (2.32d), in 30 digits."""
    with mpmath.workdps(30):
        tc = mpmath.tan(mpmath.radians(scene.drum.theta_c))
        return np.array([float((mpmath.tan(mpmath.radians(mpmath.mpf(t))) - tc) / Se)
                         for t in theta_deg])


def _close(got, want, slack=0.0):
    """|got - want| <= RTOL |want| + slack (pointwise)."""
    assert np.all(np.isfinite(want))
    bad = np.abs(got - want) > RTOL * np.abs(want) + slack
    assert not bad.any(), (got[bad][:3], want[bad][:3])


#: a dimensional error bar also covers the double rounding of value × scale (a few ulps of
#: the value, see Scales.arrays), so it round-trips to RTOL plus ROUNDING × |value|.
ROUNDING = 8 * np.finfo(float).eps


def test_series_round_trip(written, case1_scales):
    scene, sc = case1_scales
    d, s = written["dim_series"], written["series"]
    with mpmath.workdps(30):
        shear = Estimate(sc.U.value / sc.H.value, 0, "1/s")
    _close(_back(d["t_s"], sc.T), s["t"])
    _close(_slope(d["theta_deg"], scene, sc.Se), s["S"])
    for col, key, scale in (("h", "h_mm", sc.H), ("q", "q_mm2_s", sc.Q),
                            ("gamma_b", "gamma_b_per_s", shear), ("u_s", "u_s_mm_s", sc.U)):
        _close(_back(d[key], scale), s[col])
        err_key = key.replace(col, col + "_error", 1)
        _close(_back(d[err_key], scale), s[col + "_error"], ROUNDING * np.abs(s[col]))


def test_profiles_round_trip(written, case1_scales):
    _, sc = case1_scales
    d, p = written["dim_profiles"], written["profiles"]
    assert len(d["t_s"]) == len(p["t"]) > 0
    for key, col, scale in (("t_s", "t", sc.T), ("y_mm", "y", sc.H), ("u_mm_s", "u", sc.U)):
        _close(_back(d[key], scale), p[col])
    _close(_back(d["u_error_mm_s"], sc.U), p["u_error"], ROUNDING * np.abs(p["u"]))


def test_sidecar_lists_units(written, case1_scales):
    _, sc = case1_scales
    block = written["meta"]["dimensional"]
    assert block["scene"]["file"] == "case1.toml"
    for kind, header in (("series", SERIES_HEADER), ("profiles", PROFILE_HEADER)):
        with open(written["out"] / block["files"][kind], newline="") as fh:
            assert tuple(next(csv.reader(fh))) == header == tuple(block["columns"][kind])
    assert block["columns"]["series"]["q_mm2_s"] == "mm^2/s"
    assert block["columns"]["series"]["gamma_b_per_s"] == "1/s"
    units = {k: v["unit"] for k, v in block["scales"].items()}
    assert units == {"H": "mm", "T": "s", "U": "mm/s", "S_e": "1", "Q": "mm^2/s",
                     "shear_rate": "1/s"}
    assert all(v is None or v["unit"] for v in block["parameters"].values())
    assert block["parameters"]["L"] == {"value": 500.0, "unit": "mm"}
    for key, scale in (("H", sc.H), ("T", sc.T), ("U", sc.U)):
        assert block["scales"][key]["value"] == pytest.approx(float(scale.value), rel=1e-15)
    assert block["scales"]["S_e"]["value"] == pytest.approx(float(sc.Se), rel=1e-15)
    assert block["files"] == {"series": "sf2.22222_dimensional.csv",
                              "profiles": "sf2.22222_profiles_dimensional.csv"}


def test_matching_sf_is_accepted(tmp_path):
    scene = tmp_path / "sf22.toml"
    text = CASE1.read_text().replace("Theta_e = 0.45", "S_f = 2.2")
    scene.write_text(text)
    assert main(["reference", "--scene", str(scene), "--sf", "2.2", "--out", str(tmp_path / "o"),
                 *CLI_LADDER]) == 0
    assert (tmp_path / "o" / "sf2.2_dimensional.csv").exists()


@pytest.mark.parametrize("argv", [
    ["--scene", str(CASE1), "--sf", "2.2"],          # scene gives S_f* = 1/0.45
    ["--scene", "no/such/scene.toml"],
    ["--scene", str(CASE1), "--variant", "nope"],
    ["--variant", "table4", "--sf", "2.2"],
    [],
], ids=["inconsistent-sf", "bad-path", "bad-variant", "variant-without-scene", "neither"])
def test_bad_input_exits_2_with_one_line(argv, tmp_path, capsys):
    out = tmp_path / "o"
    assert main(["reference", *argv, "--out", str(out), *CLI_LADDER]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("slump: error: ")
    if argv[:1] == ["--scene"] and "--sf" in argv:
        assert "--sf 2.2" in err and "2.2222222222222" in err
    assert not out.exists()
