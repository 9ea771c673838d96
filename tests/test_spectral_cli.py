"""``slump reference``, ``verify`` and ``compare`` on the spectral solver, and the convergence
study of ``compare`` with several files.

The study is tested with a small independent solver written here: the bypass stage (3.18)–
(3.21) by explicit Euler in time and central differences on a uniform grid in ζ = η^{3/2}
(one-sided at ζ = 0, where the equation degenerates to u_t = S + (3/2) h^{-3/2} u_ζ), with
product-trapezoid quadrature of ∫u dη = (2/3)∫u ζ^{-1/3} dζ and Δt ∝ Δζ².  Its error is
O(Δζ²) + O(Δt) = O(Δζ²): order 2 in the spacing Δζ = 1/N (measured 1.98, 1.99 on N = 16, 32,
64), which ``compare`` must recover to ±0.1 from three resolutions.
"""

import csv
import json
import math

import jsonschema
import numpy as np
import pytest
from slump.series.app.cli import main
from slump.series.app.output import schema
from slump.series.model.avalanche import Avalanche

SMALL = ["--nodes", "16", "--tol", "1e-8", "--quiet"]


def bypass_fd(te, he, times, n, courant=0.2):
    """(t, S, q) at ``times`` (after t_e*) of the explicit scheme of the module docstring."""
    z = np.linspace(0.0, 1.0, n + 1)
    dz, H = 1.0 / n, he**1.5
    u, S = (2.0 / 3.0) * H * (1.0 - z), 1.0
    W = np.zeros(n + 1)
    for j in range(n):
        a, b = z[j], z[j + 1]
        m0, m1 = 1.5 * (b ** (2 / 3) - a ** (2 / 3)), 0.6 * (b ** (5 / 3) - a ** (5 / 3))
        W[j] += (b * m0 - m1) / dz
        W[j + 1] += (m1 - a * m0) / dz
    W *= 2.0 / 3.0
    t, out = te, []
    for target in times:
        steps = max(1, math.ceil((target - t) / (courant * dz * dz * H / 2.25)))
        dt = (target - t) / steps
        for _ in range(steps):
            L = np.empty(n + 1)
            L[1:-1] = (2.25 * z[1:-1] * (u[2:] - 2 * u[1:-1] + u[:-2]) / dz**2
                       + 1.5 * (u[2:] - u[:-2]) / (2 * dz))
            L[0], L[-1] = 1.5 * (-3 * u[0] + 4 * u[1] - u[2]) / (2 * dz), 0.0
            dS = -8 * he * (W @ u)
            u, S = u + dt * (S + L / H), S + dt * dS
            u[-1] = 0.0
        t = target
        out.append((target, S, he * (W @ u)))
    return out


@pytest.fixture(scope="module")
def fd_files(tmp_path_factory):
    """Series files of the explicit solver at N = 16, 32, 64, resolution column 1/N."""
    av = Avalanche(3, dps=20)
    te, he = float(av.te.value), float(av.he.value)
    times = [float(x) for x in np.round(te + 0.05 * np.arange(1, 11), 6)]
    out = tmp_path_factory.mktemp("fd")
    paths = []
    for n in (16, 32, 64):
        path = out / f"fd{n}.csv"
        with open(path, "w", newline="", encoding="utf-8") as fh:
            writer = csv.writer(fh)
            writer.writerow(["t", "S", "q", "resolution"])
            for t, S, q in bypass_fd(te, he, times, n):
                writer.writerow([repr(t), repr(float(S)), repr(float(q)), repr(1.0 / n)])
        paths.append(path)
    return paths


def _json(capsys, argv, code=0):
    assert main(argv) == code
    return json.loads(capsys.readouterr().out)


def test_compare_recovers_the_order_of_an_independent_solver(fd_files, tmp_path, capsys):
    """Observed order 2 ± 0.1 for S and q between both pairs and from the files alone;
    the data look asymptotic; Roache's GCI covers the finest file's actual error and the
    Richardson extrapolation is at least 10x closer to the reference than the finest file;
    the JSON validates and the plot is written."""
    plot = tmp_path / "orders.png"
    out = _json(capsys, ["compare", *map(str, fd_files), "--sf", "3", *SMALL, "--json",
                         "--plot", str(plot)])
    jsonschema.Draft202012Validator(schema()).validate(out)
    result = out["result"]
    assert result["asymptotic"] is True and plot.stat().st_size > 0
    assert [f["resolution"] for f in result["files"]] == ["0.0625", "0.03125", "0.015625"]
    for var in result["variables"]:
        for pair in var["orders"]:
            for norm in ("L1", "L2", "Linf"):
                assert abs(float(pair[norm]) - 2) <= 0.1, (var["name"], pair)
        assert abs(float(var["richardson_order"]) - 2) <= 0.1
        assert float(var["gci"]) >= float(var["finest_error"])
        assert float(var["richardson_norms"]["Linf"]) <= 0.1 * float(var["finest_error"])


def test_compare_takes_resolutions_from_the_flag(fd_files, tmp_path, capsys):
    """Without the column, --resolutions gives the spacings; two files give orders but are
    not called asymptotic (one order cannot be checked)."""
    stripped = []
    for path in fd_files[1:]:
        rows = list(csv.reader(open(path, encoding="utf-8")))
        new = tmp_path / path.name
        with open(new, "w", newline="", encoding="utf-8") as fh:
            csv.writer(fh).writerows([r[:-1] for r in rows])
        stripped.append(str(new))
    out = _json(capsys, ["compare", *stripped, "--sf", "3", *SMALL, "--json",
                         "--resolutions", "0.03125,0.015625"])
    var = out["result"]["variables"][0]
    assert abs(float(var["orders"][0]["L2"]) - 2) <= 0.1
    assert out["result"]["asymptotic"] is False
    assert any("fewer than three" in r for r in var["reasons"])


@pytest.mark.parametrize("extra, fragment", [
    (["--resolutions", "0.1"], "gives 1 values for 3 files"),
    (["--rel-tol", "0.1"], "applies to one file"),
    (["--grid", "16"], "belong(s) to --method bdf2"),
    (["--method", "bdf2", "--nodes", "16"], "belong(s) to --method spectral"),
    (["--method", "bdf2", "--dps", "25"], "works in IEEE double"),
])
def test_bad_study_arguments_exit_2(fd_files, extra, fragment, capsys):
    assert main(["compare", *map(str, fd_files), "--sf", "3", "--quiet", *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and fragment in err, err


def test_same_resolution_twice_exits_2(fd_files, capsys):
    assert main(["compare", str(fd_files[0]), str(fd_files[0]), "--sf", "3", "--quiet"]) == 2
    assert "same resolution" in capsys.readouterr().err


def test_spectral_reference_round_trip(tmp_path, capsys):
    """The spectral reference set (its --json validates) compares with itself to zero; a
    perturbed S is flagged; the sidecar names the method and its three resolutions."""
    out = tmp_path / "ref"
    record = _json(capsys, ["reference", "--sf", "2.2", "--out", str(out), "--samples", "21",
                            *SMALL, "--json"])
    jsonschema.Draft202012Validator(schema()).validate(record)
    series = out / "sf2.2_series.csv"
    assert main(["compare", str(series), "--sf", "2.2", *SMALL]) == 0
    meta = json.loads((out / "sf2.2.json").read_text(encoding="utf-8"))
    assert meta["method"]["name"] == "spectral" and len(meta["method"]["resolutions"]) == 3
    rows = list(csv.reader(open(series, encoding="utf-8")))
    header = rows[0]
    rows[6][header.index("S")] = repr(float(rows[6][header.index("S")]) + 1e-6)
    bad = tmp_path / "bad.csv"
    with open(bad, "w", newline="", encoding="utf-8") as fh:
        csv.writer(fh).writerows(rows)
    assert main(["compare", str(bad), "--sf", "2.2", *SMALL]) == 1


def test_multiple_precision_reference_prints_its_digits(tmp_path):
    """With --dps 20 the CSV values carry more digits than a double, each with an error
    bar below 1e-16 in the bypass stage (printed by the enclosure rule)."""
    out = tmp_path / "ref"
    assert main(["reference", "--sf", "3", "--out", str(out), "--samples", "9", "--dps", "20",
                 "--nodes", "24", "--tol", "1e-12", "--quiet", "--at", "0.9"]) == 0
    rows = list(csv.DictReader(open(out / "sf3_series.csv", encoding="utf-8")))
    bypass = [r for r in rows if r["stage"] == "bypass"]
    assert bypass
    for r in bypass:
        assert len(r["S"].lstrip("-").replace(".", "").lstrip("0")) > 17, r["S"]
        assert float(r["S_error"]) < 1e-16


def test_verify_spectral_json_validates(capsys):
    """Entrainment and bypass milestones within their error bars; the closure error of t_a*
    beyond them."""
    out = _json(capsys, ["verify", "--sf", "2.2", *SMALL, "--json"])
    jsonschema.Draft202012Validator(schema()).validate(out)
    by = {m["name"]: m for m in out["result"]["milestones"]}
    for name in ("te", "qe", "he", "td", "Sd", "qd"):
        assert by[name]["within_error"] is True, by[name]
    assert by["ta"]["within_error"] is False
    assert "nodes" in out["result"]["resolutions"][0]


# --- the study's formulas on manufactured data ----------------------------------------------
def test_richardson_order_on_manufactured_data():
    """φ(h) = 1 + 3 h^1.7 on h = 0.4, 0.2, 0.05 (unequal ratios 2 and 4): Celik's fixed point
    returns p = 1.7, and the extrapolation with it returns 1 (to rounding)."""
    from slump.series.direct.verification import richardson_order

    h1, h2, h3 = 0.05, 0.2, 0.4
    phi = {h: 1 + 3 * h**1.7 for h in (h1, h2, h3)}
    p = richardson_order(abs(phi[h2] - phi[h1]), abs(phi[h3] - phi[h2]), h2 / h1, h3 / h2)
    assert abs(p - 1.7) < 1e-10
    extrapolated = phi[h1] + (phi[h1] - phi[h2]) / ((h2 / h1) ** p - 1)
    assert abs(extrapolated - 1) < 1e-12


def test_norms_are_trapezoidal_in_time():
    """e = t on [0, 1] sampled unevenly: L1 = 1/2, L2 = (1/3)^(1/2) up to the trapezoid's
    O(Δt²) (exact for L1 on a linear e), L∞ = 1."""
    from slump.series.direct.verification import norms

    t = np.array([0.0, 0.1, 0.35, 0.6, 1.0])
    n = norms(t, t)
    assert abs(n["L1"] - 0.5) < 1e-15 and n["Linf"] == 1.0
    assert abs(n["L2"] - math.sqrt(1 / 3)) < 0.03
