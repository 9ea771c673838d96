"""Figures 3-6 in --quick mode: files written, documented CSV columns, one independent
numerical check each (closed forms typed in from the paper, or a second code path)."""

import csv
import math

import mpmath
import pytest
from slump.papers import fig3, fig4, fig5, fig6

FIGURES = {"fig3": fig3, "fig4": fig4, "fig5": fig5, "fig6": fig6}
#: the columns each module's docstring documents.
DOCUMENTED = {
    "fig3": ("S_f", "stage", "valid", "t", "S", "q"),
    "fig4": ("panel", "S_f", "stage", "curve", "t", "y_over_he", "u_over_ue"),
    "fig5": ("S_f", "stage", "t", "h", "gamma", "u_surface", "S"),
    "fig6": ("S_f", "t_e", "t_d", "t_a", "S_c"),
}


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """Run every figure once, --quick, each into its own folder."""
    out = {}
    for name, module in FIGURES.items():
        folder = tmp_path_factory.mktemp(name)
        assert module.main(["--out", str(folder), "--quick"]) == 0
        out[name] = folder
    return out


def rows_of(folder, name):
    with open(folder / f"{name}.csv", newline="", encoding="utf-8") as fh:
        reader = csv.DictReader(fh)
        return reader.fieldnames, list(reader)


@pytest.mark.parametrize("name", sorted(FIGURES))
def test_files_and_columns(outputs, name):
    for ext in ("csv", "png", "pdf"):
        path = outputs[name] / f"{name}.{ext}"
        assert path.is_file() and path.stat().st_size > 0, path
    header, rows = rows_of(outputs[name], name)
    assert tuple(header) == DOCUMENTED[name] == tuple(FIGURES[name].COLUMNS)
    assert rows
    assert all(col in FIGURES[name].__doc__ for col in header)


def qe_paper(sf):
    """(3.9) as printed: q_e* = (2/5)(5/8)^{5/8}(S_f* - 1)^{5/4}."""
    return 0.4 * (5 / 8) ** (5 / 8) * (sf - 1) ** 1.25


def test_fig3_peak_discharge_is_qe(outputs):
    _, rows = rows_of(outputs["fig3"], "fig3")
    for sf in ("1.4", "2.2", "3.0", "3.8", "4.6"):
        curve = [r for r in rows if r["S_f"] == sf and r["valid"] == "1"
                 and r["stage"] in ("entrainment", "bypass", "detrainment")]
        peak = max(curve, key=lambda r: float(r["q"]))
        assert float(peak["q"]) == pytest.approx(qe_paper(float(sf)), rel=1e-12)
        assert float(peak["S"]) == pytest.approx(1, abs=1e-12)  # at S_e* = 1
    # the bypass orbits start at the peak and the overdamped one never detrains
    assert not [r for r in rows if r["S_f"] == "1.4" and r["stage"] == "detrainment"]


def test_fig4_bypass_profile_integrates_to_discharge(outputs):
    """∫ u* dη = q*/h_e* (3.26): the profile sum (3.23) against the discharge weights."""
    _, rows = rows_of(outputs["fig4"], "fig4")
    sol = fig4.solution("1.4")
    bypass = [r for r in rows if r["panel"] == "b"]
    for curve in ("1", "3"):
        sel = [r for r in bypass if r["curve"] == curve]
        y = [float(r["y_over_he"]) for r in sel]
        u = [float(r["u_over_ue"]) for r in sel]
        step = y[1] - y[0]
        assert len(y) % 2 == 1 and all(abs(b - a - step) < 1e-12 for a, b in zip(y, y[1:]))
        simpson = step / 3 * (u[0] + u[-1] + 4 * sum(u[1:-1:2]) + 2 * sum(u[2:-1:2]))
        q = sol.av.state_at(mpmath.mpf(sel[0]["t"])).q.value
        assert simpson == pytest.approx(float(q / (sol.he * sol.ue)), rel=1e-3)
    # entrainment: the surface reaches u_e* = (2/3)(5/8)^{3/8}(S_f* - 1)^{3/4} at t_e*
    ue = 2 / 3 * (5 / 8) ** (3 / 8) * (3 - 1) ** 0.75
    top = max(float(r["u_over_ue"]) for r in rows if r["panel"] == "a")
    assert top * float(fig4.solution("3.0").ue) == pytest.approx(ue, rel=1e-12)


def test_fig5_entrainment_lockstep(outputs):
    """γ* = h*^{1/2} (3.1) during entrainment; h* = h_e* (3.7) during bypass."""
    _, rows = rows_of(outputs["fig5"], "fig5")
    entr = [r for r in rows if r["stage"] == "entrainment"]
    assert len(entr) > 4
    for r in entr:
        assert float(r["gamma"]) == pytest.approx(math.sqrt(float(r["h"])), rel=1e-12,
                                                  abs=1e-15)
    for sf in ("1.4", "3.0"):
        he = (5 / 8) ** 0.25 * (float(sf) - 1) ** 0.5
        for r in rows:
            if r["S_f"] == sf and r["stage"] == "bypass":
                assert float(r["h"]) == pytest.approx(he, rel=1e-12)
    # the underdamped avalanche comes to rest at S_a* = -1.228 (Table 2)
    rest = [r for r in rows if r["S_f"] == "3.0" and r["stage"] == "rest"]
    assert float(rest[0]["S"]) == pytest.approx(-1.228, abs=5e-4)


def test_fig6_te_closed_form(outputs):
    _, rows = rows_of(outputs["fig6"], "fig6")
    at3 = next(r for r in rows if float(r["S_f"]) == 3)
    t_hat = math.sqrt(math.pi) * math.gamma(3 / 8) / (2 * math.gamma(7 / 8))  # (3.15)
    te = 0.5 * (5 / 8) ** (3 / 8) * t_hat * 2 ** -0.25  # (3.16)
    assert te == pytest.approx(0.67959904171, rel=1e-10)
    assert float(at3["t_e"]) == pytest.approx(te, rel=1e-12)
    sc = float(rows[0]["S_c"])
    assert sc == pytest.approx(1.4976, abs=1e-4)
    for r in rows:
        sf = float(r["S_f"])
        assert 1 < sf <= 5
        if sf < sc:
            assert r["t_d"] == "" and math.isinf(float(r["t_a"]))
        else:
            assert abs(sf - sc) > 1e-3  # quick mode keeps away from critical damping
            assert float(r["t_e"]) < float(r["t_d"]) < float(r["t_a"])
