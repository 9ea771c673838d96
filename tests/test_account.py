"""The reproduction account's numerical claims (docs/reproduction.md), each as a test.

Sources of expected values: the printed Tables 1, 2 and 4 (papers.printed); the values
the claims state (S_a*(4.6) = −2.77683 with φ = 1.49; early stopping changes S_a* by
2e-6 … 1.3e-5; C_3 of the constrained least squares), reproduced here by an independent
path where one exists: slump.avalanche (the library's own integrator and projection)
against papers.arrest / papers.modal (written from the paper's equations); the local
arrest law S* − S_a* ∝ (t_a* − t*)^{8/3}; closed forms typed in from the paper.
Default run: about 25 s; the regeneration of the whole account is marked slow.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import slump
from slump.papers import account, account_text, modal
from slump.papers import arrest as arr
from slump.papers.printed import TABLE1, TABLE2

ROOT = Path(__file__).resolve().parents[1]
ROWS = ("2.2", "3.0", "3.8", "4.6")


def paper(sf):
    return slump.avalanche(sf, dps=15, variant="paper")


@pytest.mark.parametrize("variant", ["exact", "paper"])
def test_independent_arrest_reproduces_the_library(variant):
    """papers.arrest (float64 DOP853 in s = ln(ū_d/ū), written from (3.32), (3.36)-(3.37))
    gives the library's t_a*, S_a* from the library's onset to 1e-13."""
    for sf in ROWS:
        av = slump.avalanche(sf, dps=15, variant=variant)
        a = arr.arrest(arr.Start.of(av))
        assert a.ta.value == pytest.approx(float(av.ta.value), abs=1e-13)
        assert a.Sa.value == pytest.approx(float(av.Sa.value), abs=1e-13)
        assert a.ta.error < 1e-11 and a.Sa.error < 1e-11


def test_sa_46_from_rounded_phi():
    """S_a*(4.6): the paper variant prints −2.776; with φ rounded to the printed 1.49 it is
    −2.77683 (prints −2.777, as in Table 2); rounding ψ alone does not do it."""
    start = arr.Start.of(paper("4.6"))
    assert round(arr.arrest(start).Sa.value, 3) == -2.776
    sa = arr.arrest(start.with_(phi=1.49)).Sa.value
    assert sa == pytest.approx(-2.77683, abs=5e-6)
    assert f"{sa:.3f}" == TABLE2["4.6"]["Sa"]
    assert f"{arr.arrest(start.with_(psi=3.29)).Sa.value:.3f}" == "-2.776"


def test_printed_phi_psi_give_all_printed_sa():
    """With both printed φ, ψ, all four printed S_a* are reproduced."""
    for sf in ROWS:
        p = TABLE2[sf]
        start = arr.Start.of(paper(sf)).with_(phi=float(p["phi"]), psi=float(p["psi"]))
        assert f"{arr.arrest(start).Sa.value:.3f}" == p["Sa"]


def test_early_stopping_is_invisible_in_sa():
    """S*(t) − S_a* at t_a* − 0.0045 is 2e-6 … 1.3e-5 (below the printed S_a*'s 5e-4), and
    follows the local arrest law (t_a* − t*)^{8/3}: halving the offset divides it by
    2^{8/3} = 6.35 (within 10 %, the law being asymptotic)."""
    changes = []
    for sf in ROWS:
        a = arr.arrest(arr.Start.of(paper(sf)))
        d1 = a.at_time(a.ta.value - 0.0045)[0] - a.Sa.value
        d2 = a.at_time(a.ta.value - 0.00225)[0] - a.Sa.value
        changes.append(d1)
        assert d1 / d2 == pytest.approx(2 ** (8 / 3), rel=0.1)
    assert 1.5e-6 < min(changes) and max(changes) < 1.5e-5


def test_no_common_stopping_threshold():
    """Each row's printed t_a* is the first crossing of some h*/h_e* threshold (0.07-0.12),
    but the four ranges have no common point."""
    ranges = []
    for sf in ROWS:
        start = arr.Start.of(paper(sf))
        lo, hi = account._interval(arr.arrest(start), "h", start.he, TABLE2[sf]["ta"])
        assert 0.07 < lo < hi < 0.12
        ranges.append((lo, hi))
    assert max(r[0] for r in ranges) > min(r[1] for r in ranges)


def test_fixed_step_integrators_stop_before_arrest():
    """Fixed-step RK4 at a small step lands within one step of the true t_a* and on S_a*."""
    start = arr.Start.of(paper("3.0"))
    a = arr.arrest(start)
    t, S = arr.fixed_step(start, "RK4", 1e-4)
    assert 0 <= a.ta.value - t < 1e-3
    assert S == pytest.approx(a.Sa.value, abs=1e-5)


# --- C_3 ----------------------------------------------------------------------------------
def test_modal_sums_match_the_library():
    """papers.modal (the paper's (3.22), (3.26), (3.35) on slump.roots, quadrature for φ, ψ)
    gives the library's S_d*, q_d*, φ, ψ (closed-form Gram entries) at t_d*."""
    av = slump.avalanche("3.0", dps=15)
    tau = av.td.value - av.te.value
    m = modal.modes("3.0", 16)
    assert float(modal.slope(m, tau)) == pytest.approx(float(av.Sd.value), abs=1e-14)
    assert float(modal.discharge(m, tau)) == pytest.approx(float(av.qd.value), abs=1e-14)
    phi, psi = modal.shape_factors(m, tau)
    assert float(phi) == pytest.approx(float(av.phi.value), abs=1e-12)
    assert float(psi) == pytest.approx(float(av.psi.value), abs=1e-12)


def test_least_squares_moves_c3_away_from_printed():
    """Least squares on u* with ΣC_n = 1 (N = 3) moves C_3(4.6) from the exact −0.042787
    towards zero (−0.042757), away from the printed −0.0431; with N = 8 it is the exact
    C_3 to 1e-8 (the biorthogonal projection is the N → ∞ limit of least squares)."""
    exact = float(modal.modes("4.6", 3).C[2].real)
    assert exact == pytest.approx(-0.042787, abs=1e-6)
    ls3 = modal.least_squares(modal.modes("4.6", 3))
    assert float(ls3.C[2].real) == pytest.approx(-0.042757, abs=1e-6)
    assert float(sum(ls3.C).real) == pytest.approx(1, abs=1e-25)
    printed = float(TABLE1["4.6"]["C3"])
    assert (float(ls3.C[2].real) - exact) * (printed - exact) < 0
    ls8 = modal.least_squares(modal.modes("4.6", 8))
    assert float(ls8.C[2].real) == pytest.approx(exact, abs=1e-8)


def test_collocation_interpolates_the_initial_profile():
    """A collocation fit reproduces u_0 = (2/3)h^{3/2}(1 − η^{3/2}) (3.21b) at its depths
    and ΣC_n = 1."""
    m = modal.modes("3.0", 3)
    ctx = m.context()
    etas = (ctx.mpf("0.2"), ctx.mpf("0.7"))
    fit = modal.collocation(m, etas)
    assert abs(sum(fit.C) - 1) < 1e-25
    for eta in etas:
        assert abs(modal.profile(fit, eta, 0) - modal.initial_profile(ctx, eta, m.he)) < 1e-25


# --- slips, Table 4 -------------------------------------------------------------------------
def test_slip_checks():
    """(3.12) with (S_f* − 1)^{1/4} gives (3.16)'s t_e*; with S_f*^{1/4} it does not;
    (3.14) needs the factor x: G_1(1/2) = asin(1/2)."""
    r = account.slips()
    assert r["te_corrected_312"] == pytest.approx(r["te_api"], rel=1e-14)
    assert r["te_printed_312"] == pytest.approx(r["te_api"] * (2 / 3) ** 0.25, rel=1e-14)
    assert r["G1_corrected"] == pytest.approx(math.asin(0.5), rel=1e-15)
    assert r["hat_S_at_failure_printed"] == pytest.approx(2 / 3)


def test_table4_inversions():
    """θ_f from the printed q_e: with g = 9.8 all three round as printed; with 9.81 case 3b
    does not, and needs q_e ≥ 2670.77 mm²/s."""
    r = account.table4_inversion()
    assert all(x["g = 9.8"]["ok"] for x in r.values())
    assert [c for c, x in r.items() if not x["g = 9.81"]["ok"]] == ["case3b"]
    assert r["case3b"]["g = 9.81"]["qe_range"][0] == pytest.approx(2670.77, abs=0.01)


def test_truncation_detection():
    assert account._truncated("0.4359543495", "0.4359")
    assert not account._truncated("0.5095162701", "0.5096")


# --- the documents ----------------------------------------------------------------------------
def test_readme_section_lists_the_status_lines(tmp_path, capsys):
    """The main job prints one line per module and nothing else; the lines it prints for
    the table modules (without run times) are the ones quoted in the committed README
    section docs/readme_reproduction_section.md."""
    from slump.papers import __main__ as job

    assert job.main(["--out", str(tmp_path), "--only", "table1", "table5"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert len(lines) == 2
    quoted = (ROOT / "docs" / "readme_reproduction_section.md").read_text(encoding="utf-8")
    for line in lines:
        name, rest = line.split(maxsplit=1)
        assert rest.rstrip().endswith(" s)")
        assert line.rsplit("  (", 1)[0] in quoted
    assert (tmp_path / "logs" / "table1.log").read_text().startswith(str(tmp_path))


def test_render_from_json_roundtrip():
    """account_text renders the committed numbers: docs/reproduction.md and the README
    section (with the status lines it quotes) are exactly what rendering the committed
    docs/account.json gives."""
    data = json.loads((ROOT / "docs" / "account.json").read_text(encoding="utf-8"))
    text = account_text.documents(data)["reproduction"]
    assert text == (ROOT / "docs" / "reproduction.md").read_text(encoding="utf-8")
    readme = (ROOT / "docs" / "readme_reproduction_section.md").read_text(encoding="utf-8")
    block = readme.split("```\n")[2]  # the status lines between the second pair of fences
    assert account_text.readme_section(data, block.rstrip("\n").split("\n")) == readme


@pytest.mark.slow
def test_main_job_reproduces_the_committed_documents(tmp_path):
    """The full main job writes the account and README section committed in docs/ (the
    numbers are recomputed; about 4 minutes)."""
    from slump.papers import __main__ as job

    assert job.main(["--out", str(tmp_path)]) == 0
    for name in ("reproduction.md", "readme_reproduction_section.md"):
        assert (tmp_path / name).read_text(encoding="utf-8") == \
            (ROOT / "docs" / name).read_text(encoding="utf-8")
    got = json.loads((tmp_path / "account.json").read_text(encoding="utf-8"))
    want = json.loads((ROOT / "docs" / "account.json").read_text(encoding="utf-8"))
    assert _close(got, want)


def _close(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_close(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(_close(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float):
        return bool(np.isclose(a, b, rtol=1e-9, atol=1e-12))
    return a == b
