"""Reference files: CSV + JSON sidecar round trip through compare with zero error; a perturbed
file is flagged; the CLI commands exit with the documented statuses."""

import csv
import json

import numpy as np
import pytest
from slump.eigen.errors import InputError
from slump.series.app.cli import main
from slump.series.app.output.reference import read_series, write_reference
from slump.series.direct.compare import compare_table
from slump.series.direct.reference import compute_reference, sample_levels
from slump.series.direct.solver import Resolution
from slump.series.direct.summary import ladder, solve_levels

LADDER = ladder(Resolution(16, 0.04), 3)
CLI_LADDER = ["--method", "bdf2", "--grid", "16", "--levels", "3", "--quiet"]


def compare_series(path, sf, resolutions):
    """The file at ``path`` against the direct solution on ``resolutions``."""
    table = read_series(path)
    return compare_table(table, path, sf, sample_levels(solve_levels(sf, resolutions), table.t))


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
    j, e = header.index(column), header.index(column + "_error")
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
        assert next(csv.reader(fh)) == ["t", "y", "u", "u_error"]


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


def test_netcdf_reference_opens_in_xarray_and_compares(tmp_path, capsys):
    """``slump reference --format both``: the netCDF series holds the CSV's numbers bit for
    bit (CF attributes: units, long_name, the error as ancillary variable), opens with
    ``xarray.open_dataset``, its sidecar checksum is verified, and ``slump compare`` of the
    .nc file against the same ladder finds exactly zero differences (exit 0)."""
    xr = pytest.importorskip("xarray")
    out = tmp_path / "ref"
    assert main(["reference", "--sf", "2.2", "--out", str(out), "--samples", "21",
                 "--format", "both", *CLI_LADDER]) == 0
    nc, csv_path = out / "sf2.2_series.nc", out / "sf2.2_series.csv"
    with xr.open_dataset(nc) as ds:
        assert ds.attrs["Conventions"].startswith("CF-")
        assert ds["S"].attrs["ancillary_variables"] == "S_error"
        assert ds["gamma_b"].attrs["units"] == "1" and "basal shear" in ds["gamma_b"].long_name
        table = read_series(csv_path)
        assert np.array_equal(ds["t"].values, table.t)
        for name, values in zip(table.columns, table.values, strict=True):
            assert np.array_equal(ds[name].values, values), name
    with xr.open_dataset(out / "sf2.2_profiles.nc") as prof:
        assert prof["u"].dims == ("t", "y") and prof["u_error"].attrs["units"] == "1"
    capsys.readouterr()
    assert main(["compare", str(nc), "--sf", "2.2", "--json", *CLI_LADDER]) == 0
    result = json.loads(capsys.readouterr().out)["result"]
    assert result["sidecar"] == "verified" and result["count"] == 21
    assert all(float(c["max_abs"]) == 0.0 for c in result["columns"])


def test_earlier_names_are_read(written, tmp_path):
    """A series file of the previous format (``S_err`` …: only the names changed) reads
    back as today's."""
    _, (series, _, _) = written
    old = tmp_path / "old.csv"
    old.write_text(series.read_text().replace("_error", "_err"))
    a, b = read_series(series), read_series(old)
    assert a.columns == b.columns and all(np.array_equal(x, y) for x, y in zip(a.errors,
                                                                              b.errors))
