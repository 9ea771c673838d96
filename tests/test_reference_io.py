"""Reference files: CSV + JSON sidecar round trip through compare with zero error; a perturbed
file is flagged; the CLI commands exit with the documented statuses."""

import csv
import json

import numpy as np
import pytest
from slump.eigen.errors import InputError
from slump.series.cli import main
from slump.series.direct.compare import compare_series
from slump.series.direct.reference import compute_reference, read_series, write_reference
from slump.series.direct.solver import Resolution
from slump.series.direct.summary import ladder

LADDER = ladder(Resolution(16, 0.04), 3)
CLI_LADDER = ["--method", "bdf2", "--grid", "16", "--levels", "3", "--quiet"]


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    out = tmp_path_factory.mktemp("ref")
    ref = compute_reference(2.2, LADDER, times=np.linspace(0.0, 1.9, 39))
    return ref, write_reference(ref, out)


def test_round_trip_is_exact(written):
    _, (series, _, _) = written
    report = compare_series(series, 2.2, LADDER)
    assert report.count == 39 and not report.flagged
    assert all(c.max_abs == 0.0 and c.rms == 0.0 for c in report.columns)


def _perturb(src, dst, column, row, factor):
    with open(src, newline="") as fh:
        rows = list(csv.reader(fh))
    header = rows[0]
    j, e = header.index(column), header.index(column + "_err")
    err = float(rows[row][e])
    rows[row][j] = repr(float(rows[row][j]) + factor * max(err, 1e-9))
    with open(dst, "w", newline="") as fh:
        csv.writer(fh).writerows(rows)


def test_perturbed_file_is_flagged(written, tmp_path):
    """q at one time moved by 10 of its own error bars (at least 1e-8): flagged;
    the other columns are untouched and pass."""
    _, (series, _, _) = written
    bad = tmp_path / "bad.csv"
    _perturb(series, bad, "q", 20, 10.0)
    report = compare_series(bad, 2.2, LADDER)
    flagged = {c.name for c in report.columns if c.flagged}
    assert flagged == {"q"}


def test_sidecar_describes_files(written):
    ref, (series, profiles, sidecar) = written
    meta = json.loads(sidecar.read_text())
    assert meta["parameters"] == {"sf": 2.2}
    assert meta["files"] == {"series": series.name, "profiles": profiles.name}
    for key in ("model", "method", "precision", "versions", "error_bars", "columns"):
        assert meta[key]
    assert meta["milestones"]["te"]["value"] == ref.milestones.te.value
    assert len(meta["method"]["resolutions"]) == 3
    with open(profiles, newline="") as fh:
        assert next(csv.reader(fh)) == ["t", "y", "u", "u_err"]


def test_profiles_vanish_below_the_base(written):
    ref, _ = written
    prof = ref.profiles
    te_row = int(np.argmin(np.abs(prof.t - ref.milestones.te.value)))
    below = prof.y > 1.001 * ref.milestones.he.value
    assert np.all(prof.u[te_row, below] == 0.0)
    assert np.all(prof.u[te_row, ~below][:-1] > 0.0)


def test_read_series_rejects_foreign_files(tmp_path):
    bad = tmp_path / "x.csv"
    bad.write_text("time,speed\n0,1\n")
    with pytest.raises(InputError):
        read_series(bad)


def test_cli_reference_compare_and_verify(tmp_path, capsys):
    out = tmp_path / "ref"
    assert main(["reference", "--sf", "2.2", "--out", str(out), "--samples", "21",
                 *CLI_LADDER]) == 0
    series = out / "sf2.2_series.csv"
    assert main(["compare", str(series), "--sf", "2.2", *CLI_LADDER]) == 0
    _perturb(series, tmp_path / "bad.csv", "S", 5, 10.0)
    assert main(["compare", str(tmp_path / "bad.csv"), "--sf", "2.2", *CLI_LADDER]) == 1
    capsys.readouterr()
    assert main(["verify", "--sf", "2.2", "--json", *CLI_LADDER]) == 0
    record = json.loads(capsys.readouterr().out)["result"]
    for key in ("sf", "method", "resolutions", "milestones"):
        assert key in record
    by_name = {m["name"]: m for m in record["milestones"]}
    for key in ("te", "qe", "he", "td", "Sd", "ta", "Sa"):
        assert {"direct", "semi_analytic", "difference", "within_error"} <= set(by_name[key])
    assert by_name["td"]["within_error"] is True


def test_cli_bad_sf_exits_2(capsys):
    assert main(["verify", "--sf", "0.5", "--quiet"]) == 2
    assert capsys.readouterr().err.count("\n") == 1
