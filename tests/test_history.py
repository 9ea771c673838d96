"""Inclination-history processing (§5.1) recovers known parameters from synthetic
sawtooth histories made by the sawtooth scene.

Synthetic data: case 3a conditions (L = 118 mm, D = 2.5 mm, θ_c = 26.2 deg, Θ_e = 0.37,
Ω = 3 deg/s), 30 avalanches with θ_f ~ N(29.3, 1.4) deg, sampled every 5 ms with
Gaussian noise of 0.02 deg (seed 5).  Known parameters: θ_c and S_f* = 1/Θ_e (inputs);
Θ_a = S_a*(S_f*)/S_f* and t_e* T, t_a* T from the model (the scene's own outputs).

Stated error bars: |estimate - truth| ≤ 3 standard errors + a systematic allowance
measured on the noise-free history and attributed as follows: θ_c 0.02 deg and Θ_a
0.01 (smoothing of the failure/arrest corners), Θ_e 0.03 (the local cubic around the
extremal rate and the smoothed failure corner; measured -0.02), durations 5 % and 7 %
(corners found by maxima and minima of the smoothed signal; measured -4 % and -5 %).
"""

from pathlib import Path

import numpy as np
import pytest
from slump.eigen.errors import InputError
from slump.series.app.cli import main
from slump.series.app.output.history import read_csv
from slump.series.app.output.scenes import write as write_scene
from slump.series.physical import history, scenes

SCENES = Path(__file__).resolve().parents[1] / "series" / "physical" / "scenes" / "examples"
TRUE_THETA_C, TRUE_THETA_E = 26.2, 0.37


def _sawtooth_scene(tmp, noise):
    text = (SCENES / "case3a.toml").read_text().split("[variants")[0]
    start = text.index("want = [")
    end = text.index("]", text.index('"peak_discharge"')) + 1
    text = text[:start] + 'want = ["sawtooth", "arrest_correlation", "durations"]' + text[end:]
    text += ("\n[sawtooth]\navalanches = 30\nsample_interval = \"0.005 s\"\n"
             f"noise = \"{noise} deg\"\nseed = 5\n")
    path = tmp / f"saw_{noise}.toml"
    path.write_text(text)
    return scenes.run_file(path)


@pytest.fixture(scope="module")
def noisy(tmp_path_factory):
    return _sawtooth_scene(tmp_path_factory.mktemp("saw"), "0.02")


@pytest.fixture(scope="module")
def analysis(noisy):
    """The fits in tan θ space, in which the model's correlations are exactly linear (the
    truths below are the model's); the paper's angle space is the default (tested below)."""
    h = noisy["sawtooth"]["history"]
    return history.analyse(h.column("t"), h.column("theta"), space="tangent")


def _within(est, truth, systematic):
    assert abs(est.value - truth) <= 3 * est.error + systematic, (est, truth)


def test_sawtooth_ran_rotation_distribution_and_noise(noisy):
    """The sawtooth lists the effects it used, after the solver stages."""
    assert noisy.ran[-3:] == ("rotation", "failure_distribution", "noise")
    assert "detrainment" in noisy.ran


def test_all_events_found(noisy, analysis):
    """Every avalanche of the record is segmented, failure times within 30 ms of truth."""
    tf = noisy["sawtooth"]["events"].column("t_f")
    got = np.array([e.t_f for e in analysis.events])
    assert got.size == tf.size
    assert np.max(np.abs(got - tf)) < 0.03


def test_recovers_critical_angle(analysis):
    """θ_c = θ_n (5.4) within 3 SE + 0.02 deg."""
    assert analysis.theta_c.unit == "deg"
    _within(analysis.theta_c, TRUE_THETA_C, 0.02)


def test_recovers_arrest_correlation(noisy, analysis):
    """Θ_a (5.3) within 3 SE + 0.01 of the model's S_a*/S_f* (5.8)."""
    _within(analysis.Theta_a, float(noisy["arrest_correlation"].value), 0.01)


def test_recovers_erosion_correlation_and_brittleness(analysis):
    """Θ_e (5.5) within 3 SE + 0.03 of 0.37; S_f* = 1/Θ_e within the propagated bound."""
    _within(analysis.Theta_e, TRUE_THETA_E, 0.03)
    _within(analysis.S_f, 1 / TRUE_THETA_E, 0.03 / TRUE_THETA_E**2)


def test_recovers_durations(noisy, analysis):
    """t_e - t_f within 3 SE + 5 % and t_a - t_f within 3 SE + 7 % of the model (s)."""
    for name, rel in (("entrainment_duration", 0.05), ("avalanche_duration", 0.07)):
        truth = float(noisy[name].value)
        _within(getattr(analysis, name), truth, rel * truth)


def test_master_curve_runs_from_one_to_zero(analysis):
    """Φ (5.1) peaks near 1 (failure) and dips near 0 (arrest), within 0.1 (events with
    different t_m - t_f are averaged), crossing 1/2 at τ = 0 by construction (±0.02)."""
    m = analysis.master
    phi, tau = m.column("Phi"), m.column("tau")
    assert phi.max() == pytest.approx(1, abs=0.1)
    assert phi.min() == pytest.approx(0, abs=0.1)
    assert phi[np.argmin(np.abs(tau))] == pytest.approx(0.5, abs=0.02)
    assert m.column("theta_bar").max() <= analysis.theta_f_mean.value + 0.2


def test_angle_space_fit_is_biased_as_expected(noisy):
    """The paper's angle-linear fit of (5.3) sees the tangent-linear data through
    dθ_a/dθ_f = Θ_a cos²θ_a/cos²θ_f: |Θ_a| larger by ≈ 7 % (cos²25°/cos²29° = 1.074).
    It is the default fit space (the paper's (5.3), (5.5))."""
    h = noisy["sawtooth"]["history"]
    ang = history.analyse(h.column("t"), h.column("theta"))
    assert ang.space == "angle" == history.DEFAULT_SPACE
    ratio = ang.Theta_a.value / float(noisy["arrest_correlation"].value)
    assert 1.03 < ratio < 1.11


def test_cli_analyse(tmp_path, noisy, capsys):
    """`slump analyse FILE --json` reads the CSV the scene writes and reports θ_c in deg."""
    write_scene(noisy, tmp_path)
    csv = next(tmp_path.glob("*_sawtooth_history.csv"))
    assert main(["analyse", str(csv), "--json", "--out", str(tmp_path / "a")]) == 0
    import json
    data = json.loads(capsys.readouterr().out)["result"]
    assert data["events"] == 30 and data["parameters"]["theta_c"]["unit"] == "deg"
    assert data["space"] == "angle"
    assert (tmp_path / "a" / f"{csv.stem}_master.csv").exists()


def test_bad_history_file(tmp_path, capsys):
    """A CSV with the wrong header is an InputError naming the file (CLI exit 2)."""
    p = tmp_path / "bad.csv"
    p.write_text("time,angle\n0,1\n1,2\n")
    with pytest.raises(InputError, match="bad.csv: column 1 must be 't \\(s\\)'"):
        read_csv(p)
    assert main(["analyse", str(p)]) == 2
