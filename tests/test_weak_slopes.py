"""Weak avalanches, S_f* → 1: ``roots``, ``table`` and ``solve`` read every digit of S_f*.

References: the weak-avalanche closed forms of :mod:`symbolic.weak` (λ_n, C_n, C'_n as
S_f* → 1 from ε = S_f* − 1 and the zeros ζ of F_{2/3}(−ζ); relative errors O(ε⁴), below
1e-100 at every ε used here) and (3.7), (3.9), (3.16) (h_e*, q_e*, t_e*: exact), all
evaluated at 100 digits in a private context; and the run at the other precision.  The rule
checked is the enclosure rule: every printed value ± its printed error (which includes
the rounding of the printed digits) contains the reference — no tolerance beyond it.
"""

import io
import json
from concurrent.futures import ThreadPoolExecutor
from contextlib import redirect_stderr, redirect_stdout

import mpmath
import pytest
import slump
from slump.eigen.enclose import to_fraction
from slump.eigen.errors import CheckFailed, InputError
from slump.eigen.inputs import read_real
from slump.eigen.roots import bessel_zeros
from slump.series.app.cli import main
from slump.symbolic import generated as gen

CTX = mpmath.MPContext()
CTX.dps = 100
#: ε = S_f* − 1 of the weak slopes tested, and the two precisions.
EPSILONS = ("1e-26", "1e-30", "1e-40")
PRECISIONS = (20, 40)
N = 3


def weak(eps):
    """S_f* = 1 + ε as an exact decimal string."""
    k = -int(eps.split("e")[1])
    return "1." + "0" * (k - 1) + eps.split("e")[0]


def zetas(count):
    """The first ``count`` zeros ζ of F_{2/3}(−ζ) at 100 digits (ζ = j²/4, j the zeros of
    J_{−1/3}), by Newton from the float64 zeros; each checked by its residual."""
    out = []
    for j in bessel_zeros(count):
        zeta = CTX.findroot(lambda x: CTX.hyp0f1(CTX.mpf(2) / 3, -x), CTX.mpf(j) ** 2 / 4)
        assert abs(CTX.hyp0f1(CTX.mpf(2) / 3, -zeta)) < CTX.mpf(10) ** -95
        out.append(zeta)
    return out


def closed_forms(eps, n=N):
    """λ_n, C_n, C'_n (n = 1..``n``) and h_e*, t_e*, q_e* at S_f* = 1 + ε, 100 digits."""
    e, sf = CTX.mpf(eps), CTX.convert(read_real(weak(eps)).at(CTX.dps))
    zs = zetas(n - 1)
    return {"lam": [gen.weak_lambda_first(CTX, e)] + [gen.weak_lambda(CTX, z, e) for z in zs],
            "C": [CTX.mpf(gen.weak_C_first(CTX, e))] + [gen.weak_C(CTX, z, e) for z in zs],
            "Cprime": [gen.weak_Cprime_first(CTX, e)] + [gen.weak_Cprime(CTX, z, e) for z in zs],
            "he": gen.he(CTX, sf), "te": gen.te(CTX, sf), "qe": gen.qe(CTX, sf)}


def encloses(value, error, truth):
    """Whether the printed decimal ``value`` ± ``error`` contains ``truth`` (exactly)."""
    return abs(to_fraction(CTX.mpf(value)) - to_fraction(truth)) <= to_fraction(CTX.mpf(error))


def printed_encloses(estimate, truth):
    p = estimate.printed()
    return encloses(p["value"] if "value" in p else p["re"], p["error"], truth)


@pytest.fixture(scope="module")
def roots_runs():
    return {(eps, dps): slump.roots(weak(eps), N, dps=dps)
            for eps in EPSILONS for dps in PRECISIONS}


@pytest.mark.parametrize("eps", EPSILONS)
def test_roots_match_the_closed_forms(roots_runs, eps):
    """slump.roots at 1 + ε, dps 20 and 40: every printed λ_n, C_n, C'_n (n = 1..3) and
    h_e* contains the weak-avalanche closed form, and the dps-20 intervals contain the
    dps-40 values (the 11th digit of h_e* was wrong at 1 + 1e-31 with a claimed 1e-21)."""
    ref = closed_forms(eps)
    for dps in PRECISIONS:
        rs = roots_runs[eps, dps]
        assert printed_encloses(rs.he, ref["he"]), (dps, rs.he)
        for k, mode in enumerate(rs.modes):
            for name in ("lam", "C", "Cprime"):
                est = getattr(mode, name)
                assert printed_encloses(est, ref[name][k]), (dps, mode.n, name, est)
                assert est.error <= 10.0 ** -dps * abs(est.value)
    low, high = roots_runs[eps, 20], roots_runs[eps, 40]
    assert printed_encloses(low.he, high.he.value)
    for a, b in zip(low.modes, high.modes, strict=True):
        for name in ("lam", "C", "Cprime"):
            assert printed_encloses(getattr(a, name), getattr(b, name).value)


@pytest.mark.parametrize("eps", ("1e-26", "1e-40"))
def test_certified_roots_hold_the_closed_forms(roots_runs, eps):
    """slump.roots(certify=True) at 1 + ε, dps 20: every proven ball of λ_n, C_n, C'_n and
    h_e* (printed value ± proven radius) contains the weak-avalanche closed form and meets
    the dps-40 interval.  (The ball of S_f* at the working precision used to leave S_f* − 1 no bits,
    so the Krawczyk test failed with a reason that was not true.)"""
    ref, high = closed_forms(eps), roots_runs[eps, 40]
    rs = slump.roots(weak(eps), N, dps=20, certify=True)
    assert rs.count_proven
    pairs = [(rs.he, high.he, ref["he"], "he")] + [
        (getattr(mode, name), getattr(other, name), ref[name][k], (mode.n, name))
        for k, (mode, other) in enumerate(zip(rs.modes, high.modes, strict=True))
        for name in ("lam", "C", "Cprime")]
    for proven, estimate, truth, what in pairs:
        assert printed_encloses(proven, truth), what
        assert abs(proven.value - estimate.value) <= proven.error + estimate.error, what


@pytest.mark.parametrize("eps", EPSILONS)
@pytest.mark.parametrize("dps", PRECISIONS)
def test_table_matches_roots_and_closed_forms(roots_runs, eps, dps):
    """slump.table on the grid 1 + ε, 1 + 2ε (a cold start and one continuation step with
    a step of ε): every printed λ, C, C' contains the closed form at its grid value, and at
    1 + ε the value slump.roots gives at the same dps."""
    double = f"2e{eps.split('e')[1]}"
    with ThreadPoolExecutor(1) as pool:
        rows = slump.table(weak(eps), weak(double), 2, N, dps=dps, executor=pool)
    assert [r["sf"] for r in rows[::N]] == [weak(eps), weak(double)]
    refs = {weak(eps): closed_forms(eps), weak(double): closed_forms(double)}
    rs = roots_runs[eps, dps]
    for row in rows:
        k, ref = int(row["n"]) - 1, refs[row["sf"]]
        for name, column in (("lam", "lambda"), ("C", "C"), ("Cprime", "Cprime")):
            assert row[f"{column}_im"].strip("-0.") == ""
            assert encloses(row[f"{column}_re"], row[f"{column}_error"], ref[name][k]), (
                row["sf"], k + 1, name)
            if row["sf"] == weak(eps):
                est = getattr(rs.modes[k], name)
                assert encloses(row[f"{column}_re"], row[f"{column}_error"], est.value)


@pytest.mark.parametrize("eps", EPSILONS)
def test_solve_matches_roots_and_closed_forms(roots_runs, eps):
    """slump.avalanche (what ``slump solve`` prints) at 1 + ε, dps 20 and 40: overdamped,
    h_e*, t_e*, q_e* contain (3.7), (3.16), (3.9), its h_e* and that of slump.roots meet,
    t_a* = inf; the dps-20 intervals contain the dps-40 values."""
    ref = closed_forms(eps, 1)
    runs = {dps: slump.avalanche(weak(eps), dps=dps) for dps in PRECISIONS}
    for dps, av in runs.items():
        assert av.regime == "overdamped" and av.td is None and av.ta.value == CTX.inf
        for name in ("he", "te", "qe"):
            assert printed_encloses(getattr(av, name), ref[name]), (dps, name)
        he = roots_runs[eps, dps].he  # the intervals meet (each also holds the truth)
        assert abs(av.he.value - he.value) <= av.he.error + he.error
    for name in ("he", "te", "qe"):
        assert printed_encloses(getattr(runs[20], name), getattr(runs[40], name).value)


EXTREME = "1e-300"


def test_one_plus_1e_300_at_5_digits():
    """S_f* = 1 + 1e-300 at dps 5 is accepted by roots, table and solve (it was refused:
    "S_f* = 1.0 <= 1"): λ_n, C_n, C'_n of roots and table, h_e*, t_e* of solve contain
    the closed forms (λ_1 ≈ 2.4e-375, λ_3 ≈ 1.7e226, C_3 ≈ -3.9e-1204)."""
    ref = closed_forms(EXTREME)
    rs = slump.roots(weak(EXTREME), N, dps=5)
    with ThreadPoolExecutor(1) as pool:
        rows = slump.table(weak(EXTREME), weak(EXTREME), 1, N, dps=5, executor=pool)
    for mode, row in zip(rs.modes, rows, strict=True):
        for name, column in (("lam", "lambda"), ("C", "C"), ("Cprime", "Cprime")):
            assert printed_encloses(getattr(mode, name), ref[name][mode.n - 1]), name
            assert encloses(row[f"{column}_re"], row[f"{column}_error"], ref[name][mode.n - 1])
    av = slump.avalanche(weak(EXTREME), dps=5)
    assert printed_encloses(av.he, ref["he"]) and printed_encloses(av.te, ref["te"])
    assert printed_encloses(rs.he, ref["he"])


@pytest.mark.parametrize("eps", ["1e-26", EXTREME])
def test_roots_to_a_tolerance(eps):
    """slump.roots with rtol = 1e-8 (the float64 path where it can: h_e* is a double at
    1 + 1e-26; at 1 + 1e-300 λ_1 ≈ 2.4e-375 is not, and the mpmath path takes over): every
    printed λ_n, C_n, C'_n and h_e* contains the closed form and meets the tolerance."""
    ref, rs = closed_forms(eps), slump.roots(weak(eps), N, rtol=1e-8)
    assert rs.accuracy.backend == ("float64" if eps == "1e-26" else "mpmath")
    assert printed_encloses(rs.he, ref["he"])
    for mode in rs.modes:
        for name in ("lam", "C", "Cprime"):
            est = getattr(mode, name)
            assert printed_encloses(est, ref[name][mode.n - 1]), (mode.n, name, est)
            assert est.error <= 1e-8 * abs(est.value)


def test_below_the_limit_is_refused_with_its_reason():
    """S_f* − 1 < 1e-300 (eigen.validate.SF_EXCESS_MIN, where the roots leave the double
    range of the layout near 1e-390) is InputError from roots, table and avalanche, saying
    so; S_f* ≤ 1 is InputError from roots ("must exceed 1")."""
    below = "1." + "0" * 300 + "1"
    for call in (lambda: slump.roots(below, 2, dps=5),
                 lambda: slump.table(below, "2", 2, 2, dps=5),
                 lambda: slump.avalanche(below, dps=5)):
        with pytest.raises(InputError, match="at least 1e-300.*IEEE doubles"):
            call()
    with pytest.raises(InputError, match="must exceed 1"):
        slump.roots("1", 2, dps=5)


def run(*argv):
    """(exit status, stdout, stderr) of the CLI run in this process."""
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


def test_cli_accepts_the_weak_slopes_it_refused():
    """`roots --sf 1+1e-26 --dps 5`, `roots --sf 1+1e-300 --dps 5` and `table --sf-from
    1+1e-300` exit 0 (they exited 1 "S_f* = 1.0 <= 1" and 2 "must exceed 1"); the printed h_e*
    contains (3.7); the table file holds the three rows of the point."""
    for eps in ("1e-26", EXTREME):
        code, out, _ = run("roots", "--sf", weak(eps), "--dps", "5", "--json", "--quiet")
        assert code == 0
        he = json.loads(out)["result"]["he"]
        assert encloses(he["value"], he["error"], closed_forms(eps, 1)["he"])


def test_cli_table_at_1e_300(tmp_path):
    out = tmp_path / "t.csv"
    code, _, err = run("table", "--sf-from", weak(EXTREME), "--sf-to", weak(EXTREME),
                       "--points", "1", "--n", "2", "--dps", "5", "--workers", "1",
                       "--out", str(out), "--quiet")
    assert code == 0, err
    rows = [line for line in out.read_text().splitlines()[2:] if line]
    assert len(rows) == 2 and rows[0].startswith(weak(EXTREME) + ",1,")


def test_direct_solver_limit_is_decided_on_the_exact_value():
    """The direct solver's S_f* − 1 ≥ 1e-6 (series.app.cli.direct_options.SF_EXCESS_MIN) on the
    exact decimal: 1.000001 is accepted (it was refused: float(1.000001) − 1 < 1e-6), the
    next decimal below is refused with the limit in the message."""
    from slump.series.app.cli.direct_options import check_sf

    assert check_sf(read_real("1.000001")) == 1.000001
    with pytest.raises(InputError, match="S_f\\* - 1 >= 1e-06"):
        check_sf(read_real("1.0000009999999999999999"))


SC_40 = "1.497600574614936714507032936349729867919"


def test_critical_slope_to_40_digits_at_5_digits():
    """S_f* = S_c given to 40 digits (4e-41 above S_c, so t_d* ≈ 3.9e19), dps 5: t_d* is
    found (it failed: "the Laplace inversion needs τ > 0", a first zero of the pair bracket
    rounded one period early onto τ = 0) and contains the dps-20 value; the arrest is
    refused as a check: S_d* ≈ -1e-(3.4e19) is within its error of 0 at these digits."""
    low, high = slump.avalanche(SC_40, dps=5), slump.avalanche(SC_40, dps=20)
    assert printed_encloses(low.td, high.td.value)
    assert abs(low.Sd.value) <= low.Sd.error
    with pytest.raises(CheckFailed, match="sign is undecided.*raise dps"):
        low.ta  # noqa: B018
