"""Figures in --quick mode: files written, documented CSV columns with their provenance and
units, the variant and the quick mark in every caption, and one independent numerical check
each (closed forms typed in from the paper, a second code path, or numerical
differentiation).  Runtime: about 30 s."""

import math

import numpy as np
import pytest
import slump
from slump.papers import (
    fig3,
    fig4,
    fig5,
    fig6,
    fig9,
    fig10,
    fig11,
    fig_root_loci,
    figdata,
    modal,
    plotting,
)
from slump.papers.printed import TABLE3, TABLE4
from slump.series.quantities import names

FIGURES = {"fig3": fig3, "fig4": fig4, "fig5": fig5, "fig6": fig6, "fig9": fig9,
           "fig10": fig10, "fig11": fig11}
#: the columns each module's docstring documents (figs 3-6 name them in COLUMNS).
DOCUMENTED = {
    "fig3": ("sf", "stage", "valid", "t", "S", "q"),
    "fig4": ("panel", "sf", "stage", "curve", "t", "y_over_he", "u_over_ue"),
    "fig5": ("sf", "stage", "t", "h", "gamma_b", "u_s", "S"),
    "fig6": ("sf", "te", "td", "ta", "sf_crit"),
    "fig9": ("sf", "rate_group", "Theta_a", "te", "ta"),
    "fig10": ("curve", "colour", "time", "theta", "rate", "t_norm", "Phi", "rate_norm"),
    "fig11": ("case", "D_mm", "colour", "eta", "y_mm", "u_mm_s", "y", "u"),
}
#: (3.15): t̂_e = √π Γ(3/8)/(2Γ(7/8)).
T_HAT_E = math.sqrt(math.pi) * math.gamma(3 / 8) / (2 * math.gamma(7 / 8))


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """Run every figure once, --quick, each into its own folder; record the printed output
    and the caption (suptitle) of every figure saved."""
    out, captions = {}, {}
    saved = plotting.save

    def recording_save(fig, folder, stem):
        captions[stem] = (fig._suptitle.get_text() if fig._suptitle else "",
                          [t.get_text() for t in fig.texts if t is not fig._suptitle])
        return saved(fig, folder, stem)

    plotting_save = pytest.MonkeyPatch()
    plotting_save.setattr(plotting, "save", recording_save)
    try:
        for name, module in FIGURES.items():
            folder = tmp_path_factory.mktemp(name)
            assert module.main(["--out", str(folder), "--quick"]) == 0
            out[name] = folder
    finally:
        plotting_save.undo()
    return out, captions


def rows_of(folder, name):
    rows = figdata.read_csv(folder / f"{name}.csv")
    return list(rows[0]), rows


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_files_columns_and_caption(outputs, name):
    """Each figure writes CSV, PNG, PDF; its columns are the documented ones; its caption
    says which variant it draws."""
    folders, captions = outputs
    for ext in ("csv", "png", "pdf"):
        path = folders[name] / f"{name}.{ext}"
        assert path.is_file() and path.stat().st_size > 0, path
    header, rows = rows_of(folders[name], name)
    assert tuple(header) == DOCUMENTED[name]
    assert rows
    assert all(col in FIGURES[name].__doc__ for col in header)
    caption, corner = captions[name]
    assert "exact variant" in caption
    assert "exact variant" in FIGURES[name].status(folders[name])
    # a quick run says so in the caption and in the corner of the image
    assert plotting.QUICK_MARK in caption.replace("\n", " ") and corner == [plotting.QUICK_MARK]


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_csv_provenance_and_units(outputs, name):
    """The first line of each figure CSV records the figure, the slump version, the command
    that rewrites it (with --quick), the mode, the variant and every column's units and
    long name: the vocabulary's (series.quantities.names) for the names it holds."""
    folder = outputs[0][name]
    record = figdata.provenance(folder / f"{name}.csv")
    assert record["figure"] == name and record["slump"] == slump.__version__
    assert record["command"] == f"python -m slump.papers.{name} --out {folder} --quick"
    assert record["mode"] == "quick" and record["variant"] == "exact"
    assert list(record["columns"]) == list(DOCUMENTED[name])
    for column, attrs in record["columns"].items():
        assert set(attrs) == {"units", "long_name"} and attrs["long_name"], column
        if column in names.QUANTITIES:
            assert attrs == names.QUANTITIES[column].attrs()
    if name == "fig10":
        assert record["columns"]["time"]["units"] == "s"
        assert record["columns"]["rate"]["units"] == "deg/s"


def test_csv_loads_in_pandas(outputs):
    """``pandas.read_csv(path, comment="#")`` skips the provenance line."""
    pd = pytest.importorskip("pandas")
    frame = pd.read_csv(outputs[0]["fig6"] / "fig6.csv", comment="#")
    assert list(frame.columns) == list(DOCUMENTED["fig6"])
    assert frame["sf"].dtype == float


def test_local_names_cannot_shadow_the_vocabulary():
    """A figure's own column name may not redefine a vocabulary name."""
    with pytest.raises(ValueError, match="vocabulary"):
        figdata.describe(["t"], {"t": ("s", "time")})
    with pytest.raises(KeyError):
        figdata.describe(["no_such_column"])


def test_main_prints_only_paths(tmp_path, capsys):
    """`python -m slump.papers.fig9 --out D` prints the files it wrote and its runtimes,
    never ``None``."""
    assert fig9.main(["--out", str(tmp_path), "--quick"]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert "None" not in printed
    assert [p for p in printed if p.endswith((".csv", ".png", ".pdf"))] == [
        str(tmp_path / f) for f in ("fig9.csv", "fig9_data.csv", "fig9.png", "fig9.pdf")]


def qe_paper(sf):
    """(3.9) as printed: q_e* = (2/5)(5/8)^{5/8}(S_f* - 1)^{5/4}."""
    return 0.4 * (5 / 8) ** (5 / 8) * (sf - 1) ** 1.25


def test_fig3_peak_discharge_is_qe(outputs):
    _, rows = rows_of(outputs[0]["fig3"], "fig3")
    for sf in ("1.4", "2.2", "3.0", "3.8", "4.6"):
        curve = [r for r in rows if r["sf"] == sf and r["valid"] == "1"
                 and r["stage"] in ("entrainment", "bypass", "detrainment")]
        peak = max(curve, key=lambda r: float(r["q"]))
        assert float(peak["q"]) == pytest.approx(qe_paper(float(sf)), rel=1e-12)
        assert float(peak["S"]) == pytest.approx(1, abs=1e-12)  # at S_e* = 1
    # the bypass orbits start at the peak and the overdamped one never detrains
    assert not [r for r in rows if r["sf"] == "1.4" and r["stage"] == "detrainment"]


def test_fig3_continuations_join_the_api(outputs):
    """The entrainment closed forms (figdata) agree with ``slump.avalanche.sample`` on the
    stage, and the bypass series written out from (3.22), (3.26) on ``slump.roots``
    (papers.modal) meets the API's state at t_d*, where its dashed part starts."""
    _, rows = rows_of(outputs[0]["fig3"], "fig3")
    for sf in ("1.4", "3.0"):
        av = slump.avalanche(sf, dps=15)
        entr = [r for r in rows if r["sf"] == sf and r["stage"] == "entrainment"
                and r["valid"] == "1"]
        s = av.sample([float(r["t"]) for r in entr])
        assert np.allclose(s.q, [float(r["q"]) for r in entr], rtol=0, atol=1e-12)
        assert np.allclose(s.S, [float(r["S"]) for r in entr], rtol=0, atol=1e-12)
    for sf in ("2.2", "4.6"):
        av = slump.avalanche(sf, dps=15)
        dashed = [r for r in rows if r["sf"] == sf and r["stage"] == "bypass"
                  and r["valid"] == "0"]
        assert float(dashed[0]["t"]) == pytest.approx(float(av.td.value), abs=1e-14)
        assert float(dashed[0]["S"]) == pytest.approx(float(av.Sd.value), abs=1e-11)
        assert float(dashed[0]["q"]) == pytest.approx(float(av.qd.value), abs=1e-11)


def test_modal_continuation_checks_its_tail():
    """The written-out series refuses a time where 64 modes do not converge."""
    with pytest.raises(slump.CheckFailed):
        modal.continued("3.0", [1e-6])


def test_fig4_bypass_profile_integrates_to_discharge(outputs):
    """∫ u* dη = q*/h_e* (3.26): the profile sum (3.23) against the discharge weights."""
    _, rows = rows_of(outputs[0]["fig4"], "fig4")
    av = figdata.avalanche("1.4")
    he, ue = float(av.he.value), float(av.state_at(av.te.value).u_s.value)
    bypass = [r for r in rows if r["panel"] == "b"]
    for curve in ("1", "3"):
        sel = [r for r in bypass if r["curve"] == curve]
        y = [float(r["y_over_he"]) for r in sel]
        u = [float(r["u_over_ue"]) for r in sel]
        step = y[1] - y[0]
        assert len(y) % 2 == 1 and all(abs(b - a - step) < 1e-12 for a, b in zip(y, y[1:]))
        simpson = step / 3 * (u[0] + u[-1] + 4 * sum(u[1:-1:2]) + 2 * sum(u[2:-1:2]))
        q = float(av.state_at(float(sel[0]["t"])).q.value)
        assert simpson == pytest.approx(q / (he * ue), rel=1e-3)
    # entrainment: the surface reaches u_e* = (2/3)(5/8)^{3/8}(S_f* - 1)^{3/4} at t_e*
    top = max(float(r["u_over_ue"]) for r in rows if r["panel"] == "a")
    ue3 = float(figdata.avalanche("3.0").state_at(figdata.avalanche("3.0").te.value)
                .u_s.value)
    assert top * ue3 == pytest.approx(2 / 3 * (5 / 8) ** (3 / 8) * 2 ** 0.75, rel=1e-12)


def test_fig5_entrainment_lockstep(outputs):
    """γ* = h*^{1/2} (3.1) during entrainment; h* = h_e* (3.7) during bypass."""
    _, rows = rows_of(outputs[0]["fig5"], "fig5")
    entr = [r for r in rows if r["stage"] == "entrainment"]
    assert len(entr) > 4
    for r in entr:
        assert float(r["gamma_b"]) == pytest.approx(math.sqrt(float(r["h"])), rel=1e-12,
                                                  abs=1e-15)
    for sf in ("1.4", "3.0"):
        he = (5 / 8) ** 0.25 * (float(sf) - 1) ** 0.5
        for r in rows:
            if r["sf"] == sf and r["stage"] == "bypass":
                assert float(r["h"]) == pytest.approx(he, rel=1e-12)
    # the underdamped avalanche comes to rest at S_a* = -1.228 (Table 2)
    rest = [r for r in rows if r["sf"] == "3.0" and r["stage"] == "rest"]
    assert float(rest[0]["S"]) == pytest.approx(-1.228, abs=5e-4)


def test_fig6_te_closed_form(outputs):
    _, rows = rows_of(outputs[0]["fig6"], "fig6")
    at3 = next(r for r in rows if float(r["sf"]) == 3)
    te = 0.5 * (5 / 8) ** (3 / 8) * T_HAT_E * 2 ** -0.25  # (3.16)
    assert te == pytest.approx(0.67959904171, rel=1e-10)
    assert float(at3["te"]) == pytest.approx(te, rel=1e-12)
    sc = float(rows[0]["sf_crit"])
    assert sc == pytest.approx(1.4976, abs=1e-4)
    for r in rows:
        sf = float(r["sf"])
        assert 1 < sf <= 5
        if sf < sc:
            assert r["td"] == "" and math.isinf(float(r["ta"]))
        else:
            assert abs(sf - sc) > 1e-3  # quick mode keeps away from critical damping
            assert float(r["te"]) < float(r["td"]) < float(r["ta"])


def test_fig6_refinement_bounds_the_chord_error(monkeypatch):
    """The adaptive grid on manufactured times t_d = 1/(S - 1.5), t_a = t_d + 0.1 S (with
    enough rounds to converge): every interval below the axis top has its midpoint within
    TOL of the chord, i.e. the polyline is within TOL of the curve there."""
    def fake(sf):
        x = float(sf)
        return 0.0, 1 / (x - 1.5), 1 / (x - 1.5) + 0.1 * x
    monkeypatch.setattr(fig6, "times_at", fake)
    monkeypatch.setattr(fig6, "REFINE", 12)
    points = fig6.refine({fig6.key(x): fake(x) for x in (1.6, 2.0, 3.0, 5.0)})
    keys = sorted(points, key=float)
    assert len(keys) > 20
    for a, b in zip(keys, keys[1:]):
        if min(points[a][2], points[b][2]) > fig6.T_MAX:
            continue
        mid = fake((float(a) + float(b)) / 2)
        for i in (1, 2):
            assert abs((points[a][i] + points[b][i]) / 2 - mid[i]) <= fig6.TOL


def test_fig9_data_and_model(outputs):
    """(a) the data point of case 1 is (dθ/dt)_e(t_e - t_f)/(θ_f - θ_c) = -1.8·0.83/1.4
    (Table 3) and the model line is −t̂_e(S_f* − 1)/S_f* (corrected (5.7)); every source
    has its own colour."""
    folder = outputs[0]["fig9"]
    _, model = rows_of(folder, "fig9")
    _, data = rows_of(folder, "fig9_data")
    case1 = next(d for d in data if d["case"] == "case1")
    assert float(case1["rate_group"]) == pytest.approx(-1.8 * 0.83 / 1.4, rel=1e-12)
    assert float(case1["sf"]) == pytest.approx(1 / 0.45, rel=1e-15)
    for r in model:
        sf = float(r["sf"])
        assert float(r["rate_group"]) == pytest.approx(-T_HAT_E * (sf - 1) / sf, rel=1e-12)
    assert len({d["colour"] for d in data}) == len(data) == len(TABLE3)


def test_fig10_rate_is_the_derivative_of_theta(outputs):
    """dθ/dt is 0 at failure, −|dθ/dt|_e at t_e, and agrees with central differences of
    the θ(t) column in the interior of each curve (to the differences' O(Δt²) error)."""
    _, rows = rows_of(outputs[0]["fig10"], "fig10")
    curves = figdata.groups(rows, "curve", ("time", "theta", "rate", "t_norm", "Phi",
                                             "rate_norm"))
    assert len(curves) == 5
    for c in curves.values():
        assert c["rate"][0] == 0 and c["Phi"][0] == 1 and c["Phi"][-1] == pytest.approx(0)
        k = int(np.argmin(c["rate"]))
        assert c["t_norm"][k] == pytest.approx(1, abs=1e-12) and c["rate_norm"][k] == -1
        t, th, rate = c["time"], c["theta"], c["rate"]
        inner = slice(1, len(t) // 3)  # the uniformly sampled entrainment stage
        diff = (th[2:] - th[:-2]) / (t[2:] - t[:-2])
        assert np.allclose(diff[inner], rate[1:-1][inner], rtol=0,
                           atol=0.03 * abs(rate).max())


def test_fig11_scaling(outputs):
    """(b) collapses exactly (common S_f*); in (a) the base of the layer is at
    y = h_e*·H with H = (χ D L cos θ_c)^{1/2} (2.29) and h_e* = (5/8)^{1/4}(S_f* - 1)^{1/2}
    (3.7), typed in."""
    _, rows = rows_of(outputs[0]["fig11"], "fig11")
    by_case = figdata.groups(rows, "case", ("eta", "y_mm", "u_mm_s", "y", "u"))
    ref = by_case["case3a"]
    he = (5 / 8) ** 0.25 * 1.7 ** 0.5
    for case, c in by_case.items():
        assert np.allclose(c["u"], ref["u"], rtol=0, atol=1e-15)
        assert np.allclose(c["y"], ref["y"], rtol=0, atol=1e-15)
        row = TABLE4[case]
        H = math.sqrt(0.95 * float(row["D"]) * float(row["L"])
                      * math.cos(math.radians(float(row["theta_c"]))))
        assert c["y_mm"][-1] == pytest.approx(he * H, rel=1e-12)
        assert c["u_mm_s"][-1] == pytest.approx(0, abs=1e-9)


def test_root_loci_quick(tmp_path):
    """The root loci CSV holds the collision S_c ≈ 1.4976 (the 15-digit value of
    docs/method.md) and three roots per S_f*; it says it is quick and involves no variant."""
    assert fig_root_loci.main(["--out", str(tmp_path), "--quick"]) == 0
    rows = figdata.read_csv(tmp_path / "root_loci.csv")
    crit = next(r for r in rows if r["n"] == "c")
    assert float(crit["sf"]) == pytest.approx(1.4976005746149367, rel=1e-14)
    assert len(rows) == 1 + 3 * 36
    record = figdata.provenance(tmp_path / "root_loci.csv")
    assert record["mode"] == "quick" and record["variant"] is None
    assert record["columns"]["n"] == names.QUANTITIES["n"].attrs()
    for ext in ("png", "pdf"):
        assert (tmp_path / f"root_loci.{ext}").stat().st_size > 0
    assert fig_root_loci.status(tmp_path) == ("roots only; wrote root_loci.csv, root_loci.png, "
                                              "root_loci.pdf")
